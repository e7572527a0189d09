"""Motion bindings: evaluation against NumPy Bernstein sums, sample() against finite differences."""

import threading
from math import comb

import numpy as np
import pytest

import g4motion
from g4motion import BezierMotion, BSplineMotion, Pose, SlerpMotion
from conftest import random_pose


def random_control_poses(rng, n):
    return np.array([random_pose(rng)[0].coefficients for _ in range(n + 1)])


def bernstein_sum(cp, u):
    n = len(cp) - 1
    return sum(comb(n, i) * (1 - u) ** (n - i) * u**i * cp[i] for i in range(n + 1))


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def central_differences(motion, ts, point, h=1e-5):
    """Velocity and world angular velocity by central differences of positions and matrices."""
    plus = motion.sample(ts + h, point=point)
    minus = motion.sample(ts - h, point=point)
    velocity = (plus["position"] - minus["position"]) / (2 * h)
    omegas = []
    for sp, sm, s in zip(plus["pose"], minus["pose"], motion.sample(ts)["pose"]):
        rp, rm, r = (Pose(c).matrix()[:3, :3] for c in (sp, sm, s))
        w = (rp - rm) / (2 * h) @ r.T  # Ω× = R' Rᵀ
        omegas.append([w[2, 1], w[0, 2], w[1, 0]])
    return velocity, np.array(omegas)


@pytest.mark.parametrize("degree", [1, 3, 5])
def test_bezier_evaluates_the_bernstein_sum(rng, degree):
    cp = random_control_poses(rng, degree)
    m = BezierMotion(cp, domain=(1.0, 3.0))
    assert m.degree == degree and m.domain == (1.0, 3.0)
    np.testing.assert_array_equal(m.control_poses, cp)
    for t in np.linspace(1, 3, 9):
        np.testing.assert_allclose(m.evaluate(t).coefficients, bernstein_sum(cp, (t - 1) / 2), atol=1e-13)
        np.testing.assert_allclose(m(t).coefficients, m.evaluate(t).coefficients)
    # S'(t0) = n/(t1 − t0) (S1 − S0).
    np.testing.assert_allclose(m.derivative(1.0).coefficients, degree / 2 * (cp[1] - cp[0]), atol=1e-13)


def test_sample_matches_finite_differences(rng):
    cp = random_control_poses(rng, 4)
    m = BezierMotion(cp, reference_point=(0.3, -0.2, 0.5))
    ts = np.linspace(0.05, 0.95, 13)
    s = m.sample(ts)
    assert set(s) == {"t", "pose", "position", "velocity", "angular_velocity", "angle", "axis", "axis_defined",
                      "acceleration", "angular_acceleration"}
    assert s["pose"].shape == (13, 8) and s["position"].shape == (13, 3) and s["angle"].shape == (13,)
    assert s["acceleration"].shape == (13, 3) and s["angular_acceleration"].shape == (13, 3)
    np.testing.assert_array_equal(s["t"], ts)
    for i, t in enumerate(ts):
        np.testing.assert_allclose(s["pose"][i], m.evaluate(t).coefficients, atol=1e-14)
        np.testing.assert_allclose(s["position"][i], m.evaluate(t).transform([0.3, -0.2, 0.5]), atol=1e-12)
        r, a, g = m.evaluate(t).position_axis_angle()
        np.testing.assert_allclose(s["axis"][i], a, atol=1e-14)
        assert s["angle"][i] == pytest.approx(g, abs=1e-14)
    velocity, omega = central_differences(m, ts, point=(0.3, -0.2, 0.5))
    scale = 1 + np.abs(s["velocity"]).max()
    np.testing.assert_allclose(s["velocity"], velocity, atol=1e-6 * scale)
    np.testing.assert_allclose(s["angular_velocity"], omega, atol=1e-6 * (1 + np.abs(omega).max()))
    # Another point of the body: v(p) = v(0) + Ω × (position(p) − position(0)).
    p = np.array([1.0, 2.0, -1.0])
    sp, s0 = m.sample(ts, point=p), m.sample(ts, point=(0, 0, 0))
    expected = s0["velocity"] + np.cross(s0["angular_velocity"], sp["position"] - s0["position"])
    np.testing.assert_allclose(sp["velocity"], expected, atol=1e-10 * scale)


def test_sample_accelerations_match_central_differences_of_the_velocities(rng):
    # The acceleration of the body point and the world angular acceleration against central
    # differences of the sampled velocity and angular velocity (error h²/6·|third derivative| plus
    # rounding ε|v|/h, both ≈ 1e-9 here with h = 1e-5; tolerance 1e-6 of the scale).
    cp = random_control_poses(rng, 5)
    point = (0.3, -0.2, 0.5)
    m = BezierMotion(cp, domain=(0.0, 2.0))
    ts = np.linspace(0.1, 1.9, 11)
    h = 1e-5
    s, plus, minus = m.sample(ts, point=point), m.sample(ts + h, point=point), m.sample(ts - h, point=point)
    dv = (plus["velocity"] - minus["velocity"]) / (2 * h)
    dw = (plus["angular_velocity"] - minus["angular_velocity"]) / (2 * h)
    assert np.abs(s["acceleration"]).max() > 0.1 and np.abs(s["angular_acceleration"]).max() > 0.1
    np.testing.assert_allclose(s["acceleration"], dv, atol=1e-6 * (1 + np.abs(dv).max()))
    np.testing.assert_allclose(s["angular_acceleration"], dw, atol=1e-6 * (1 + np.abs(dw).max()))
    # Another point of the body: a(p) = a(0) + α × d + Ω × (Ω × d), d = position(p) − position(0).
    s0 = m.sample(ts, point=(0, 0, 0))
    d = s["position"] - s0["position"]
    w = s0["angular_velocity"]
    expected = s0["acceleration"] + np.cross(s0["angular_acceleration"], d) + np.cross(w, np.cross(w, d))
    np.testing.assert_allclose(s["acceleration"], expected, atol=1e-9 * (1 + np.abs(expected).max()))
    np.testing.assert_array_equal(s["angular_acceleration"], s0["angular_acceleration"])


def test_sample_uniform_parameters(rng):
    m = BezierMotion(random_control_poses(rng, 3), domain=(-1, 2))
    s = m.sample(n=7)
    np.testing.assert_allclose(s["t"], np.linspace(-1, 2, 7), atol=1e-15)
    assert s["t"][0] == -1 and s["t"][-1] == 2
    assert m.sample(np.array(0.5))["pose"].shape == (1, 8)
    assert m.sample([])["pose"].shape == (0, 8)


def test_sample_from_threads_agrees(rng):
    m = BezierMotion(random_control_poses(rng, 4))
    ts = np.linspace(0, 1, 20001)
    expected = m.sample(ts)["velocity"]
    results = [None] * 4

    def work(k):
        results[k] = m.sample(ts)["velocity"]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


def test_bspline_single_span_equals_bezier(rng):
    cp = random_control_poses(rng, 3)
    b = BSplineMotion(cp, [0, 0, 0, 0, 1, 1, 1, 1], 3)
    z = BezierMotion(cp)
    assert b.degree == 3 and b.domain == (0.0, 1.0)
    np.testing.assert_array_equal(b.knots, [0, 0, 0, 0, 1, 1, 1, 1])
    for t in np.linspace(0, 1, 7):
        np.testing.assert_allclose(b.evaluate(t).coefficients, z.evaluate(t).coefficients, atol=1e-13)
    np.testing.assert_allclose(b.sample(n=5)["velocity"], z.sample(n=5)["velocity"], atol=1e-11)


def test_bspline_clamped_uniform_and_its_sample(rng):
    cp = random_control_poses(rng, 6)  # 7 poses, degree 3: knots 0,0,0,0,1/4,1/2,3/4,1,1,1,1
    b = BSplineMotion.clamped_uniform(cp, 3, domain=(0, 2))
    np.testing.assert_allclose(b.knots, [0, 0, 0, 0, 0.5, 1, 1.5, 2, 2, 2, 2])
    np.testing.assert_allclose(b.evaluate(0).coefficients, cp[0], atol=1e-14)
    np.testing.assert_allclose(b.evaluate(2).coefficients, cp[-1], atol=1e-14)
    ts = np.linspace(0.1, 1.9, 9)
    velocity, omega = central_differences(b, ts, point=(0, 0, 0))
    s = b.sample(ts)
    np.testing.assert_allclose(s["velocity"], velocity, atol=1e-6 * (1 + np.abs(velocity).max()))
    np.testing.assert_allclose(s["angular_velocity"], omega, atol=1e-6 * (1 + np.abs(omega).max()))


def test_slerp_motion(rng):
    cp = random_control_poses(rng, 2)
    s = SlerpMotion(cp)
    x = rng.normal(size=(4, 3))
    np.testing.assert_allclose(s.evaluate(0).transform(x), Pose(cp[0]).transform(x), atol=1e-12)
    np.testing.assert_allclose(s.evaluate(1).transform(x), Pose(cp[2]).transform(x), atol=1e-12)
    ts = np.linspace(0.1, 0.9, 5)
    velocity, omega = central_differences(s, ts, point=(0, 0, 0))
    out = s.sample(ts)
    np.testing.assert_allclose(out["velocity"], velocity, atol=1e-6 * (1 + np.abs(velocity).max()))
    np.testing.assert_allclose(out["angular_velocity"], omega, atol=1e-6 * (1 + np.abs(omega).max()))
    with pytest.raises(ValueError, match="order 3"):
        s.derivative(0.5, 4)


def test_motion_file_round_trip(rng):
    m = BSplineMotion.clamped_uniform(random_control_poses(rng, 5), 3, reference_point=(1, 2, 3))
    d = m.to_dict()
    assert d["motion"] == "bspline" and d["degree"] == 3
    back = g4motion.load_motion(d)
    assert isinstance(back, BSplineMotion)
    np.testing.assert_array_equal(back.control_poses, m.control_poses)
    np.testing.assert_array_equal(back.knots, m.knots)
    np.testing.assert_array_equal(back.reference_point, [1, 2, 3])
    text_back = g4motion.load_motion(m.to_json())
    np.testing.assert_array_equal(text_back.control_poses, m.control_poses)
    assert isinstance(g4motion.load_motion(BezierMotion(random_control_poses(rng, 2)).to_dict()), BezierMotion)
    assert isinstance(g4motion.load_motion(SlerpMotion(random_control_poses(rng, 2)).to_dict()), SlerpMotion)


def test_motion_bad_input(rng):
    cp = random_control_poses(rng, 3)
    with pytest.raises(ValueError, match=r"\(n \+ 1, 8\)"):
        BezierMotion(cp[:, :7])
    with pytest.raises(ValueError):
        BezierMotion(cp.ravel())
    with pytest.raises(ValueError):
        BezierMotion(cp[:1])  # one pose: no motion
    with pytest.raises(ValueError, match="finite"):
        BezierMotion(np.full((3, 8), np.nan))
    with pytest.raises(ValueError, match="domain"):
        BezierMotion(cp, domain=(1, 0))
    with pytest.raises(TypeError):
        BezierMotion("poses")
    with pytest.raises(ValueError, match="knots"):
        BSplineMotion(cp, [0, 0, 0, 1, 1, 1], 3)
    with pytest.raises(ValueError, match="non-decreasing"):
        BSplineMotion(cp, [0, 0, 0, 0, 1, 1, 1, 0.5], 3)
    with pytest.raises(ValueError, match="zero weight"):
        SlerpMotion(np.vstack([cp[:2], np.zeros((1, 8))]))
    m = BezierMotion(cp)
    with pytest.raises(ValueError, match="outside the domain"):
        m.evaluate(1.5)
    with pytest.raises(ValueError, match="outside the domain"):
        m.sample([0.5, 2.0])
    with pytest.raises(ValueError, match="1-D"):
        m.sample(np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        m.sample([0.5], point=(1, 2))
    with pytest.raises(ValueError):
        m.sample()
    with pytest.raises(ValueError):
        m.sample([0.5], n=3)
    with pytest.raises(TypeError):
        m.sample([{}])
    with pytest.raises(TypeError):
        m.sample("0.5")
    with pytest.raises(ValueError, match="/control_poses/0"):
        g4motion.load_motion({"motion": "bezier", "degree": 1, "control_poses": [[1, 2], [1] * 8]})
    # JSON text with a key given twice is refused at that key (a dict cannot hold one twice).
    text = '{"motion": "bezier", "degree": 1, "degree": 1, "control_poses": [[1,0,0,0,0,0,0,0], [1,0,0,0,0,0,0,0]]}'
    with pytest.raises(g4motion.InputError, match=r'^/degree: duplicate key "degree"'):
        g4motion.load_motion(text)


def test_degenerate_norm_is_a_value_error():
    # S(½) = ½(1 + (−1)) = 0: the norm S̄S vanishes; sample names t as `g4motion sample` does.
    m = BezierMotion([[1, 0, 0, 0, 0, 0, 0, 0], [-1, 0, 0, 0, 0, 0, 0, 0]])
    with pytest.raises(ValueError, match="t = 0.5"):
        m.sample([0.0, 0.5])


def test_poses_alone(rng):
    cp = random_control_poses(rng, 4)
    m = BezierMotion(cp, domain=(0.0, 2.0))
    ts = np.linspace(0.0, 2.0, 17)
    p = m.poses(ts)
    assert p.shape == (17, 8)
    np.testing.assert_array_equal(p, m.sample(ts)["pose"])
    # The uniform sampler (Taylor form about the mid-parameter) agrees with the Bernstein sum.
    u = m.poses(n=17)
    np.testing.assert_allclose(u, np.array([bernstein_sum(cp, t / 2) for t in ts]), atol=1e-13)
    del m  # the array owns its poses
    assert np.isfinite(u).all() and u.shape == (17, 8)
    b = BSplineMotion.clamped_uniform(random_control_poses(rng, 5), 3)
    np.testing.assert_allclose(b.poses(n=5), b.poses(np.linspace(0, 1, 5)), atol=1e-15)
    s = SlerpMotion(random_control_poses(rng, 2))
    np.testing.assert_allclose(s.poses([0.25])[0], s.evaluate(0.25).coefficients, atol=1e-15)
    with pytest.raises(ValueError, match="outside the domain"):
        b.poses([1.5])
    with pytest.raises(ValueError):
        b.poses(n=0)
    # The limit on samples per call (io/limits.hpp: 10⁷), refused before anything is allocated.
    with pytest.raises(ValueError, match="between 1 and 10000000"):
        b.poses(n=10_000_001)
    with pytest.raises(ValueError, match="between 1 and 10000000"):
        b.sample(n=10_000_001)
