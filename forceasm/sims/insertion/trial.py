"""The insertion trial's inputs and result: :class:`Trial`, :class:`SimSettings`, :class:`TrialResult` (Pham 1979, §6.4).

No Drake here: these are plain frozen values (picklable, sent to sweep workers), read from
``data/pham1979/insertion.toml`` by :func:`settings_from_data` and :func:`wrist_from_data`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

from forceasm import data as fdata
from forceasm.validation import as_array, nonnegative, positive
from forceasm.sims.wrist import WristDesign, stiffness_matrix_si

DATA_FILE = "pham1979/insertion.toml"
LANDED_FILE = "pham1979/insertion_landed.toml"
#: The contact stiffness of every insertion run, from Hertz for the steel parts (:mod:`forceasm.contact`).
CONTACT_FILE = "pham1979/contact.toml"
OUTCOMES = ("inserted", "jammed", "wedged", "missed")
#: Directions of the robot's stroke (:class:`Trial`): down the hole axis, or along the peg's misaligned axis.
STROKES = ("hole", "peg")
#: "rams": six explicit LinearSpringDamper rams (Eq. 6.2); "joints": the device linearised
#: about O on six implicitly integrated PD joints (Eq. 6.3), see :func:`forceasm.sims.wrist.add_joint_wrist`.
WRIST_MODELS = ("rams", "joints")


@dataclass(frozen=True)
class SimSettings:
    """Numerical and contact settings shared by every trial (values in ``data/pham1979/insertion.toml``)."""

    time_step_s: float
    contact_stiffness_N_per_m: float
    hunt_crossley_dissipation_s_per_m: float
    stiction_tolerance_m_per_s: float
    approach_speed_m_per_s: float
    start_gap_m: float
    n_segments: int
    wall_thickness_m: float
    chamfer_width_m: float
    force_limit_N: float
    force_filter_time_s: float
    target_depth_fraction: float
    min_target_depth_m: float
    overtravel_m: float
    penetration_fraction: float
    peg_density_kg_per_m3: float
    platform_mass_kg: float
    platform_radius_m: float
    flange_mass_kg: float
    flange_pd_gains: tuple[float, float]
    trace_period_s: float
    wrist_model: str = "rams"
    fine_time_step_s: float | None = None
    refine_fraction: float = 0.5
    refine_window_s: float = 0.005
    initial_pose: str = "rest"

    def __post_init__(self):
        for name in ("time_step_s", "contact_stiffness_N_per_m", "approach_speed_m_per_s",
                     "chamfer_width_m", "wall_thickness_m", "force_limit_N", "penetration_fraction",
                     "peg_density_kg_per_m3", "platform_mass_kg", "platform_radius_m", "flange_mass_kg", "trace_period_s",
                     "force_filter_time_s",
                     "target_depth_fraction", "min_target_depth_m", "stiction_tolerance_m_per_s"):
            positive(getattr(self, name), name)
        for name in ("hunt_crossley_dissipation_s_per_m", "start_gap_m", "overtravel_m"):
            nonnegative(getattr(self, name), name)
        if self.fine_time_step_s is not None:
            positive(self.fine_time_step_s, "fine_time_step_s")
            positive(self.refine_window_s, "refine_window_s")
            ratio = self.time_step_s / self.fine_time_step_s
            if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
                raise ValueError(f"time_step_s ({self.time_step_s} s) must be a whole multiple of "
                                 f"fine_time_step_s ({self.fine_time_step_s} s)")
            if not 0 < self.refine_fraction <= 1:
                raise ValueError(f"refine_fraction must be in (0, 1], got {self.refine_fraction!r}")
        if self.initial_pose not in ("rest", "hanging"):
            raise ValueError(f"initial_pose must be 'rest' or 'hanging', got {self.initial_pose!r}")
        if self.wrist_model not in WRIST_MODELS:
            raise ValueError(f"wrist_model must be one of {WRIST_MODELS}, got {self.wrist_model!r}")
        if int(self.n_segments) != self.n_segments or self.n_segments < 8:
            raise ValueError(f"n_segments must be an integer ≥ 8, got {self.n_segments!r}")


@dataclass(frozen=True)
class Trial:
    """One insertion: peg, hole, pose error, friction and wrist (SI units, radians).

    ``lateral_error_m`` is the (x, y) offset of the peg tip from the hole axis and
    ``tilt_rad`` the angle of the peg axis from the hole axis (tilted towards the
    azimuth ``tilt_azimuth_rad``), both at the wrist's rest pose — the robot's
    positioning error as seen at the peg. ``compliance_offset_m`` is the distance L from
    the compliance centre O down to the peg tip (§6.4: L = D/2 for a 45° chamfer).
    ``wrist = None`` welds the platform to the flange (the rigid baseline).
    ``twin_spacing_m > 0`` carries two such pegs on the platform, their axes that far
    apart along the platform's x axis on either side of O, into two holes the same
    distance apart (Ch. 7: "twin pegs into twin holes"); the lateral error is that of
    the point midway between them. ``stroke`` is the direction the robot drives the
    flange: ``"hole"`` down the hole axis (the drill press of §6.4, a robot that knows the
    hole's axis), ``"peg"`` along the peg's misaligned axis (a robot that takes its belief
    of the hole axis, the peg's axis, for the true one: Simunovic's mating, App. E).
    """

    peg_diameter_m: float
    peg_length_m: float
    diametral_clearance_m: float
    lateral_error_m: tuple[float, float]
    tilt_rad: float
    tilt_azimuth_rad: float
    friction: float
    compliance_offset_m: float
    wrist: WristDesign | None
    label: str = ""
    twin_spacing_m: float = 0.0
    stroke: str = "hole"

    def __post_init__(self):
        positive(self.peg_diameter_m, "peg_diameter_m")
        positive(self.peg_length_m, "peg_length_m")
        positive(self.diametral_clearance_m, "diametral_clearance_m")
        as_array(self.lateral_error_m, "lateral_error_m", (2,))
        nonnegative(self.tilt_rad, "tilt_rad")
        if self.tilt_rad >= math.radians(30):
            raise ValueError(f"tilt_rad must be below 30°, got {math.degrees(self.tilt_rad):.1f}°")
        as_array(self.tilt_azimuth_rad, "tilt_azimuth_rad")
        nonnegative(self.friction, "friction")
        nonnegative(self.compliance_offset_m, "compliance_offset_m")
        nonnegative(self.twin_spacing_m, "twin_spacing_m")
        if self.stroke not in STROKES:
            raise ValueError(f"stroke must be one of {STROKES}, got {self.stroke!r}")
        if self.compliance_offset_m > self.peg_length_m:
            raise ValueError(
                f"compliance_offset_m ({self.compliance_offset_m} m) must not exceed peg_length_m "
                f"({self.peg_length_m} m): the compliance centre O lies on the peg")

    @property
    def hole_radius_m(self) -> float:
        return 0.5 * (self.peg_diameter_m + self.diametral_clearance_m)

    @property
    def peg_offsets_m(self) -> tuple[float, ...]:
        """x of each peg axis (and hole centre) relative to O / the nominal hole axis."""
        half = 0.5 * self.twin_spacing_m
        return (-half, half) if half else (0.0,)


@dataclass
class TrialResult:
    """Outcome of one :class:`Trial` (SI units).

    ``deepest_contact`` is ``(kind, time_s, z_m)`` of the deepest penetration
    (``kind`` "bore" or "chamfer"), to locate what limits a run's validity.
    """

    trial: Trial
    outcome: str
    valid: bool
    depth_m: float
    target_depth_m: float
    peak_force_N: float
    peak_impact_force_N: float
    insertion_time_s: float
    max_penetration_m: float
    max_penetration_bore_m: float
    max_penetration_chamfer_m: float
    deepest_contact: tuple
    final_tilt_rad: float
    simulated_s: float
    wall_seconds: float
    trace: dict = field(default_factory=dict, repr=False)
    #: CPU seconds and step counts of this run (set-up, plant steps, observation; machine-dependent,
    #: so kept out of :meth:`row`).
    timing: dict = field(default_factory=dict, repr=False)
    #: deepest penetration until the outcome was decided (what ``valid`` tests), m
    max_penetration_decided_m: float = math.nan

    def row(self) -> dict:
        """A flat dict (trial parameters + outcome) for a results table."""
        t = self.trial
        row = {k: v for k, v in asdict(t).items() if k not in ("wrist", "lateral_error_m")}
        row["lateral_error_x_m"], row["lateral_error_y_m"] = t.lateral_error_m
        row["wrist"] = "rigid" if t.wrist is None else "compliant"
        if t.wrist is not None:
            row.update(wrist_b_m=t.wrist.b_m, wrist_h_m=t.wrist.h_m,
                       wrist_k_N_per_m=t.wrist.ram_stiffness_N_per_m)
        row.update({k: getattr(self, k) for k in (
            "outcome", "valid", "depth_m", "target_depth_m", "peak_force_N", "peak_impact_force_N", "insertion_time_s",
            "max_penetration_m", "max_penetration_decided_m", "max_penetration_bore_m", "max_penetration_chamfer_m",
            "final_tilt_rad", "simulated_s")})  # no wall time: tables must not depend on the machine
        return row


def settings_from_data() -> SimSettings:
    """The :class:`SimSettings` recorded in ``data/pham1979/insertion.toml`` (the contact stiffness in ``contact.toml``).

    >>> s = settings_from_data()
    >>> s.contact_stiffness_N_per_m, s.time_step_s, s.fine_time_step_s
    (100000000.0, 0.002, 2e-05)
    """
    d = fdata.load(DATA_FILE)
    return SimSettings(
        time_step_s=d["time_step"], contact_stiffness_N_per_m=fdata.load(CONTACT_FILE)["contact_stiffness"],
        hunt_crossley_dissipation_s_per_m=d["hunt_crossley_dissipation"],
        stiction_tolerance_m_per_s=d["stiction_tolerance"],
        approach_speed_m_per_s=d["approach_speed"], start_gap_m=d["start_gap"],
        n_segments=int(d["hole_segments"]), wall_thickness_m=d["hole_wall_thickness"],
        chamfer_width_m=d["chamfer_width"], force_limit_N=d["force_limit"],
        force_filter_time_s=d["force_filter_time"],
        target_depth_fraction=d["target_depth_fraction"], min_target_depth_m=d["min_target_depth"],
        overtravel_m=d["overtravel"], penetration_fraction=d["penetration_fraction"],
        peg_density_kg_per_m3=d["peg_density"], platform_mass_kg=d["platform_mass"],
        platform_radius_m=d["platform_radius"],
        flange_mass_kg=d["flange_mass"], flange_pd_gains=tuple(d["flange_pd_gains"]),
        trace_period_s=d["trace_period"], wrist_model=d["wrist_model"],
        fine_time_step_s=d["fine_time_step"], refine_fraction=d["refine_fraction"],
        refine_window_s=d["refine_window"], initial_pose=d["initial_pose"])


def halved_steps(settings: SimSettings, times: int = 1) -> SimSettings:
    """``settings`` with the coarse step and the fine impact step halved ``times`` times.

    The insertion studies' validity rule is convergence in the step: an outcome counts
    when it is unchanged at half the steps (``times = 1``) on a random share of the runs.

    >>> s = halved_steps(settings_from_data())
    >>> s.time_step_s, s.fine_time_step_s
    (0.001, 1e-05)
    """
    if isinstance(times, bool) or int(times) != times or times < 0:
        raise ValueError(f"times must be a non-negative integer, got {times!r}")
    scale = 0.5 ** int(times)
    fine = None if settings.fine_time_step_s is None else settings.fine_time_step_s * scale
    return replace(settings, time_step_s=settings.time_step_s * scale, fine_time_step_s=fine)


def wrist_from_data() -> WristDesign:
    """The device of ``data/pham1979/insertion.toml``: the work table's proportions at hand size.

    ``b`` is chosen, ``h = b·(h/b of the work table)`` and the ram rate gives the
    chosen lateral stiffness (Eq. 6.3), so the tilt stiffness is ``lateral·h²/3``.

    >>> w = wrist_from_data()
    >>> round(w.h_m * 1e3, 2), round(w.ram_stiffness_N_per_m), round(float(stiffness_matrix_si(w)[3, 3]), 2)
    (46.28, 5847, 5.35)
    """
    d = fdata.load(DATA_FILE)
    b, lateral = d["wrist_b"], d["lateral_stiffness"]
    h = b * d["wrist_h_over_b"]
    return wrist_for_stiffness(lateral, lateral * h * h / 3.0, b, d["ram_damping_ratio"])


def landed_wrist() -> WristDesign:
    """The tilt-stiff device the model was first landed with (``data/pham1979/insertion_landed.toml``)."""
    d = fdata.load(LANDED_FILE)
    return WristDesign(b_m=d["wrist_b"], h_m=d["wrist_h"], ram_stiffness_N_per_m=d["ram_stiffness"],
                       ram_damping_N_s_per_m=d["ram_damping"])


def wrist_for_stiffness(lateral_N_per_m: float, tilt_N_m_per_rad: float, b_m: float,
                        ram_damping_ratio_s: float) -> WristDesign:
    """The Fig. 6.5 device with a given lateral and tilt stiffness about O (Eq. 6.3 inverted).

    Eq. 6.3 gives ``S_xx = 3b²k/ℓ0²`` and ``S_θxθx = b²h²k/ℓ0²``, so their ratio ``h²/3``
    fixes ``h = sqrt(3 S_θx/S_xx)`` and then ``k = S_xx ℓ0²/(3b²)``; ``b`` stays free (it
    sets the axial and twist stiffness). Ram damping is ``ram_damping_ratio_s · k``.

    >>> w = wrist_for_stiffness(7500.0, 64.0, 0.04, 4e-3)
    >>> round(w.h_m, 6), round(w.ram_stiffness_N_per_m, 1)
    (0.16, 42500.0)
    """
    lateral = positive(lateral_N_per_m, "lateral_N_per_m")
    tilt = positive(tilt_N_m_per_rad, "tilt_N_m_per_rad")
    b = positive(b_m, "b_m")
    h = math.sqrt(3 * tilt / lateral)
    k = lateral * (b * b + h * h) / (3 * b * b)
    return WristDesign(b, h, k, nonnegative(ram_damping_ratio_s, "ram_damping_ratio_s") * k)


def target_depth_m(trial: Trial, settings: SimSettings) -> float:
    """Depth at which a trial counts as inserted: ``max(fraction·D, minimum)``.

    With the default fraction 0.25, a peg this deep is past ``l = μD`` for every
    μ ≤ 0.25, where two-point contact can no longer wedge (Whitney's condition).
    """
    return max(settings.target_depth_fraction * trial.peg_diameter_m, settings.min_target_depth_m)
