"""Drake is installed and a trivial MultibodyPlant builds and steps."""

from forceasm.sims.common import falling_box


def test_falling_box_matches_free_fall():
    z = falling_box(duration_s=0.5, time_step_s=1e-3)
    # Semi-implicit Euler: z_n = -g h^2 n(n+1)/2, vs the exact -g t^2/2.
    g, h, n = 9.81, 1e-3, 500
    assert abs(z - (-g * h * h * n * (n + 1) / 2)) < 1e-9
