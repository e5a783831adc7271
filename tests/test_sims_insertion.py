"""Drake insertion through Pham's compliant wrist (§6.4): stiffness match, hole geometry,
golden outcomes, the rigid-bound flag, the convergence check and the executor interface."""

import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np
import pytest

from forceasm.sims import insertion as ins
from forceasm.sims.insertion import model as ins_model
from sims.pham1979 import insertion as study
from forceasm.sims.wrist import WristDesign, measured_stiffness_matrix, stiffness_matrix_si

SETTINGS = ins.settings_from_data()
WRIST = ins.wrist_from_data()


def small_trial(**changes) -> ins.Trial:
    """A 12 mm peg in a 12.02 mm hole, 1 mm lateral error, no tilt: the cheapest full insertion."""
    base = dict(peg_diameter_m=0.012, peg_length_m=0.025, diametral_clearance_m=20e-6, lateral_error_m=(1e-3, 0.0),
                tilt_rad=0.0, tilt_azimuth_rad=0.0, friction=0.1, compliance_offset_m=0.006, wrist=WRIST)
    return ins.Trial(**(base | changes))


@pytest.mark.parametrize("design", [WRIST, WristDesign(0.030, 0.020, 2000.0, 0.0)])
def test_drake_wrist_stiffness_matches_eq63(design):
    K_drake = measured_stiffness_matrix(design)
    K_eq63 = stiffness_matrix_si(design)
    scale = np.sqrt(np.outer(np.diag(K_eq63), np.diag(K_eq63)))  # compares mixed-unit blocks fairly
    assert np.max(np.abs(K_drake - K_eq63) / scale) < 1e-6


def test_wrist_for_stiffness_inverts_eq63():
    design = ins.wrist_for_stiffness(7500.0, 16.0, 0.04, 4e-3)
    S = np.diag(stiffness_matrix_si(design))
    np.testing.assert_allclose(S[[0, 1, 3, 4]], [7500.0, 7500.0, 16.0, 16.0], rtol=1e-12)
    assert design.ram_damping_N_s_per_m == pytest.approx(4e-3 * design.ram_stiffness_N_per_m)


def _inside_any_box(points, pieces, margin=0.0):
    inside = np.zeros(len(points), dtype=bool)
    for _, size, R, p in pieces:
        local = (points - p) @ R  # coordinates in the box frame
        inside |= np.all(np.abs(local) <= 0.5 * size - margin, axis=1)
    return inside


def test_hole_pieces_leave_bore_and_chamfer_free_and_close_the_wall():
    R_h, w = 0.01001, 0.0025
    pieces = ins.hole_pieces(R_h, w, 16, 0.005, 0.02)
    rng = np.random.default_rng(0)
    n = 20000
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(-0.019, 2 * w, n)
    free_radius = R_h + np.clip(z, 0, None)  # bore below z = 0, 45° cone above
    r = free_radius * np.sqrt(rng.uniform(0, 1, n)) * (1 - 1e-9)
    free = np.column_stack([r * np.cos(phi), r * np.sin(phi), z])
    assert not _inside_any_box(free, pieces).any()
    # Just behind the bore faces (1.02 R_h covers the 16-gon's corners) the wall is solid.
    wall_r = R_h / math.cos(math.pi / 16) + 1e-5
    wall = np.column_stack([wall_r * np.cos(phi), wall_r * np.sin(phi), rng.uniform(-0.019, -1e-5, n)])
    assert _inside_any_box(wall, pieces).all()


def test_golden_insertion_small_peg():
    result = ins.run_trial(small_trial(), SETTINGS)
    assert result.outcome == "inserted"
    assert result.valid
    assert result.depth_m >= result.target_depth_m == pytest.approx(3e-3)
    assert result.max_penetration_m <= 0.1 * 10e-6
    # Sliding in one-point contact: friction of the wrist's lateral preload, a few newtons.
    assert 0.0 < result.peak_force_N < 20.0
    assert 0.0 < result.insertion_time_s < 1.0


def test_golden_rigid_wrist_jams_on_chamfer_and_penetration_check_flags_runs():
    trial = small_trial(wrist=None)
    result = ins.run_trial(trial, SETTINGS)
    assert result.outcome == "jammed"
    assert result.depth_m < 0  # stuck on the chamfer, above the bore
    assert result.peak_force_N >= SETTINGS.force_limit_N
    assert result.valid
    strict = ins.run_trial(trial, replace(SETTINGS, penetration_fraction=1e-6))
    assert strict.max_penetration_m > 1e-6 * 10e-6
    assert not strict.valid


def test_missed_chamfer():
    result = ins.run_trial(small_trial(lateral_error_m=(3.5e-3, 0.0)), SETTINGS)
    assert result.outcome == "missed"


@pytest.mark.parametrize("offset_m", [20e-3, 0.1])
def test_a_rigid_peg_far_off_the_axis_is_missed(offset_m):
    """20 mm off, the peg lands on the back of the hole's pieces, outside the chamfer; 100 mm off it
    touches nothing before the stroke ends. Both are ``missed`` (not ``jammed`` with negative depth)."""
    result = ins.run_trial(small_trial(wrist=None, lateral_error_m=(offset_m, 0.0)), SETTINGS)
    assert result.outcome == "missed"
    assert math.isnan(result.insertion_time_s)


def test_executor_interface_matches_serial_run():
    trials = [small_trial(wrist=None), small_trial(lateral_error_m=(0.0, -3.5e-3))]
    serial = [ins.run_trial(t, SETTINGS) for t in trials]
    with ProcessPoolExecutor(max_workers=2) as pool:
        pooled = ins.run_trials(trials, SETTINGS, executor=pool)
    assert [r.outcome for r in pooled] == [r.outcome for r in serial] == ["jammed", "missed"]
    assert [r.peak_force_N for r in pooled] == [r.peak_force_N for r in serial]  # deterministic


def test_sample_trials_is_deterministic_and_respects_ranges():
    space = ins.TrialSpace(peg_diameter_m=(0.012, 0.05), peg_length_m=(0.025, 0.1),
                           diametral_clearance_m=(12e-6, 24e-6), lateral_error_m=(1e-3, 2e-3),
                           tilt_deg=(1.5, 2.5), friction=(0.05, 0.2))
    a = ins.sample_trials(space, 50, seed=3, wrist=WRIST)
    assert a == ins.sample_trials(space, 50, seed=3, wrist=WRIST)
    lateral = np.hypot(*np.array([t.lateral_error_m for t in a]).T)
    assert np.all((lateral >= 1e-3) & (lateral <= 2e-3))
    assert all(1.5 <= math.degrees(t.tilt_rad) <= 2.5 for t in a)
    per_axis = ins.sample_trials(replace(space, lateral_mode="per_axis"), 50, seed=3, wrist=WRIST)
    assert np.all(np.abs(np.array([t.lateral_error_m for t in per_axis])) <= 2e-3)


def test_success_rate_counts_valid_runs_with_wilson_interval():
    def fake(outcome, valid):
        return ins.TrialResult(small_trial(), outcome, valid, 0, 0, 0, 0, 0, 0, 0, 0, (), 0, 0, 0)

    runs = [fake("inserted", True)] * 8 + [fake("wedged", True)] * 2 + [fake("inserted", False)]
    rate = ins.success_rate(runs)
    assert (rate["n"], rate["inserted"], rate["invalid"]) == (10, 8, 1)
    assert rate["rate"] == 0.8
    # Wilson 95 % interval of 8/10.
    assert rate["low"] == pytest.approx(0.4902, abs=1e-4) and rate["high"] == pytest.approx(0.9433, abs=1e-4)


@pytest.mark.parametrize("changes, message", [
    (dict(peg_diameter_m=-0.01), "peg_diameter_m"),
    (dict(lateral_error_m=(1e-3,)), "lateral_error_m"),
    (dict(tilt_rad=math.radians(40)), "tilt_rad"),
    (dict(compliance_offset_m=0.05), "compliance_offset_m"),
    (dict(friction=math.nan), "friction"),
    (dict(stroke="belief"), "stroke"),
])
def test_bad_trials_raise(changes, message):
    with pytest.raises(ValueError, match=message):
        small_trial(**changes)


def test_bad_spaces_and_settings_raise():
    with pytest.raises(ValueError, match="tilt_deg"):
        ins.TrialSpace((0.01, 0.01), (0.02, 0.02), (1e-5, 1e-5), (0, 1e-3), (2.0, 1.0), (0.1, 0.1))
    with pytest.raises(ValueError, match="lateral_mode"):
        ins.TrialSpace((0.01, 0.01), (0.02, 0.02), (1e-5, 1e-5), (0, 1e-3), (0, 0), (0.1, 0.1), lateral_mode="x")
    with pytest.raises(ValueError, match="n_segments"):
        replace(SETTINGS, n_segments=4)


def test_device_is_the_work_table_miniaturised():
    """Ch. 6: the device's h/b is the work table's (data rounds forceasm.wrist.worktable_height_ratio)."""
    from forceasm import data, wrist

    assert data.load(ins.DATA_FILE)["wrist_h_over_b"] == pytest.approx(wrist.worktable_height_ratio(), abs=5e-4)
    S = np.diag(stiffness_matrix_si(WRIST))
    assert S[0] == pytest.approx(data.load(ins.DATA_FILE)["lateral_stiffness"], rel=1e-12)
    assert S[3] == pytest.approx(S[0] * WRIST.h_m**2 / 3, rel=1e-12)  # Eq. 6.3: S_θθ/S_xx = h²/3


def test_hanging_start_has_the_trial_misalignment():
    """With initial_pose = 'hanging' the peg starts at the trial's tilt and tip offset, gravity sag included."""
    trial = small_trial(peg_diameter_m=0.05, peg_length_m=0.1, compliance_offset_m=0.1,
                        tilt_rad=math.radians(2.0), tilt_azimuth_rad=0.7)
    errors = {}
    for pose in ("hanging", "rest"):
        model, _, ctx = ins_model._initialised_simulator(trial, replace(SETTINGS, initial_pose=pose))
        X = model.plant.EvalBodyPoseInWorld(ctx, model.peg)
        tip = X.multiply([0.0, 0.0, -0.5 * trial.peg_length_m])
        errors[pose] = (abs(math.acos(X.rotation().matrix()[2, 2]) - trial.tilt_rad),
                        float(np.hypot(*(tip[:2] - trial.lateral_error_m))))
    # The 1.5 kg peg sags 0.3° on the soft device; hanging removes that to second order.
    assert errors["rest"][0] > math.radians(0.1) and errors["rest"][1] > 1e-4
    assert errors["hanging"][0] < 0.02 * errors["rest"][0] and errors["hanging"][1] < 0.02 * errors["rest"][1]


@pytest.mark.parametrize("wrist", [None, WRIST], ids=["rigid", "compliant"])
def test_the_stroke_follows_the_hole_axis_or_the_peg_axis(wrist):
    """stroke 'peg' drives the flange along the peg's misaligned axis, 'hole' down the hole axis; both start at rest."""
    trial = small_trial(tilt_rad=math.radians(2.0), tilt_azimuth_rad=0.7, wrist=wrist)
    for stroke in ins.STROKES:
        model, simulator, ctx = ins_model._initialised_simulator(replace(trial, stroke=stroke), SETTINGS)
        start = model.plant.EvalBodyPoseInWorld(ctx, model.flange)
        simulator.AdvanceTo(0.05)  # 0.5 mm of the stroke, before the peg meets the chamfer
        end = model.plant.EvalBodyPoseInWorld(ctx, model.flange)
        moved = end.translation() - start.translation()
        axis = start.rotation().matrix()[:, 2] if stroke == "peg" else np.array([0.0, 0.0, 1.0])
        assert np.linalg.norm(np.cross(moved, axis)) < 1e-3 * np.linalg.norm(moved)  # along the axis
        assert moved @ axis < 0  # downwards
        assert np.allclose(end.rotation().matrix(), start.rotation().matrix(), atol=1e-9)


def test_tilt_direction_is_relative_to_the_lateral_error():
    space = ins.TrialSpace((0.012, 0.012), (0.025, 0.025), (2e-5, 2e-5), (1e-3, 2e-3), (1.5, 2.5), (0.05, 0.05),
                           mounting="root")
    for direction in ("towards", "away"):
        trials = ins.sample_trials(replace(space, tilt_direction=direction), 20, seed=1, wrist=WRIST)
        assert {ins.direction_of(t) for t in trials} == {direction}
        assert all(t.compliance_offset_m == t.peg_length_m for t in trials)  # O at the peg's root
    uniform = ins.sample_trials(space, 40, seed=1, wrist=WRIST)
    assert {ins.direction_of(t) for t in uniform} == {"towards", "away"}


def test_twin_pegs_insert_and_their_holes_must_not_overlap():
    trial = small_trial(compliance_offset_m=0.025, friction=0.05, lateral_error_m=(0.6e-3, -0.4e-3),
                        twin_spacing_m=0.04)
    result = ins.run_trial(trial, SETTINGS)
    assert result.outcome == "inserted" and result.valid
    with pytest.raises(ValueError, match="twin_spacing_m"):
        ins.run_trial(replace(trial, twin_spacing_m=0.02), SETTINGS)


def test_coarse_steps_with_fine_impact_windows_keep_the_outcome_of_the_fine_step():
    """The fast configuration refines the impacts and agrees with the fine step in outcome and insertion time.

    Its peak force does not: at the Hertz contact (10⁸ N/m) the first-touch impact peaks at
    10.2 N at the coarse step and 15.9 N at 0.05 ms throughout, so the sweeps report peak
    forces of free insertions as unconverged (README) and a stuck run's force only at its
    quasi-static end."""
    trial = small_trial()
    fast = ins.run_trial(trial, SETTINGS)
    fine = ins.run_trial(trial, replace(SETTINGS, time_step_s=SETTINGS.fine_time_step_s * 2.5,
                                        fine_time_step_s=None))
    assert fast.timing["refinements"] >= 1 and fast.timing["coarse_steps"] < fine.timing["coarse_steps"] / 10
    assert fast.outcome == fine.outcome == "inserted" and fast.valid and fine.valid
    assert fast.insertion_time_s == pytest.approx(fine.insertion_time_s, abs=5e-3)


def test_joint_wrist_matches_the_rams_at_the_same_step():
    """The implicit PD-joint device is Eq. 6.3 linearised: same outcome and insertion time as the six rams.

    Not the same first-touch impact peak: at the Hertz contact (10⁸ N/m) the joints peak at 15.9 N and
    the rams at 9.2 N, the impact seeing each model's local inertia and damping; the peak of a free
    insertion is not a result of the sweeps (README)."""
    trial = small_trial()
    rams = ins.run_trial(trial, replace(SETTINGS, wrist_model="rams", time_step_s=5e-5, fine_time_step_s=None))
    joints = ins.run_trial(trial, replace(SETTINGS, time_step_s=5e-5, fine_time_step_s=None))
    assert rams.outcome == joints.outcome == "inserted"
    assert joints.insertion_time_s == pytest.approx(rams.insertion_time_s, abs=2e-3)


def test_refinement_settings_are_checked():
    with pytest.raises(ValueError, match="whole multiple"):
        replace(SETTINGS, fine_time_step_s=3e-5)
    with pytest.raises(ValueError, match="refine_fraction"):
        replace(SETTINGS, refine_fraction=1.5)
    with pytest.raises(ValueError, match="initial_pose"):
        replace(SETTINGS, initial_pose="floating")
    with pytest.raises(ValueError, match="tilt_direction"):
        ins.TrialSpace((0.01, 0.01), (0.02, 0.02), (1e-5, 1e-5), (0, 1e-3), (0, 0), (0.1, 0.1), tilt_direction="up")


def test_convergence_check_refines_a_cell_until_its_half_step_outcomes_agree(monkeypatch):
    """run_cells: a cell whose checked runs change outcome at half the steps is rerun whole at halved steps."""
    from forceasm.sims import sweeps

    blank = ins.TrialResult(None, "", True, *[0.0] * 8, (), 0.0, 0.0, 0.0)
    calls = []

    def fake_run(job):
        trial, settings, _ = job
        calls.append(settings.time_step_s)
        # "a" flips outcome between the 2 ms and the 1 ms step and agrees from 1 ms down; "b" always agrees.
        flips = trial.label.startswith("a") and settings.time_step_s > 1.5e-3
        return replace(blank, trial=trial, outcome="wedged" if flips else "inserted")

    monkeypatch.setattr(study, "_run_one", fake_run)
    cells = [replace(study.sweep_cells()[0], name=name) for name in ("a", "b")]
    trials = [[small_trial(label=f"{c.name}#{i}") for i in range(12)] for c in cells]
    (res_a, half_a, ref_a), (res_b, half_b, ref_b) = study.run_cells(
        cells, trials, SETTINGS, executor=sweeps.InlineExecutor(), cached=False)
    assert (ref_a, ref_b) == (1, 0)
    assert len(half_a) == len(half_b) == 2 and set(half_b) == set(study.checked_indices("b", 12))
    assert all(r.outcome == "inserted" for r in res_a) and set(half_a.values()) == {"inserted"}
    # first pass: 2 × (12 + 2) runs; then cell a alone at halved steps, 12 + 2
    assert len(calls) == 28 + 14 and sorted(set(calls)) == [5e-4, 1e-3, 2e-3]
    row = study.cell_summary(res_a, half_a, ref_a)
    assert (row["n"], row["inserted"], row["checked"], row["agreeing"], row["refinement"], row["converged"]) == \
        (12, 12, 2, 2, 1, True)
