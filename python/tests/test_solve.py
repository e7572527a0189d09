"""solve(spec) on the paper's examples, and its errors (the command line's JSON-pointer messages)."""

import copy

import numpy as np
import pytest

import g4motion
from g4motion import BezierMotion, BSplineMotion


def test_example1_meets_its_constraints(example1_spec, examples):
    m = g4motion.solve(example1_spec)
    assert isinstance(m, BezierMotion)
    assert m.degree == 3 and m.domain == (0.0, 1.0)
    # The paper's printed control poses (Section 6, three decimals).
    printed = np.array(examples["example1"]["printed_control_poses"], dtype=float)
    np.testing.assert_allclose(m.control_poses, printed, atol=6e-4)
    s = m.sample([0.0, 1.0])
    for i, p in enumerate(example1_spec["poses"]):
        np.testing.assert_allclose(s["position"][i], p["position"], atol=1e-12)
        np.testing.assert_allclose(s["velocity"][i], p["velocity"], atol=1e-12)
        np.testing.assert_allclose(s["angular_velocity"][i], p["angular_velocity"], atol=1e-12)
        a = np.array(p["axis"], dtype=float)
        expected = g4motion.Pose.from_position_axis_angle(p["position"], a, p["angle"])
        x = np.eye(3)
        np.testing.assert_allclose(m.evaluate(p["t"]).transform(x), expected.transform(x), atol=1e-12)


def test_example2_passes_its_mid_pose(examples):
    spec = {k: v for k, v in examples["example2"].items() if k in ("degree", "reference_point", "poses")}
    m = g4motion.solve(spec)
    assert m.degree == 4
    mid = spec["poses"][1]
    s = m.sample([mid["t"]])
    np.testing.assert_allclose(s["position"][0], mid["position"], atol=1e-12)


def test_minimal_degree_and_bspline(example1_spec):
    spec = copy.deepcopy(example1_spec)
    del spec["degree"]
    assert g4motion.solve(spec).degree == 3
    spec["motion"] = "bspline"
    spec["poses"].insert(1, {"t": 0.5, "position": [4, 5, 6], "axis": [0, 1, 0], "angle": 0.5})
    b = g4motion.solve(spec)
    assert isinstance(b, BSplineMotion)
    assert b.domain == (0.0, 1.0) and len(b.knots) == len(b.control_poses) + b.degree + 1
    s = b.sample([0.0, 0.5, 1.0])
    np.testing.assert_allclose(s["position"][1], [4, 5, 6], atol=1e-10)
    np.testing.assert_allclose(s["velocity"][0], spec["poses"][0]["velocity"], atol=1e-10)
    np.testing.assert_allclose(s["angular_velocity"][2], spec["poses"][2]["angular_velocity"], atol=1e-10)


def test_end_accelerations_are_met(example1_spec):
    spec = copy.deepcopy(example1_spec)
    del spec["degree"]
    spec["poses"][0].update(acceleration=[0.5, -1.0, 2.0], angular_acceleration=[0.3, 0.2, -0.1])
    spec["poses"][1].update(acceleration=[-1.0, 0.0, 1.0], angular_acceleration=[0.0, 0.5, 0.25])
    m = g4motion.solve(spec)
    assert m.degree == 5  # 2 poses + 2 velocity pairs + 2 acceleration pairs = 6 control poses
    s = m.sample([0.0, 1.0])
    for i, p in enumerate(spec["poses"]):
        for key, tol in (("velocity", 1e-12), ("angular_velocity", 1e-12), ("acceleration", 1e-9),
                         ("angular_acceleration", 1e-9)):
            want = np.array(p[key], dtype=float)
            assert np.linalg.norm(s[key][i] - want) <= tol * np.linalg.norm(want), (key, i, s[key][i])
    # Only with the velocities of the same pose: a ValueError naming the field.
    del spec["poses"][1]["velocity"], spec["poses"][1]["angular_velocity"]
    with pytest.raises(ValueError, match="/poses/1/acceleration"):
        g4motion.solve(spec)


def test_numpy_values_in_the_spec(example1_spec):
    spec = copy.deepcopy(example1_spec)
    spec["poses"][1]["position"] = np.array([8.0, 10.0, 12.0])
    spec["poses"][0]["angle"] = np.float64(0.0)
    spec["degree"] = np.int64(3)
    np.testing.assert_allclose(g4motion.solve(spec).control_poses, g4motion.solve(example1_spec).control_poses)


def test_bad_spec_raises_value_error_with_the_pointer(example1_spec):
    spec = copy.deepcopy(example1_spec)
    spec["poses"][1]["position"] = [1, 2]
    with pytest.raises(g4motion.InputError) as info:
        g4motion.solve(spec)
    assert isinstance(info.value, ValueError)
    assert str(info.value).startswith("/poses/1/position: ")
    assert info.value.pointer == "/poses/1/position"
    assert str(info.value) == info.value.pointer + ": " + info.value.message

    spec = copy.deepcopy(example1_spec)
    spec["poses"][0]["velocity"][1] = float("nan")
    with pytest.raises(ValueError, match=r"^/poses/0/velocity/1: expected a finite number"):
        g4motion.solve(spec)

    spec = copy.deepcopy(example1_spec)
    spec["poses"][0]["colour"] = "red"
    with pytest.raises(ValueError, match=r"^/poses/0"):
        g4motion.solve(spec)

    spec = copy.deepcopy(example1_spec)
    spec["degree"] = 2  # fewer control poses than constraints
    with pytest.raises(ValueError, match=r"^/degree: "):
        g4motion.solve(spec)

    with pytest.raises(ValueError, match=r"^\(document\): "):
        g4motion.solve([])
    with pytest.raises(ValueError, match=r"^/poses: "):
        g4motion.solve({"poses": []})


def test_unrepresentable_values_are_type_errors(example1_spec):
    spec = copy.deepcopy(example1_spec)
    spec["poses"][0]["position"] = {1, 2, 3}
    with pytest.raises(TypeError, match="/poses/0/position"):
        g4motion.solve(spec)
    with pytest.raises(TypeError):
        g4motion.solve({1: 2})


def test_infeasible_end_carries_the_smallest_degree(example1_spec):
    spec = copy.deepcopy(example1_spec)
    spec["poses"][0]["angular_velocity"] = [10.0, 0.0, 0.0]  # |Ω| = 10 ≥ 2·3
    with pytest.raises(g4motion.InfeasibleEndError) as info:
        g4motion.solve(spec)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, g4motion.UnmetConstraintError)
    assert e.degree == 6  # the smallest n with 10 < 2n
    assert e.pointer == "/poses/0/angular_velocity"
    assert str(e) == e.pointer + ": " + e.message
    spec["degree"] = e.degree
    m = g4motion.solve(spec)
    np.testing.assert_allclose(m.sample([0.0])["angular_velocity"][0], [10, 0, 0], atol=1e-10)


def test_infeasible_end_acceleration_carries_the_smallest_degree(example1_spec):
    spec = copy.deepcopy(example1_spec)
    spec["poses"][0].update(acceleration=[0.0, 0.0, 0.0], angular_acceleration=[0.0, 0.0, 300.0])
    spec["degree"] = 5
    with pytest.raises(g4motion.InfeasibleEndError) as info:
        g4motion.solve(spec)
    e = info.value
    assert e.pointer == "/poses/0/angular_acceleration"
    assert e.degree is not None and e.degree > 5
    spec["degree"] = e.degree
    m = g4motion.solve(spec)
    np.testing.assert_allclose(m.sample([0.0])["angular_acceleration"][0], [0, 0, 300], rtol=1e-9, atol=1e-7)


def test_infeasible_bspline_end_has_no_degree(example1_spec):
    spec = copy.deepcopy(example1_spec)
    spec["motion"] = "bspline"
    del spec["degree"]
    spec["poses"].insert(1, {"t": 0.5, "position": [4, 5, 6], "axis": [0, 1, 0], "angle": 0.5})
    spec["poses"][-1]["angular_velocity"] = [0.0, 0.0, 1000.0]
    with pytest.raises(g4motion.InfeasibleEndError) as info:
        g4motion.solve(spec)
    assert info.value.degree is None
    assert info.value.pointer == "/poses/2/angular_velocity"
