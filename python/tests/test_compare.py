"""The comparison methods of `g4motion compare`: methods(), method_motion(), compare().

Checked against independent results: solve() for g4_bezier, the spec's own poses and velocities
(through Pose.from_position_axis_angle), finite differences of evaluate(), and the rows' own
definitions (energy_ratio = energy_acc / the optimum's, path_length against a NumPy polyline).
"""

import copy
import json

import numpy as np
import pytest

import g4motion
from conftest import SOURCE_DIR

pytestmark = pytest.mark.skipif(
    not g4motion.has_compare,
    reason="the extension was built without g4motion::experiments (G4MOTION_BUILD_CLI off)")

SPECS = SOURCE_DIR / "papers" / "mullineux2018" / "specs"

ROW_FIELDS = {
    "problem", "method", "ok", "reason", "residual_position", "residual_rotation",
    "residual_velocity", "residual_angular_velocity", "energy_acc", "energy_ratio",
    "energy_swept", "max_speed", "max_angular_speed", "path_length", "world_frame_defect",
    "body_frame_defect", "construct_us", "eval_ns", "path_deviation", "energy_error",
    "homotopy_classes", "meets_constraints",
}


def load_spec(name):
    with open(SPECS / f"{name}.json", encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture(scope="module")
def spec1():
    return load_spec("example1")


@pytest.fixture(scope="module")
def spec3():
    return load_spec("example3")


def test_the_registry():
    names = [name for name, _ in g4motion.methods()]
    assert names[0] == "g4_bezier" and "zefran_kumar" in names
    assert all(isinstance(d, str) and d for _, d in g4motion.methods())
    claims = {n: g4motion.method_claims(n) for n in names}
    # The default: every registered method that is not expensive.
    assert g4motion.default_methods() == [n for n in names if "expensive" not in claims[n]["roles"]]
    # One reference optimum and one path reference.
    for role in ("reference_optimum", "path_reference"):
        assert sum(role in c["roles"] for c in claims.values()) == 1
    with pytest.raises(ValueError):
        g4motion.method_claims("no_such_method")


def test_g4_bezier_is_the_solve_motion(spec1):
    m = g4motion.method_motion(spec1, "g4_bezier")
    s = g4motion.solve(spec1)
    assert isinstance(m, g4motion.ComparedMotion) and m.method == "g4_bezier"
    assert m.domain == s.domain == (0.0, 1.0)
    np.testing.assert_array_equal(m.breakpoints, [0.0, 1.0])
    for t in np.linspace(0.0, 1.0, 17):
        np.testing.assert_allclose(m.evaluate(t).coefficients, s.evaluate(t).coefficients, rtol=0, atol=1e-12)
        np.testing.assert_allclose(m(t).coefficients, s(t).coefficients, rtol=0, atol=1e-12)
        for k in (0, 1, 2):
            np.testing.assert_allclose(m.derivative(t, k).coefficients, s.derivative(t, k).coefficients,
                                       rtol=1e-12, atol=1e-12)
    ts = np.linspace(0.0, 1.0, 9)
    a, b = m.sample(ts), s.sample(ts)
    assert set(a) == set(b)
    for key in a:
        np.testing.assert_allclose(a[key], b[key], rtol=0, atol=1e-12, err_msg=key)


@pytest.mark.parametrize("method", [n for n, _ in g4motion.methods() if n != "slerp_same_poses"]
                         if g4motion.has_compare else [])
def test_every_method_meets_example3(spec3, method):
    m = g4motion.method_motion(spec3, method)
    ref = np.array(spec3["reference_point"], dtype=float)
    poses = spec3["poses"]
    s = m.sample([p["t"] for p in poses])
    frame = np.vstack([ref, ref + np.eye(3)])  # the reference point and three body points
    for i, p in enumerate(poses):
        given = g4motion.Pose.from_position_axis_angle(p["position"], p["axis"], p["angle"])
        np.testing.assert_allclose(s["position"][i], given.transform(ref), rtol=0, atol=1e-9)
        np.testing.assert_allclose(m.evaluate(p["t"]).transform(frame), given.transform(frame), rtol=0, atol=1e-9)
        if "velocity" in p:
            np.testing.assert_allclose(s["velocity"][i], p["velocity"], rtol=0, atol=1e-8)
            np.testing.assert_allclose(s["angular_velocity"][i], p["angular_velocity"], rtol=0, atol=1e-8)


def test_slerp_same_poses_misses_the_end_velocities(spec3):
    # The paper's point (Section 3): the slerp tableau on the same control poses does not meet them.
    m = g4motion.method_motion(spec3, "slerp_same_poses")
    s = m.sample([0.0, 1.0])
    assert np.abs(s["velocity"][0] - spec3["poses"][0]["velocity"]).max() > 1e-3


def test_sample_velocities_are_the_derivatives_of_evaluate(spec3):
    # screw_bezier: a piecewise motion built outside G4; central differences inside its pieces.
    m = g4motion.method_motion(spec3, "screw_bezier")
    ref = np.array(spec3["reference_point"], dtype=float)
    ts = np.array([0.13, 0.37, 0.61, 0.88])
    s = m.sample(ts)
    h = 1e-6
    for i, t in enumerate(ts):
        x_plus, x_minus = m.evaluate(t + h).transform(ref), m.evaluate(t - h).transform(ref)
        np.testing.assert_allclose(s["velocity"][i], (x_plus - x_minus) / (2 * h), rtol=0, atol=1e-5)
        np.testing.assert_allclose(s["position"][i], m.evaluate(t).transform(ref), rtol=0, atol=1e-12)
        # Ω from the rotation matrices: R′Rᵀ is the skew matrix of Ω.
        rot = lambda u: m.evaluate(u).matrix()[:3, :3]  # noqa: E731
        w = (rot(t + h) - rot(t - h)) / (2 * h) @ rot(t).T
        np.testing.assert_allclose(s["angular_velocity"][i], [w[2, 1], w[0, 2], w[1, 0]], rtol=0, atol=1e-5)
        # derivative(t, 1) against differences of S(t) itself.
        ds = (m.evaluate(t + h).coefficients - m.evaluate(t - h).coefficients) / (2 * h)
        np.testing.assert_allclose(m.derivative(t, 1).coefficients, ds, rtol=0, atol=1e-6)
    n = m.sample(n=5)
    np.testing.assert_allclose(n["t"], np.linspace(0.0, 1.0, 5), rtol=0, atol=1e-15)
    assert n["pose"].shape == (5, 8) and n["axis"].shape == (5, 3) and n["axis_defined"].shape == (5,)


def test_motion_argument_errors(spec1):
    m = g4motion.method_motion(spec1, "product_bezier")
    with pytest.raises(ValueError, match="order"):
        m.derivative(0.5, 3)
    with pytest.raises(ValueError, match="outside the domain"):
        m.evaluate(1.5)
    with pytest.raises(ValueError, match="outside the domain"):
        m.sample([0.0, -0.1])
    with pytest.raises(ValueError, match="either ts or n"):
        m.sample([0.0], n=3)


def test_unknown_method_names_the_known_ones(spec1):
    names = [n for n, _ in g4motion.methods()]
    for call in (lambda: g4motion.method_motion(spec1, "no_such_method"),
                 lambda: g4motion.compare(spec1, ["g4_bezier", "no_such_method"])):
        with pytest.raises(ValueError) as e:
            call()
        assert "no_such_method" in str(e.value)
        for n in names:
            assert n in str(e.value)
    with pytest.raises(ValueError, match="twice"):
        g4motion.compare(spec1, ["g4_bezier", "g4_bezier"])
    with pytest.raises(TypeError):
        g4motion.compare(spec1, "g4_bezier")


def test_unmet_constraints_raise_what_solve_raises(spec3):
    # A start |Ω| that no B-spline on these parameters meets (|Ω| ≥ 2d/(knot interval) for
    # every degree its three poses allow).
    spec = copy.deepcopy(spec3)
    spec["motion"] = "bspline"
    spec.pop("degree", None)
    spec["poses"][0]["angular_velocity"] = [0.0, 0.0, 40.0]
    with pytest.raises(g4motion.UnmetConstraintError) as mine:
        g4motion.method_motion(spec, "g4_bspline")
    # solve() refuses the same B-spline spec at the same pointer.
    with pytest.raises(g4motion.UnmetConstraintError) as solved:
        g4motion.solve(spec)
    assert mine.value.pointer == solved.value.pointer == "/poses/0/angular_velocity"
    # |Ω| beyond an end's bound: InfeasibleEndError at that angular velocity, as from solve().
    fast = copy.deepcopy(spec3)
    fast["poses"][0]["angular_velocity"] = [300.0, 0.0, 0.0]
    with pytest.raises(g4motion.InfeasibleEndError) as e:
        g4motion.method_motion(fast, "screw_bezier")
    assert e.value.pointer == "/poses/0/angular_velocity"
    with pytest.raises(g4motion.UnmetConstraintError):  # needs a degree above kMaxDegree
        g4motion.method_motion(fast, "g4_bezier")
    with pytest.raises(g4motion.UnmetConstraintError):
        g4motion.solve({k: v for k, v in fast.items() if k != "degree"})
    # An invalid spec is the InputError solve() raises, with its pointer.
    bad = copy.deepcopy(spec3)
    bad["poses"][1]["t"] = 2.0
    with pytest.raises(g4motion.InputError) as e1:
        g4motion.method_motion(bad, "g4_bezier")
    with pytest.raises(g4motion.InputError) as e2:
        g4motion.solve(bad)
    assert e1.value.pointer == e2.value.pointer


def test_compare_against_the_optimum(spec1):
    rows = g4motion.compare(spec1, ["g4_bezier", "zefran_kumar"])
    assert [r["method"] for r in rows] == ["g4_bezier", "zefran_kumar"]
    for r in rows:
        assert set(r) == ROW_FIELDS
        assert r["ok"] and r["reason"] == "" and r["problem"] == "spec"
        assert r["meets_constraints"]
        assert r["residual_position"] < 1e-9 and r["residual_velocity"] < 1e-8
    g4, zk = rows
    assert zk["energy_ratio"] == 1.0
    assert g4["energy_ratio"] >= 1 - 1e-6
    assert g4["energy_ratio"] == pytest.approx(g4["energy_acc"] / zk["energy_acc"], rel=1e-14)
    assert zk["energy_error"] is not None and g4["energy_error"] is None
    assert g4["path_deviation"] == pytest.approx(0.0, abs=1e-12)  # measured against itself
    # path_length and max_speed against the motion's own samples (a fine NumPy polyline).
    s = g4motion.method_motion(spec1, "g4_bezier").sample(n=4001)
    polyline = np.linalg.norm(np.diff(s["position"], axis=0), axis=1).sum()
    assert g4["path_length"] == pytest.approx(polyline, rel=1e-4)
    speeds = np.linalg.norm(s["velocity"], axis=1)
    assert g4["max_speed"] >= speeds.max() * (1 - 1e-9)
    assert g4["max_speed"] == pytest.approx(speeds.max(), rel=1e-6)
    # Without zefran_kumar there is no ratio.
    (alone,) = g4motion.compare(spec1, ["g4_bezier"])
    assert alone["energy_ratio"] is None
    assert alone["energy_acc"] == pytest.approx(g4["energy_acc"], rel=1e-12)


def test_a_failing_method_gives_a_row(spec3):
    fast = copy.deepcopy(spec3)
    fast.pop("degree", None)
    fast["poses"][0]["angular_velocity"] = [0.0, 0.0, 40.0]  # beyond every B-spline degree here
    rows = g4motion.compare(fast, ["g4_bspline", "g4_bezier"], name="fast_start")
    bs, bz = rows
    assert bs["method"] == "g4_bspline" and not bs["ok"] and not bs["meets_constraints"]
    assert "Omega" in bs["reason"]
    assert bs["energy_acc"] is None and bs["energy_ratio"] is None
    assert bz["ok"] and bz["meets_constraints"] and bz["problem"] == "fast_start"


def test_default_methods_and_profiles(spec3):
    rows = g4motion.compare(spec3, profiles=True)
    assert [r["method"] for r in rows] == g4motion.default_methods()
    ref = np.array(spec3["reference_point"], dtype=float)
    for r in rows:
        assert r["ok"], r["reason"]
        assert r["energy_ratio"] is None  # the optimum (expensive) not run
        p = r["profile"]
        n = len(p["t"])
        assert p["position"].shape == (n, 3) and p["axes"].shape == (3, n, 3)
        assert p["speed"].shape == (n,) and p["angular_speed"].shape == (n,)
        s = g4motion.method_motion(spec3, r["method"]).sample(p["t"])
        np.testing.assert_allclose(p["position"], s["position"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(p["speed"], np.linalg.norm(s["velocity"], axis=1), rtol=1e-9, atol=1e-9)
        claimed = "meets_constraints" in g4motion.method_claims(r["method"])["properties"]
        assert r["meets_constraints"] == claimed
    assert np.allclose(rows[0]["profile"]["position"][0],
                       g4motion.Pose.from_position_axis_angle(spec3["poses"][0]["position"], spec3["poses"][0]["axis"],
                                                              spec3["poses"][0]["angle"]).transform(ref))
