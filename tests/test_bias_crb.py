"""Appendix C of Simunovic (1979): exact Fisher information and Cramér–Rao bound of the
2-D bias problem against the closed forms C-45 ... C-52, including the printed errors."""

import numpy as np
import pytest

from forceasm import bias as B


def measurement(theta, phi, n):
    """z(n) of C-26/C-27 as a function of X̃ = (b1, b2', b6, ρ, φ_1..φ_N) (independent of fisher_2d)."""
    b1, b2, b6, rho = theta[:4]
    ang = theta[4:]
    return np.stack([rho * np.sin(ang) + b1, -rho * np.cos(ang) + b2, ang + b6], -1).ravel()


def numeric_fisher(phi, rho, r):
    theta = np.r_[0.0, 0.0, 0.0, rho, phi]
    step = 1e-6
    J = np.stack([(measurement(theta + step * e, phi, phi.size) - measurement(theta - step * e, phi, phi.size)) / (2 * step)
                  for e in np.eye(theta.size)], axis=-1)
    return J.T @ J / r


def test_fisher_matches_central_differences_and_its_schur_complement():
    phi = B.uniform_angles(8, 0.4, 0.2)
    F = B.fisher_2d(phi, 0.7, 1e-3)
    assert np.allclose(F, numeric_fisher(phi, 0.7, 1e-3), rtol=1e-6, atol=1e-3)
    schur = F[:4, :4] - F[:4, 4:] @ np.linalg.solve(F[4:, 4:], F[4:, :4])
    assert np.allclose(schur, B.bias_information_2d(phi, 0.7, 1e-3), rtol=1e-10, atol=1e-6)


def test_c29_entry_sign_from_the_measurement_jacobian():
    """C-29 prints +Σcos x6/r at row 2, column 4; the Jacobian of z2 = −ρ cos φ + b2′ gives −Σcos/r."""
    phi = B.uniform_angles(10, 0.3, 0.1)
    F = numeric_fisher(phi, 0.5, 1e-2)
    expected = -np.cos(phi).sum() / 1e-2
    assert np.isclose(F[1, 3], expected, rtol=1e-6)
    assert np.isclose(F[3, 1], F[1, 3])                       # the printed row 4 already has the minus sign
    assert not np.isclose(F[1, 3], -expected, rtol=0.5)


def test_c29_b6_rho_entry_is_zero():
    """C-29 prints 1 at (3,4) and (4,3), the (b6, ρ) coupling; z6 = φ_n + b6 does not depend on ρ, so both are 0."""
    phi = B.uniform_angles(10, 0.3, 0.1)
    F = numeric_fisher(phi, 0.5, 1e-2)
    assert abs(F[2, 3]) < 1e-9 * np.abs(F).max() and abs(F[3, 2]) < 1e-9 * np.abs(F).max()
    assert np.isclose(F[2, 2], 10 / 1e-2)          # the neighbouring printed entries (N, in units of 1/r) hold
    assert np.isclose(F[2, 4], 1 / 1e-2)           # b6-φ_1: the printed 1 belongs to these columns


def test_c33_b6_rho_entry_vanishes():
    """C-33 prints −Σcos φ_i at (3,4) but 0 at (4,3): both are zero."""
    phi = B.uniform_angles(10, 0.3, 0.1)
    F = numeric_fisher(phi, 0.5, 1e-2)
    schur = F[:4, :4] - F[:4, 4:] @ np.linalg.solve(F[4:, 4:], F[4:, :4])
    scale = np.abs(schur).max()
    assert abs(schur[2, 3]) < 1e-9 * scale and abs(schur[3, 2]) < 1e-9 * scale
    assert abs(np.cos(phi).sum() / 1e-2) > 0.1 * scale        # the printed value would not be negligible


@pytest.mark.parametrize(
    "n, rho, dphi, principal",
    [(50, 0.5, 0.1, (0.049009, 0.054791)), (200, 0.5, 0.1, (0.024500, 0.027390)), (50, 1.0, 0.2, (0.02452, 0.03466))],
)
def test_exact_bound_close_to_c50(n, rho, dphi, principal):
    exact = B.crb_2d_detail(n, rho, dphi, 1e-4)
    closed = B.crb_2d_closed_form(n, rho, dphi, 1e-4)
    assert np.allclose(exact.position_principal, principal, rtol=1e-3)          # independent reference values
    assert np.allclose(exact.position_principal, closed["position"], rtol=5e-3)
    assert np.isclose(exact.rho, closed["rho"], rtol=5e-3)


def test_c52_bias_angle_scales_as_one_over_rho():
    """Over ρ ∈ [0.25, 4] the exact σ(b6) follows √(12r/N)/(ρΔφ), not the printed √(12r/(Nρ))/Δφ."""
    rhos = np.array([0.25, 0.5, 1.0, 2.0, 4.0])
    exact = np.array([B.crb_2d(100, rho, 0.05, 1e-4)[2] for rho in rhos])
    corrected = np.array([B.crb_2d_closed_form(100, rho, 0.05, 1e-4)["b6"] for rho in rhos])
    printed = np.array([B.crb_2d_closed_form(100, rho, 0.05, 1e-4, printed=True)["b6"] for rho in rhos])
    assert np.allclose(exact, corrected, rtol=0.01)
    slope = np.polyfit(np.log(rhos), np.log(exact), 1)[0]
    assert np.isclose(slope, -1.0, atol=0.01)                 # the printed form has slope −1/2
    assert np.all(np.abs(printed / exact - 1)[rhos != 1.0] > 0.25)   # the two forms agree only at ρ = 1


def test_c45_needs_the_square():
    for n, eps in [(20, 0.01), (40, 0.005), (80, 0.002)]:
        L1, _ = B.angle_sums(eps * np.arange(n))
        dphi = n * eps
        assert np.isclose(L1, n**2 * dphi**2 / 12, rtol=0.01)   # C-45 corrected (N² − 1 ≈ N²)
        assert np.isclose(L1, n**2 * (n**2 - 1) * eps**2 / 12, rtol=5e-3)   # next term is O(Δφ⁴)
        assert not np.isclose(L1, n**2 * dphi / 12, rtol=0.5)


@pytest.mark.parametrize("n, expected", [(5, 700), (10, 435600), (20, 233494800)])
def test_c46_polynomial_identity(n, expected):
    brute = sum(i**4 * j**2 - i**3 * j**3 - i**4 * j * k + 2 * i**3 * j**2 * k - i**2 * j**2 * k**2
                for i in range(1, n + 1) for j in range(1, n + 1) for k in range(1, n + 1))
    assert brute == expected == B.c46_polynomial_sum(n)
    assert expected * 2160 == n**3 * (n**2 - 1) ** 2 * (n**2 - 4)


def test_c47_discriminant_and_c49_eigenvalues_converge():
    L1, L2 = B.angle_sums(0.005 * np.arange(40))
    assert np.isclose(4 * L2 / L1**2, 0.2**2 / 15, rtol=0.005)
    ratios = []
    for n in (50, 200, 800):
        cov = B.crb_2d_detail(n, 0.5, 0.1, 1e-4).covariance
        exact = np.sort(1 / np.linalg.eigvalsh(cov[:2, :2]))[::-1]
        ratios.append(exact / B.crb_2d_closed_form(n, 0.5, 0.1, 1e-4)["eigenvalues"])
    assert np.all(np.abs(np.array(ratios) - 1) < 2e-3)
    assert np.all(np.diff(np.abs(np.array(ratios)[:, 0] - 1)) < 0)    # the closed form improves with N


def test_bound_scales_with_noise_and_points():
    base = B.crb_2d(100, 0.5, 0.2, 1e-4)
    assert np.allclose(B.crb_2d(100, 0.5, 0.2, 4e-4), 2 * base)           # ∝ √r
    assert np.allclose(B.crb_2d(400, 0.5, 0.2, 1e-4), base / 2, rtol=0.01)  # ∝ 1/√N


def test_bound_bad_input():
    with pytest.raises(ValueError, match="n_points"):
        B.crb_2d(2, 0.5, 0.1, 1e-4)
    with pytest.raises(ValueError, match="rho"):
        B.crb_2d(10, -0.5, 0.1, 1e-4)
    with pytest.raises(ValueError, match="r must"):
        B.crb_2d(10, 0.5, 0.1, np.nan)
    with pytest.raises(ValueError, match="dphi"):
        B.crb_2d(10, 0.5, 0.0, 1e-4)


def test_appendix_c_bound_is_below_the_contact_surface_bound():
    """App. C knows the pivot (one unknown per pose); the estimators only know the contact surface (two)."""
    phi = np.linspace(0.1, 0.7, 100)
    x = B.pivot_contact_points(phi, 1.0, 0.012)
    surface = np.sqrt(np.diag(B.constrained_bias_crb(x, np.zeros(3), 1e-6, B.PlanarContactModel(0.012))))
    pivot = B.crb_2d(100, 1.0, 0.6 * 100 / 99, 1e-6, phi_start=0.1)
    assert np.all(surface >= pivot * 0.999)
    assert surface[0] > 3 * pivot[0]


def test_sums_reject_degenerate_inputs():
    with pytest.raises(ValueError, match="at least 2 angles"):
        B.angle_sums([0.1])
    with pytest.raises(ValueError, match="phi"):
        B.angle_sums([0.0, np.nan])
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="positive integer"):
            B.c46_polynomial_sum(bad)
