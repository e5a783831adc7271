"""The compliant-wrist insertion of Pham (1979, §6.4) in a second engine, MuJoCo, to cross-check Drake.

The scenario is :mod:`forceasm.sims.insertion`'s, trial for trial: the same :class:`forceasm.sims.insertion.Trial`
and :class:`forceasm.sims.insertion.SimSettings` (geometry, wrist, speeds, limits), the same hole
(:func:`forceasm.sims.insertion.hole_pieces`, static boxes), the same outcome classes and the same
validity rule; only the engine and its solver settings (``data/pham1979/insertion_mujoco.toml``)
differ. Model (world frame: z up, hole axis = z axis, bore top edge at z = 0):

- hole: the ``2 n_segments`` boxes of :func:`forceasm.sims.insertion.hole_pieces` as static geoms;
- flange: a body on a world z-slide whose position and velocity are imposed after every step
  (the robot follows its path at ``approach_speed`` whatever the load; a large armature keeps
  the step itself on that path);
- wrist: the device of Fig. 6.5 linearised about O, as in the Drake model
  (:func:`forceasm.sims.wrist.add_joint_wrist`): three slide and three hinge joints of the platform
  anchored at O, along the axes of the rest pose, with joint ``stiffness`` = the diagonal of
  Eq. 6.3 (:func:`forceasm.sims.wrist.stiffness_matrix_si`, diagonal about O) and ``damping`` =
  ``(c/k)·stiffness`` (the rams' stiffness-proportional damping). The springs' rest pose is the
  platform's reference orientation (``springref`` = 0), so the tilt does not relax before
  contact; as in Drake it is the misaligned pose (lateral error, tilt towards
  ``tilt_azimuth_rad``) less the static sag under gravity when ``initial_pose = "hanging"``,
  and the joints start at that sag (:func:`start_and_rest_pose`). ``wrist = None`` welds the
  platform to the flange;
- peg: a cylinder of the trial's diameter and length and the steel density (two, into two
  holes, for twin pegs), welded to the platform (``platform_mass_kg``) with its tip
  ``compliance_offset_m`` below O.

Per step Python only imposes the flange, reads the axial contact force (the slide's
constraint force: the z component of every contact force on the peg) through the same
low-pass filter as Drake, the tip depth and the deepest contact ``dist``; contact positions
(the missed test) are read once per ``trace_period_s`` and when the trial ends.

>>> from forceasm.sims import insertion as ins
>>> trial = ins.Trial(0.012, 0.025, 20e-6, (1e-3, 0.0), 0.0, 0.0, 0.1, 0.006, ins.wrist_from_data())
>>> run_trial(trial).outcome  # doctest: +SKIP
'inserted'
"""

from __future__ import annotations

import math
import time
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np

from forceasm import data as fdata
from forceasm.validation import positive
from forceasm.sims import insertion as ins
from forceasm.sims.insertion import model as ins_model
from forceasm.sims.insertion import run as ins_run
from forceasm.sims import sweeps
from forceasm.sims.wrist import stiffness_matrix_si

DATA_FILE = "pham1979/insertion_mujoco.toml"
INTEGRATORS = ("discrete", "implicitfast", "implicit", "Euler", "RK4")
#: Gravity along -z, m/s² (Drake's default, so both engines load the wrist alike).
GRAVITY_M_PER_S2 = 9.81


@dataclass(frozen=True)
class MujocoSettings:
    """MuJoCo solver and contact settings (values in ``data/pham1979/insertion_mujoco.toml``).

    ``scenario`` carries everything the trial shares with the Drake model (its
    ``time_step_s`` and Drake contact parameters are not used). ``solref`` is
    ``(time constant in steps, damping ratio)``: ``(2, 1)`` means ``(2·dt, 1)``.
    """

    scenario: ins.SimSettings
    time_step_s: float
    integrator: str
    cone: str
    solver: str
    solver_iterations: int
    solver_tolerance: float
    condim: int
    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]
    ccd_tolerance: float
    ccd_iterations: int
    margin_m: float
    flange_armature_kg: float

    def __post_init__(self):
        for name in ("time_step_s", "solver_tolerance", "ccd_tolerance", "flange_armature_kg"):
            positive(getattr(self, name), name)
        if self.integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {self.integrator!r}")
        if self.cone not in ("elliptic", "pyramidal"):
            raise ValueError(f"cone must be 'elliptic' or 'pyramidal', got {self.cone!r}")
        if self.solver not in ("Newton", "CG", "PGS"):
            raise ValueError(f"solver must be 'Newton', 'CG' or 'PGS', got {self.solver!r}")
        if self.condim not in (1, 3, 4, 6):
            raise ValueError(f"condim must be 1, 3, 4 or 6, got {self.condim!r}")
        if len(self.solref) != 2 or self.solref[0] < 2:
            raise ValueError(f"solref must be (time constant in steps ≥ 2, damping ratio), got {self.solref!r}")
        if len(self.solimp) != 5 or not all(0 < d < 1 for d in self.solimp[:2]):
            raise ValueError(f"solimp must be (d0, dwidth, width, midpoint, power) with 0 < d < 1, got {self.solimp!r}")
        if self.margin_m < 0:
            raise ValueError(f"margin_m must be ≥ 0, got {self.margin_m!r}")
        for name in ("solver_iterations", "ccd_iterations"):
            if int(getattr(self, name)) != getattr(self, name) or getattr(self, name) < 1:
                raise ValueError(f"{name} must be a positive integer, got {getattr(self, name)!r}")


def settings_from_data(scenario: ins.SimSettings | None = None) -> MujocoSettings:
    """The :class:`MujocoSettings` of ``data/pham1979/insertion_mujoco.toml`` around ``scenario``.

    ``scenario`` defaults to :func:`forceasm.sims.insertion.settings_from_data`.
    """
    d = fdata.load(DATA_FILE)
    return MujocoSettings(
        scenario=ins.settings_from_data() if scenario is None else scenario,
        time_step_s=d["time_step"], integrator=d["integrator"], cone=d["cone"], solver=d["solver"],
        solver_iterations=int(d["solver_iterations"]), solver_tolerance=d["solver_tolerance"],
        condim=int(d["condim"]), solref=tuple(d["solref"]), solimp=tuple(d["solimp"]),
        ccd_tolerance=d["ccd_tolerance"], ccd_iterations=int(d["ccd_iterations"]), margin_m=d["margin"],
        flange_armature_kg=d["flange_armature"])


# --------------------------------------------------------------------------- #
# the MuJoCo model
# --------------------------------------------------------------------------- #


@dataclass
class Model:
    """A compiled trial: the ``MjModel`` and what the observer needs to read it."""

    model: object
    z_flange0_m: float
    trajectory_end_s: float
    peg_body: int
    #: x of each peg axis and hole centre (one entry, or two for twin pegs), m
    peg_offsets_m: tuple[float, ...]
    #: per geom id: 0 = peg, 1 = bore, 2 = chamfer; the hole it belongs to; the piece's azimuth about its hole (rad)
    geom_kind: np.ndarray
    geom_hole: np.ndarray
    geom_azimuth: np.ndarray
    #: joint stiffness of the wrist's six joints [x, y, z, θx, θy, θz] (empty when rigid)
    wrist_stiffness: np.ndarray
    #: the joints' start: the static sag under gravity about the springs' rest pose
    initial_wrist_qpos: np.ndarray


def _num(value) -> str:
    """A float as MJCF text, to full precision."""
    return repr(float(value))


def _vec(values) -> str:
    return " ".join(_num(v) for v in np.ravel(values))


def wrist_joint_gains(design) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and damping of the six wrist joints ``[x, y, z, θx, θy, θz]`` about O (SI).

    The diagonal of Eq. 6.3 (:func:`forceasm.sims.wrist.stiffness_matrix_si`, diagonal about O) and
    the rams' stiffness-proportional damping ``(c/k)·S_ii``. The device frame is the
    platform frame turned half a turn about i (k points down); that signed permutation
    leaves the diagonal as it is.

    >>> from forceasm.sims.wrist import WristDesign
    >>> k, c = wrist_joint_gains(WristDesign(0.040, 0.160, 42500.0, 170.0))
    >>> k.round(3).tolist(), (c / k).round(6).tolist()[0]
    ([7500.0, 7500.0, 240000.0, 64.0, 64.0, 8.0], 0.004)
    """
    stiffness = np.diag(stiffness_matrix_si(design)).copy()
    return stiffness, design.ram_damping_N_s_per_m / design.ram_stiffness_N_per_m * stiffness


def start_and_rest_pose(trial: ins.Trial, settings: ins.SimSettings):
    """``(tip_start, sag, R_rest, p_O)``: the misaligned start and the springs' rest pose, as in Drake.

    The tip's lowest rim point starts ``start_gap_m`` above the chamfer; the platform's
    start pose puts the tip at the lateral error with the axis tilted. ``sag`` is the
    static displacement about O under gravity (:func:`forceasm.sims.insertion.model._static_sag`).
    With ``initial_pose = "hanging"`` the springs' rest pose is the start pose less the
    sag, so the peg starts at the misalignment hanging in the wrist; with ``"rest"`` the
    rest pose is the start pose (and the peg sags from it).
    """
    from forceasm.conventions import rotvec_to_matrix

    R_start = ins_model._tilt_rotation(trial.tilt_rad, trial.tilt_azimuth_rad)
    tip_start = np.array([*trial.lateral_error_m, settings.chamfer_width_m + settings.start_gap_m
                          + 0.5 * trial.peg_diameter_m * math.sin(trial.tilt_rad)])
    p_start = tip_start + R_start @ np.array([0.0, 0.0, trial.compliance_offset_m])
    sag = np.zeros(6) if trial.wrist is None else ins_model._static_sag(trial, settings, R_start)
    if settings.initial_pose == "hanging":
        R_rest = R_start @ rotvec_to_matrix(-sag[3:])
        return tip_start, sag, R_rest, p_start - R_rest @ sag[:3]
    return tip_start, sag, R_start, p_start


def model_xml(trial: ins.Trial, settings: MujocoSettings) -> tuple[str, dict]:
    """The MJCF text of one trial and the facts the observer needs (start, travel, gains)."""
    import mujoco

    if trial.stroke != "hole":
        raise ValueError(f"trial.stroke = {trial.stroke!r}: the MuJoCo model drives the flange down the hole axis "
                         "only (stroke 'hole'); the Drake model has the peg-axis stroke")
    s = settings.scenario
    dt = settings.time_step_s
    depth = ins.target_depth_m(trial, s) + 2 * s.min_target_depth_m
    outer = trial.hole_radius_m + 2 * s.chamfer_width_m + s.wall_thickness_m
    if trial.twin_spacing_m and trial.twin_spacing_m <= 2 * outer:
        raise ValueError(f"twin_spacing_m ({trial.twin_spacing_m} m) must exceed {2 * outer:.4f} m: the two holes "
                         "and their chamfers would overlap")
    tip_start, sag, R_rest, p_O = start_and_rest_pose(trial, s)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, R_rest.ravel())
    contact = (f'condim="{settings.condim}" friction="{_num(trial.friction)} 0 0" margin="{_num(settings.margin_m)}" '
               f'solref="{_num(settings.solref[0] * dt)} {_num(settings.solref[1])}" solimp="{_vec(settings.solimp)}"')

    hole, pegs = [], []
    radius, length = 0.5 * trial.peg_diameter_m, trial.peg_length_m
    for h, x in enumerate(trial.peg_offsets_m):
        for i, (kind, size, R, p) in enumerate(ins.hole_pieces(trial.hole_radius_m, s.chamfer_width_m, s.n_segments,
                                                              s.wall_thickness_m, depth)):
            hole.append(f'<geom name="{kind}_{h}_{i}" type="box" size="{_vec(0.5 * size)}" '
                        f'pos="{_vec(p + [x, 0.0, 0.0])}" xyaxes="{_vec(R[:, 0])} {_vec(R[:, 1])}" '
                        f'user="{_num(math.atan2(p[1], p[0]))}" {contact}/>')
        pegs.append(f'<geom name="peg_{h}" type="cylinder" pos="{_num(x)} 0 0" size="{_num(radius)} {_num(0.5 * length)}" '
                    f'density="{_num(s.peg_density_kg_per_m3)}" {contact}/>'
                    f'<site name="tip_{h}" pos="{_num(x)} 0 {_num(-0.5 * length)}"/>')

    r_p, h_p, m_p = s.platform_radius_m, 0.005, s.platform_mass_kg  # the Drake platform: a 5 mm disc
    platform_inertia = _vec([m_p * (3 * r_p**2 + h_p**2) / 12] * 2 + [m_p * r_p**2 / 2])
    joints, stiffness = "", np.zeros(0)
    if trial.wrist is not None:
        stiffness, damping = wrist_joint_gains(trial.wrist)
        for i, axis in enumerate(("1 0 0", "0 1 0", "0 0 1") * 2):
            joints += (f'<joint name="wrist_{i}" type="{"slide" if i < 3 else "hinge"}" pos="0 0 0" axis="{axis}" '
                       f'stiffness="{_num(stiffness[i])}" damping="{_num(damping[i])}" springref="0"/>')
    xml = f"""
<mujoco model="pham1979_insertion">
  <compiler angle="radian" inertiafromgeom="auto"/>
  <size nuser_geom="1"/>
  <option timestep="{_num(dt)}" integrator="{settings.integrator}" cone="{settings.cone}" solver="{settings.solver}"
          iterations="{settings.solver_iterations}" tolerance="{_num(settings.solver_tolerance)}"
          ccd_tolerance="{_num(settings.ccd_tolerance)}" ccd_iterations="{settings.ccd_iterations}"
          gravity="0 0 {_num(-GRAVITY_M_PER_S2)}"/>
  <worldbody>
    {chr(10).join(hole)}
    <body name="flange" pos="{_num(p_O[0])} {_num(p_O[1])} 0">
      <joint name="robot_z" type="slide" axis="0 0 1" armature="{_num(settings.flange_armature_kg)}"/>
      <inertial pos="0 0 0" mass="{_num(s.flange_mass_kg)}" diaginertia="{_vec([s.flange_mass_kg * 0.05**2 / 6] * 3)}"/>
      <body name="platform" pos="0 0 0" quat="{_vec(quat)}">
        {joints}
        <inertial pos="0 0 0" mass="{_num(m_p)}" diaginertia="{platform_inertia}"/>
        <body name="peg" pos="0 0 {_num(-(trial.compliance_offset_m - 0.5 * length))}">
          {chr(10).join(pegs)}
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""
    travel = tip_start[2] + ins.target_depth_m(trial, s) + s.overtravel_m
    return xml, dict(z0=float(p_O[2]), t_end=travel / s.approach_speed_m_per_s, stiffness=stiffness,
                     sag=np.zeros(0) if trial.wrist is None else sag)


def build_model(trial: ins.Trial, settings: MujocoSettings | None = None) -> Model:
    """Compile the MuJoCo model of one trial (hole(s), flange, wrist, peg(s))."""
    import mujoco

    settings = settings_from_data() if settings is None else settings
    xml, facts = model_xml(trial, settings)
    m = mujoco.MjModel.from_xml_string(xml)
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in range(m.ngeom)]
    kind = np.array([1 if n.startswith("bore") else 2 if n.startswith("chamfer") else 0 for n in names])
    hole = np.array([int(n.split("_")[1]) if k else -1 for n, k in zip(names, kind)])
    return Model(m, facts["z0"], facts["t_end"], mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "peg"),
                 trial.peg_offsets_m, kind, hole, m.geom_user[:, 0].copy(), facts["stiffness"], facts["sag"])


# --------------------------------------------------------------------------- #
# one trial
# --------------------------------------------------------------------------- #


def _contacts(model: Model, d) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(hole geom id, depth = -dist, point)`` of every current contact."""
    n = d.ncon
    c = d.contact
    geom = c.geom[:n]
    first_is_peg = model.model.geom_bodyid[geom[:, 0]] == model.peg_body
    return np.where(first_is_peg, geom[:, 1], geom[:, 0]), -c.dist[:n], c.pos[:n]


def _peg_contact_force(model: Model, d) -> np.ndarray:
    """Sum of the contact forces on the peg(s) (world frame, N), from ``mj_contactForce``.

    The force of contact ``i`` acts on its second geom along the contact frame's normal,
    so it is reversed when the peg is the first geom.
    """
    import mujoco

    total, local = np.zeros(3), np.zeros(6)
    for i in range(d.ncon):
        mujoco.mj_contactForce(model.model, d, i, local)
        contact = d.contact[i]
        world = contact.frame.reshape(3, 3).T @ local[:3]
        total += -world if model.model.geom_bodyid[contact.geom[0]] == model.peg_body else world
    return total


def _record_trace(trace: dict, model: Model, d, t: float, depth: float, axial: float, speed: float) -> None:
    """Append one sample of :attr:`forceasm.sims.insertion.run._Observer.TRACE_KEYS` (the Drake traces' columns)."""
    force = _peg_contact_force(model, d)
    tip = d.site_xpos[0] - [model.peg_offsets_m[0], 0.0, 0.0]  # the first peg's tip about its hole's axis
    tilt = float(np.arccos(np.clip(d.xmat[model.peg_body][8], -1.0, 1.0)))
    for key, value in zip(ins_run._Observer.TRACE_KEYS, (t, depth, axial, float(np.hypot(force[0], force[1])),
                                                      float(np.hypot(tip[0], tip[1])), tilt, speed * t)):
        trace[key].append(value)


def decided_penetration(depths: np.ndarray, penetrations: np.ndarray, outcome: str) -> float:
    """Deepest penetration until the outcome was decided, the rule of :class:`forceasm.sims.insertion.run._Observer`.

    ``depths`` and ``penetrations`` are the tip depth and deepest contact of every state
    the run went through. An inserted or missed run is decided at its end; a stuck one
    when the peg stopped advancing in contact — the first state in contact from which
    the tip goes on less than ``forceasm.sims.insertion.run.STUCK_PROGRESS_M`` deeper (pushing a
    wedged peg on to the force limit loads its contacts further without changing the
    outcome). Here depth and contacts of a state are read together, so that state is
    the last counted (Drake reads its contacts one step late and counts one more).

    >>> decided_penetration(np.array([0.0, 1e-4, 2e-4, 2e-4]), np.array([0.0, 1e-7, 2e-7, 9e-7]), "wedged")
    2e-07
    """
    if not len(depths):
        return 0.0
    if outcome in ("wedged", "jammed"):
        stopped = np.flatnonzero((depths >= depths.max() - ins_run.STUCK_PROGRESS_M) & (penetrations > 0))
        if len(stopped):
            return float(penetrations[:stopped[0] + 1].max())
    return float(penetrations.max())


def run_trial(trial: ins.Trial, settings: MujocoSettings | None = None, *, keep_trace: bool = False) -> ins.TrialResult:
    """Simulate one insertion in MuJoCo and classify it as :func:`forceasm.sims.insertion.run_trial` does.

    ``inserted`` when the (shallower) tip reaches :func:`forceasm.sims.insertion.target_depth_m`;
    ``missed`` when a contact lies on a chamfer slant beyond its top edge; when the
    low-passed axial contact force reaches ``force_limit_N`` or the flange's stroke ends,
    ``wedged`` if the contacts then are a wedge in one hole (:func:`forceasm.sims.insertion.run._is_wedge`),
    else ``jammed``. The penetration is ``-dist`` of the contacts of every step (bore and
    chamfer); a run whose penetration until its outcome was decided
    (:func:`decided_penetration`) exceeds ``penetration_fraction`` of the radial
    clearance is ``valid = False``.
    """
    import mujoco

    settings = settings_from_data() if settings is None else settings
    s = settings.scenario
    clock = time.process_time
    started, tic = time.perf_counter(), clock()
    model = build_model(trial, settings)
    m = model.model
    d = mujoco.MjData(m)
    dt, v = settings.time_step_s, s.approach_speed_m_per_s
    qpos, qvel, qfrc = d.qpos, d.qvel, d.qfrc_constraint
    qpos[0], qvel[0] = model.z_flange0_m, -v
    if trial.wrist is not None:
        qpos[1:7] = model.initial_wrist_qpos  # joint velocities 0: the platform moves with the flange
    mujoco.mj_forward(m, d)
    tips_z = d.site_xpos[:, 2]  # a view of the tips' heights, updated by every step
    twin = len(model.peg_offsets_m) > 1
    peg_xmat = d.xmat[model.peg_body]
    kind_of, hole_of, azimuth_of = model.geom_kind, model.geom_hole, model.geom_azimuth
    bound = s.penetration_fraction * 0.5 * trial.diametral_clearance_m
    goal = ins.target_depth_m(trial, s)
    blend = min(1.0, dt / s.force_filter_time_s)
    limit = s.force_limit_N
    n_steps = int(math.ceil((model.trajectory_end_s + 10 * dt) / dt))
    stroke_end_step = model.trajectory_end_s / dt
    check_every = max(1, round(s.trace_period_s / dt))
    depths, penetrations = np.zeros(n_steps), np.zeros(n_steps)
    pen = {1: 0.0, 2: 0.0}
    worst = (0.0, "", math.nan, math.nan)
    filtered = peak = impact = 0.0
    depth_max = -math.inf
    first_contact = reached = None
    outcome = None
    trace = {k: [] for k in ins_run._Observer.TRACE_KEYS} if keep_trace else None
    setup_cpu = clock() - tic
    tic = clock()
    k = 0
    z0 = model.z_flange0_m
    for k in range(1, n_steps + 1):
        mujoco.mj_step(m, d)
        qpos[0] = z0 - v * k * dt
        qvel[0] = -v
        # What this step saw: the contacts, forces and pose of the state at (k - 1)·dt.
        force_z = qfrc[0]
        filtered += blend * (force_z - filtered)
        if filtered > peak:
            peak = filtered
        if force_z > impact:
            impact = force_z
        n = d.ncon
        if n:
            if first_contact is None:
                first_contact = (k - 1) * dt
            deepest = -d.contact.dist[:n].min()
            penetrations[k - 1] = deepest
            if deepest > min(pen[1], pen[2]):
                hole, found, points = _contacts(model, d)
                for g, depth, point in zip(hole, found, points):
                    kind = int(kind_of[g])
                    if depth > pen[kind]:
                        pen[kind] = float(depth)
                        if depth >= worst[0]:
                            worst = (float(depth), ("bore", "chamfer")[kind - 1], (k - 1) * dt, float(point[2]))
        depth_tip = -(tips_z.max() if twin else tips_z[0])
        depths[k - 1] = depth_tip
        if depth_tip > depth_max:
            depth_max = depth_tip
        if depth_tip >= goal:
            outcome, reached = "inserted", (k - 1) * dt
        elif filtered >= limit or k - 1 >= stroke_end_step:
            outcome = "stuck"
        elif k % check_every == 0 and n:
            hole, _, points = _contacts(model, d)
            if np.any((kind_of[hole] == 2) & (points[:, 2] > s.chamfer_width_m)):
                outcome = "missed"
        if keep_trace and k % check_every == 0:
            _record_trace(trace, model, d, (k - 1) * dt, depth_tip, force_z, v)
        if outcome is not None:
            break
    step_cpu = clock() - tic
    t_last = (k - 1) * dt
    if outcome in ("stuck", None):
        hole, _, points = _contacts(model, d)
        if np.any((kind_of[hole] == 2) & (points[:, 2] > s.chamfer_width_m)):
            outcome = "missed"
        else:
            walls = [(int(hole_of[g]), float(azimuth_of[g]), float(p[2])) for g, p in zip(hole, points)
                     if kind_of[g] == 1 or p[2] < ins_run.MOUTH_EDGE_BAND_M]
            outcome = "wedged" if ins_run._is_wedge(walls, trial) else "jammed"
    pen_counted = max(pen.values())
    pen_decided = decided_penetration(depths[:k], penetrations[:k], outcome)
    return ins.TrialResult(
        trial=trial, outcome=outcome, valid=pen_decided <= bound, depth_m=float(depth_max), target_depth_m=goal,
        peak_force_N=float(peak), peak_impact_force_N=float(impact),
        insertion_time_s=float(reached - first_contact) if reached is not None else math.nan,
        max_penetration_m=float(pen_counted), max_penetration_bore_m=pen[1], max_penetration_chamfer_m=pen[2],
        deepest_contact=worst[1:], final_tilt_rad=float(np.arccos(np.clip(peg_xmat[8], -1.0, 1.0))),
        simulated_s=float(t_last), wall_seconds=time.perf_counter() - started,
        trace={key: np.asarray(val) for key, val in trace.items()} if keep_trace else {},
        timing=dict(setup_cpu_s=setup_cpu, step_cpu_s=step_cpu, steps=k, total_cpu_s=setup_cpu + step_cpu),
        max_penetration_decided_m=pen_decided)


# --------------------------------------------------------------------------- #
# many trials
# --------------------------------------------------------------------------- #


def _run_one(args) -> ins.TrialResult:
    trial, settings, keep_trace = args
    return run_trial(trial, settings, keep_trace=keep_trace)


def run_trials(trials: list[ins.Trial], settings: MujocoSettings | None = None, *,
               executor: Executor | None = None, keep_trace: bool = False, on_result=None) -> list[ins.TrialResult]:
    """Run ``trials`` in MuJoCo through ``executor.submit`` (:func:`forceasm.sims.sweeps.run_ordered`), results in order.

    ``executor`` is any ``concurrent.futures.Executor`` (a local process pool by default,
    or a Dask cluster's ``client.get_executor()``); ``on_result(index, result)`` is called
    as each trial finishes.
    """
    settings = settings_from_data() if settings is None else settings
    jobs = [(trial, settings, keep_trace) for trial in trials]
    return sweeps.run_ordered(_run_one, jobs, executor=executor, on_result=on_result)


def engine_version() -> str:
    """``"mujoco <version>"`` of the installed MuJoCo bindings."""
    import mujoco

    return f"mujoco {mujoco.__version__}"
