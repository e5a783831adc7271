"""Quasi-static insertion of a compliantly supported peg (forceasm.compliant_insertion):
limits that must hold, agreement with forceasm.pegs in the bore and on the chamfer rule,
the wedging threshold l = μD, and the tilt-direction mechanism."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forceasm import compliant_insertion as ci
from forceasm import pegs

SETTINGS = settings(max_examples=12, deadline=None, derandomize=True)

#: A 12 mm drill-press peg (12 µm diametral clearance) on a rotationally soft device, SI;
#: Whitney's wedging rule (wedged at the first two-point contact with λ ≤ 1).
SMALL = dict(peg_diameter=0.012, diametral_clearance=12e-6, chamfer_width=2.5e-3, lateral_stiffness=7500.0,
             angular_stiffness=5.0, centre_height=0.025, lateral_error=1e-3, tilt=np.radians(1.5),
             tilt_direction="towards", mu=0.1, wedge_rule="whitney")


def with_(**changes):
    return dict(SMALL, **changes)


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("changes, words", [
    (dict(peg_diameter=-0.012), "peg_diameter"),
    (dict(diametral_clearance=0.0), "diametral_clearance"),
    (dict(chamfer_width=np.nan), "chamfer_width"),
    (dict(lateral_stiffness=0.0), "lateral_stiffness"),
    (dict(angular_stiffness=-5.0), "angular_stiffness"),
    (dict(centre_height=-0.01), "centre_height"),
    (dict(lateral_error=-1e-3), "lateral_error"),
    (dict(tilt=-0.01), "tilt"),
    (dict(tilt=0.6), "tilt"),
    (dict(tilt_direction="inwards"), "tilt_direction"),
    (dict(mu=-0.1), "mu"),
    (dict(mu=1.0), "mu"),
    (dict(target_depth=0.0), "target_depth"),
    (dict(force_limit=0.0), "force_limit"),
    (dict(n_steps=5), "n_steps"),
    (dict(wedge_rule="maybe"), "wedge_rule"),
])
def test_bad_input_raises_value_error_naming_the_argument(changes, words):
    with pytest.raises(ValueError, match=words):
        ci.predict_outcome(**with_(**changes))


def test_profile_and_map_reject_bad_input():
    with pytest.raises(ValueError, match="scalar"):
        ci.profile(**with_(tilt=[0.01, 0.02]))
    with pytest.raises(ValueError, match="kind"):
        ci.success_boundary("tilt_tilt", [0.01], [0.01])
    params = {k: v for k, v in SMALL.items() if k not in ("centre_height", "tilt", "wedge_rule")}
    with pytest.raises(ValueError, match="centre_height"):
        ci.success_boundary("tilt_centre_height", [0.01], [0.01], **dict(params, centre_height=0.01))
    with pytest.raises(ValueError, match="increase"):
        ci.success_boundary("tilt_centre_height", [0.01], [0.02, 0.01], **params)


# --------------------------------------------------------------------------- limits


def test_zero_tilt_and_small_error_inserts():
    """No tilt and a small lateral error (inside the clearance, or 0.3 mm onto the
    chamfer), the centre at D/2 or at the root, soft or stiff in tilt: the peg goes in.
    At L = D/2 the chamfer hardly turns the peg, so errors across most of the chamfer
    go in too on a tilt-stiff device; at the root of a soft device a 1.5 mm error turns
    it 1.6° away and it wedges (the mechanism test below)."""
    outcome = ci.predict_outcome(**with_(tilt=0.0, lateral_error=np.array([0.0, 3e-6, 0.3e-3])[:, None, None],
                                         centre_height=np.array([0.006, 0.025])[None, :, None],
                                         angular_stiffness=np.array([5.0, 64.0])[None, None, :]))
    assert (outcome == "inserted").all(), outcome
    half_d = ci.predict_outcome(**with_(tilt=0.0, centre_height=0.006, angular_stiffness=64.0,
                                        lateral_error=np.array([1e-3, 2e-3])))
    assert (half_d == "inserted").all()
    assert ci.predict_outcome(**with_(tilt=0.0, lateral_error=1.5e-3)) == "wedged"


def test_rigid_support_misses_beyond_the_chamfer_and_jams_on_it():
    rigid = dict(lateral_stiffness=1e9, angular_stiffness=1e9, tilt=0.0)
    beyond = SMALL["chamfer_width"] + 6e-6 + 1e-4
    assert ci.predict_outcome(**with_(**rigid, lateral_error=beyond)) == "missed"
    # The same error on a compliant support still misses: nothing has touched yet.
    assert ci.predict_outcome(**with_(tilt=0.0, lateral_error=beyond)) == "missed"
    # On the chamfer a rigid support cannot move sideways: the push needed runs away.
    assert ci.predict_outcome(**with_(**rigid, lateral_error=1e-3)) == "jammed"
    # Inside the clearance it needs no compliance at all.
    assert ci.predict_outcome(**with_(**rigid, lateral_error=3e-6)) == "inserted"


def test_miss_is_exactly_the_outer_corner_beyond_the_chamfer():
    R, r, w = 0.006006, 0.006, SMALL["chamfer_width"]
    theta = SMALL["tilt"]
    edge = R + w - r * np.cos(theta)
    errors = edge * np.array([1 - 1e-6, 1 + 1e-6])
    assert ci.misses_chamfer(0.012, 12e-6, w, errors, theta).tolist() == [False, True]
    outcome = ci.predict_outcome(**with_(lateral_error=errors))
    assert outcome[1] == "missed" and outcome[0] != "missed"


def test_wedging_threshold_is_l_equal_mu_d():
    """λ = l/(μD) (Whitney) is App. B's l/(2rμ) (B-7, B-9) with D = 2r; wedging is
    possible up to l = μD and not beyond."""
    D, mu = 0.012, 0.1
    l = mu * D * np.array([1 - 1e-9, 1 + 1e-9])
    assert ci.wedging_condition(l, D, mu).tolist() == [True, False]
    np.testing.assert_allclose(ci.wedging_lambda(l, D, mu), pegs.wedging_ratio(l, D / 2, mu), rtol=1e-15)
    assert ci.wedging_lambda(l[0], D, 0.0) == np.inf


def test_wedged_profile_stops_at_first_two_point_contact_below_mu_d():
    """The profile's λ is the contact spacing over μD, from the exact two-point
    geometry of forceasm.pegs; wedged ⇔ the first two-point contact has λ ≤ 1."""
    R, r = 0.006006, 0.006
    for params, expected in ((with_(centre_height=0.006), "wedged"), (SMALL, "inserted")):
        prof = ci.profile(**params)
        assert prof.outcome == expected
        two_point = np.flatnonzero(prof.contact == "A+bore,B-")
        assert two_point.size
        first = two_point[0]
        theta, depth = prof.tilt[first], prof.depth[first]
        assert depth == pytest.approx(pegs.two_point_depth(theta, R, r), rel=1e-9)  # exact geometry
        spacing = depth - r * np.sin(theta)  # tip corner A+ to the mouth edge B-
        assert prof.lam[first] == pytest.approx(spacing / (0.1 * 0.012), rel=1e-12)
        assert (prof.lam[first] <= 1) == (expected == "wedged")
        if expected == "wedged":
            assert first == len(prof.depth) - 1  # the peg stops there


def test_two_point_sliding_wrench_is_on_the_lp_boundary_of_the_exact_contacts():
    """Independent statics check: in two-point contact (A+ on the wall, B- on the peg's
    side) the support's wrench with the push the model reports is exactly at the edge
    of what the friction cones of forceasm.pegs.two_point_contacts can hold (the B-10
    sliding line at finite tilt): a little less push is held, a little more slides. At
    the first two-point contact the exact wedge test (B-5) agrees with λ ≤ 1."""
    R, r, L, kx, kt = 0.006006, 0.006, 0.025, 7500.0, 5.0
    theta0 = SMALL["tilt"]
    prof = ci.profile(**with_(target_depth=0.01))
    rows = np.flatnonzero(prof.contact == "A+bore,B-")
    assert rows.size > 20
    for i in rows[::8]:
        y, theta, push = prof.lateral[i], prof.tilt[i], prof.push[i]
        lateral = -kx * (y - L * np.sin(theta) - (1e-3 - L * np.sin(theta0)))
        contacts = pegs.two_point_contacts(theta, R, r, 0.1)
        assert contacts.depth == pytest.approx(prof.depth[i], rel=1e-9)

        def held(scale):  # the wrench at the tip, in the tip frame of forceasm.pegs
            f2 = -scale * push * np.sin(theta) + lateral * np.cos(theta)
            f1 = scale * push * np.cos(theta) + lateral * np.sin(theta)
            return pegs.contact_forces_lp([f1, f2, -L * f2 - kt * (theta - theta0)], contacts) is not None

        assert held(1 - 1e-3) and not held(1 + 1e-3)
    first = rows[0]
    assert not pegs.wedging_possible_exact(prof.tilt[first], R, r, 0.1) and prof.lam[first] > 1
    wedged = ci.profile(**with_(centre_height=0.006))
    assert wedged.lam[-1] <= 1 and pegs.wedging_possible_exact(wedged.tilt[-1], R, r, 0.1)


def test_bore_phase_agrees_with_pegs_insertion_force_profile_when_untilted():
    """Untilted at rest, once in the bore the state is that of
    forceasm.pegs.insertion_force_profile (its small-angle model of the bore alone)."""
    params = with_(tilt=0.0, angular_stiffness=64.0, centre_height=0.006)
    prof = ci.profile(**params)
    bore = prof.depth > 0
    ref = pegs.insertion_force_profile(prof.depth[bore], hole_radius=0.006006, peg_radius=0.006, mu=0.1,
                                       lateral_stiffness=7500.0, angular_stiffness=64.0, centre_distance=0.006,
                                       lateral_error=1e-3, angular_error=0.0)
    labels = [c.replace("bore", "").replace(",", "") for c in prof.contact[bore]]
    assert labels == [str(c) for c in ref.contact]
    # The models differ by first-order terms in θ (≈ 6e-4 rad) beside μ = 0.1.
    np.testing.assert_allclose(prof.tilt[bore], ref.tilt, rtol=2e-3)
    np.testing.assert_allclose(prof.lateral[bore], ref.lateral, rtol=1e-3)
    np.testing.assert_allclose(prof.push[bore], ref.axial_force, rtol=1e-2)


def test_chamfer_rule_reaction_through_half_a_diameter():
    """Frictionless 45° chamfer: the reaction passes D/2 above the tip (Pham §6.4,
    forceasm.pegs.effective_length_ratio), so a centre there carries the peg across
    without turning it; a lower centre turns it towards, a higher one away. With
    friction the neutral height is D·L/D(45°, μ)."""
    D = 0.012
    for mu in (0.0, 0.1):
        neutral = D * pegs.effective_length_ratio(np.pi / 4, mu)
        assert ci.chamfer_moment_arm(D, neutral, mu) == pytest.approx(0.0, abs=1e-15)
        for height, sign in ((neutral, 0), (0.7 * neutral, 1), (1.5 * neutral, -1)):
            prof = ci.profile(**with_(tilt=0.0, mu=mu, centre_height=height, target_depth=2e-4, n_steps=80))
            on_chamfer = prof.contact == "A+ch"
            assert on_chamfer.sum() > 10
            tilt = prof.tilt[on_chamfer]
            if sign == 0:
                assert np.abs(tilt).max() < 1e-12
            else:
                assert (np.sign(tilt[1:]) == sign).all() and abs(tilt[-1]) > 1e-4
    assert pegs.effective_length_ratio(np.pi / 4) == pytest.approx(0.5)


# --------------------------------------------------------------------------- mechanism


def test_root_mounting_on_a_soft_device_depends_on_the_tilt_direction():
    """Centre at the root (L = 25 mm) of a 12 mm peg on a 5 N·m/rad device: the chamfer
    reaction's moment about O tilts the peg away by about 0.9° (the first-order
    chamfer_turn), straightening a 1.5° tilt towards the axis and worsening one away
    from it."""
    towards = ci.profile(**SMALL)
    away = ci.profile(**with_(tilt_direction="away"))
    assert (towards.outcome, away.outcome) == ("inserted", "wedged")
    at_mouth = lambda prof: prof.tilt[np.flatnonzero(prof.contact == "A+ch")[-1]]  # end of the crossing
    turn = ci.chamfer_turn(0.012, 12e-6, 7500.0, 5.0, 0.025, 1e-3, 0.1)
    # its limits: no turn at L = L* (Pham's rule), a pivot about O for a soft tilt
    neutral = 0.012 * pegs.effective_length_ratio(np.pi / 4, 0.1)
    assert ci.chamfer_turn(0.012, 12e-6, 7500.0, 5.0, neutral, 1e-3, 0.1) == 0.0
    assert ci.chamfer_turn(0.012, 12e-6, 7500.0, 1e-9, 0.025, 1e-3, 0.1) == pytest.approx(-(1e-3 - 6e-6) / 0.025)
    assert np.degrees(at_mouth(towards)) == pytest.approx(np.degrees(SMALL["tilt"] + turn), abs=0.1)
    assert np.degrees(at_mouth(away)) == pytest.approx(np.degrees(-SMALL["tilt"] + turn), abs=0.1)
    # The same peg held at L = D/2 keeps its tilt across the chamfer and wedges either way.
    assert ci.predict_outcome(**with_(centre_height=0.006, tilt_direction="away")) == "wedged"
    assert ci.predict_outcome(**with_(centre_height=0.006)) == "wedged"


def test_profile_is_continuous_within_a_contact_mode_and_ends_where_the_peg_stops():
    """θ and y change smoothly while the contacts stay the same; they may jump where
    the contacts change (the corner dropping off the chamfer onto the bore wall turns
    the reaction through 45°: a quasi-static model has no time to spread that)."""
    prof = ci.profile(**SMALL)
    assert prof.depth[-1] == pytest.approx(ci.default_target_depth(0.012))
    assert np.all(np.diff(prof.depth) > 0)
    same = prof.contact[1:] == prof.contact[:-1]
    assert np.abs(np.diff(prof.lateral))[same].max() < 0.1e-3
    assert np.abs(np.diff(prof.tilt))[same].max() < np.radians(0.1)
    assert np.all(prof.push >= 0) and np.isfinite(prof.push).all()


def test_success_map_band():
    m = ci.success_boundary("tilt_centre_height", [0.006, 0.025], np.radians([0.5, 1.0, 1.5, 2.0]),
                            **{k: v for k, v in SMALL.items() if k not in ("centre_height", "tilt")})
    assert m.outcome.tolist()[1] == ["wedged", "inserted", "inserted", "wedged"]
    assert m.outcome.shape == (2, 4) and m.inserted.tolist()[1] == [False, True, True, False]
    assert np.degrees(m.lower[1]) == pytest.approx(0.75) and np.degrees(m.upper[1]) == pytest.approx(1.75)
    mu_map = ci.success_boundary("mu_tilt", np.radians([1.0]), [0.0, 0.1],
                                 **{k: v for k, v in SMALL.items() if k not in ("mu", "tilt")})
    assert mu_map.outcome.shape == (1, 2)


def test_sliding_rule_follows_the_sliding_solution_through_a_possible_wedge():
    """The Plate 6.1 peg (50.00 mm in 50.02 mm) at its root (L = 50 mm) on the soft
    device, 1 mm and 1.5° towards: two-point contact comes at λ ≈ 0.3 < 1, where
    Whitney's rule calls it wedged; the sliding solution goes on with a push of a few
    newtons, and the sliding rule (the Drake trials' classification) inserts it. On
    the 64 N·m/rad device the couple needed to turn the peg against K_θ in two-point
    contact drives the push past 100 N at λ < 1: wedged by either rule."""
    plate = with_(peg_diameter=0.05, diametral_clearance=20e-6, centre_height=0.05)
    whitney, sliding = ci.profile(**plate), ci.profile(**dict(plate, wedge_rule="sliding"))
    assert (whitney.outcome, sliding.outcome) == ("wedged", "inserted")
    first = np.flatnonzero(np.isfinite(sliding.lam))[0]
    assert sliding.lam[first] < 1 and whitney.lam[-1] == sliding.lam[first]
    assert np.nanmax(sliding.push) < 20.0
    stiff = ci.profile(**dict(plate, wedge_rule="sliding", angular_stiffness=64.0))
    assert stiff.outcome == "wedged" and stiff.push[-1] > 100.0 and stiff.lam[-1] <= 1
    assert ci.predict_outcome(**dict(plate, angular_stiffness=64.0)) == "wedged"


def test_no_leap_to_a_far_branch_of_the_closure_equations():
    """Regression: a 0.35° tilt towards at L = D/2 rides on the mouth edge B+ until its
    tilt passes zero and the peg lies flat on the wall (A+bore,B+); the two-point
    closure A−ch,B+ also has a root there, at −14° and 0.5 mm off the axis, which the
    peg cannot reach in one step and must not be taken."""
    prof = ci.profile(**with_(tilt=np.radians(0.35), centre_height=0.006, wedge_rule="sliding"))
    assert prof.outcome == "inserted"
    assert "A+bore,B+" in set(prof.contact) and np.abs(prof.tilt).max() < np.radians(0.5)


# --------------------------------------------------------------------------- properties


@SETTINGS
@given(e0=st.floats(0.0, 4e-3), theta_deg=st.floats(0.0, 3.0), towards=st.booleans(),
       kx=st.floats(1e3, 1e5), L=st.floats(0.0, 0.1))
def test_missed_exactly_when_the_corner_is_beyond_the_chamfer(e0, theta_deg, towards, kx, L):
    params = with_(lateral_error=e0, tilt=np.radians(theta_deg), tilt_direction="towards" if towards else "away",
                   lateral_stiffness=kx, centre_height=L, n_steps=40)
    missed = e0 + 0.006 * np.cos(np.radians(theta_deg)) >= 0.006006 + 2.5e-3
    assert (ci.predict_outcome(**params) == "missed") == missed


@SETTINGS
@given(e0=st.floats(0.0, 2e-3), theta_deg=st.floats(0.0, 2.5), L=st.floats(0.0, 0.05),
       kt=st.floats(1.0, 300.0), towards=st.booleans())
def test_frictionless_pegs_never_wedge(e0, theta_deg, L, kt, towards):
    """λ = l/(μD) is infinite at μ = 0 (B-7): no two-point contact can wedge."""
    outcome = ci.predict_outcome(**with_(mu=0.0, lateral_error=e0, tilt=np.radians(theta_deg), centre_height=L,
                                         angular_stiffness=kt, tilt_direction="towards" if towards else "away",
                                         n_steps=60))
    assert outcome != "wedged"


def test_vectorised_outcome_equals_elementwise():
    tilts = np.radians([0.5, 1.5, 2.5])
    heights = np.array([0.006, 0.025])
    grid = ci.predict_outcome(**with_(tilt=tilts[None, :], centre_height=heights[:, None], n_steps=80))
    for i, height in enumerate(heights):
        for j, tilt in enumerate(tilts):
            assert grid[i, j] == ci.predict_outcome(**with_(tilt=tilt, centre_height=height, n_steps=80))


def test_docstring_examples():
    import doctest

    failures, tried = doctest.testmod(ci, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried >= 10 and failures == 0
