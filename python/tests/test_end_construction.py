"""Theorem 5.1 (end_control_pose) against the derivative of the motion it builds."""

import numpy as np
import pytest

import g4motion
from g4motion import BezierMotion, Pose
from conftest import random_pose


def start_kinematics(s0, s1, degree, domain, point, rng):
    """v and Ω at t0 of a Bézier motion S0, S1, (anything): they depend on S0 and S1 only."""
    others = [random_pose(rng)[0].coefficients for _ in range(degree - 1)]
    m = BezierMotion(np.array([s0.coefficients, s1.coefficients, *others]), domain=domain)
    s = m.sample([domain[0]], point=point)
    return s["velocity"][0], s["angular_velocity"][0]


@pytest.mark.parametrize("degree,domain", [(3, (0.0, 1.0)), (4, (0.0, 2.5)), (2, (-1.0, 1.0))])
def test_start_meets_the_velocities(rng, degree, domain):
    for _ in range(10):
        s0, _, _ = random_pose(rng)
        point = rng.normal(size=3)
        v = rng.normal(size=3) * 2
        rate = degree / (domain[1] - domain[0])
        w = rng.normal(size=3)
        w *= rng.uniform(0, 1.9 * rate) / np.linalg.norm(w)  # |Ω| < 2m
        s1 = g4motion.end_control_pose(s0, v, w, degree, domain=domain, reference_point=point)
        na, nb = s1.norm()
        assert na == pytest.approx(1.0, abs=1e-12) and nb == pytest.approx(0.0, abs=1e-11)
        vv, ww = start_kinematics(s0, s1, degree, domain, point, rng)
        np.testing.assert_allclose(vv, v, atol=1e-10)
        np.testing.assert_allclose(ww, w, atol=1e-10)
        # The other root (cos β0 < 0) meets them too.
        s1n = g4motion.end_control_pose(s0, v, w, degree, domain=domain, reference_point=point, root="negative_cos")
        vv, ww = start_kinematics(s0, s1n, degree, domain, point, rng)
        np.testing.assert_allclose(vv, v, atol=1e-9)
        np.testing.assert_allclose(ww, w, atol=1e-9)


def test_far_end_meets_the_velocities(rng):
    for _ in range(10):
        sn, _, _ = random_pose(rng)
        v = rng.normal(size=3)
        w = rng.normal(size=3)
        w *= 4.0 / np.linalg.norm(w)
        snm1 = g4motion.end_control_pose(sn, v, w, 3, end="end")
        s0, s1 = (random_pose(rng)[0].coefficients for _ in range(2))
        m = BezierMotion(np.array([s0, s1, snm1.coefficients, sn.coefficients]))
        s = m.sample([1.0])
        np.testing.assert_allclose(s["velocity"][0], v, atol=1e-10)
        np.testing.assert_allclose(s["angular_velocity"][0], w, atol=1e-10)


def test_family_meets_the_velocities_for_any_omega(rng):
    s0, _, _ = random_pose(rng)
    v = np.array([1.0, -2.0, 0.5])
    w = np.array([7.0, 1.0, -2.0])  # |Ω| > 2·3: no unit solution
    with pytest.raises(g4motion.InfeasibleEndError):
        g4motion.end_control_pose(s0, v, w, 3)
    for free in (None, (1.0, 0.3), (-2.0, 0.0)):
        s1 = g4motion.end_control_pose_family(s0, v, w, 3, free=free)
        vv, ww = start_kinematics(s0, s1, 3, (0.0, 1.0), (0, 0, 0), rng)
        np.testing.assert_allclose(vv, v, atol=1e-10)
        np.testing.assert_allclose(ww, w, atol=1e-10)
    # The family through the unit free parts is the unit solution.
    w_ok = w / np.linalg.norm(w) * 3.0
    m = 3.0
    cb = np.sqrt(1 - (np.linalg.norm(w_ok) / (2 * m)) ** 2)
    unit = g4motion.end_control_pose(s0, v, w_ok, 3)
    fam = g4motion.end_control_pose_family(s0, v, w_ok, 3, free=(cb, w_ok @ v / (4 * m * m * cb)))
    np.testing.assert_allclose(fam.coefficients, unit.coefficients, atol=1e-13)


def test_infeasible_end_error_carries_the_smallest_degree():
    with pytest.raises(g4motion.InfeasibleEndError) as info:
        g4motion.end_control_pose(Pose(), [1, 0, 0], [7, 0, 0], 3)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.degree == 4 and e.omega_norm == pytest.approx(7.0) and e.rate == pytest.approx(3.0)
    assert e.pointer is None
    g4motion.end_control_pose(Pose(), [1, 0, 0], [7, 0, 0], e.degree)  # feasible now
    with pytest.raises(g4motion.InfeasibleEndError) as info:
        g4motion.end_control_pose(Pose(), [1, 0, 0], [7, 0, 0], 3, domain=(0.0, 2.0))
    assert info.value.degree == 8  # |Ω| < 2n/(t1 − t0) needs n > 7
    with pytest.raises(g4motion.InfeasibleEndError) as info:
        g4motion.end_control_pose(Pose(), [0, 0, 0], [6, 0, 0], 3)  # |Ω| = 2n exactly
    assert info.value.degree == 4


def test_end_construction_bad_input():
    with pytest.raises(ValueError, match="degree"):
        g4motion.end_control_pose(Pose(), [0, 0, 0], [0, 0, 0], 0)
    with pytest.raises(ValueError, match="velocity"):
        g4motion.end_control_pose(Pose(), [0, 0], [0, 0, 0], 3)
    with pytest.raises(ValueError, match="root"):
        g4motion.end_control_pose(Pose(), [0, 0, 0], [0, 0, 0], 3, root="both")
    with pytest.raises(ValueError, match="end"):
        g4motion.end_control_pose(Pose(), [0, 0, 0], [0, 0, 0], 3, end="middle")
    with pytest.raises(ValueError, match="domain"):
        g4motion.end_control_pose(Pose(), [0, 0, 0], [0, 0, 0], 3, domain=(1.0, 1.0))
    with pytest.raises(ValueError, match="finite"):
        g4motion.end_control_pose(Pose(), [np.inf, 0, 0], [0, 0, 0], 3)
    with pytest.raises(ValueError, match="zero norm"):
        g4motion.end_control_pose(Pose(np.zeros(8)), [0, 0, 0], [0, 0, 0], 3)
    with pytest.raises(ValueError, match="free"):
        g4motion.end_control_pose_family(Pose(), [0, 0, 0], [0, 0, 0], 3, free=(0.0, 1.0))
    with pytest.raises(TypeError):
        g4motion.end_control_pose([1, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0], [0, 0, 0], 3)
