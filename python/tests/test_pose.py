"""Pose bindings against independent NumPy computations (Rodrigues' formula, 4×4 matrices)."""

import numpy as np
import pytest

import g4motion
from g4motion import Pose
from conftest import random_pose, rotation_matrix


def test_identity_and_coefficients():
    np.testing.assert_array_equal(Pose().coefficients, [1, 0, 0, 0, 0, 0, 0, 0])
    c = np.arange(1.0, 9.0)
    np.testing.assert_array_equal(Pose(c).coefficients, c)
    np.testing.assert_array_equal(Pose(list(c)).coefficients, c)


def test_position_axis_angle_is_rotation_then_translation(rng):
    # Right-handed: a quarter turn about z takes e1 to e2, then the origin moves to r.
    s = Pose.from_position_axis_angle([1, 2, 3], [0, 0, 1], np.pi / 2)
    np.testing.assert_allclose(s.transform([1, 0, 0]), [1, 3, 3], atol=1e-15)
    for _ in range(20):
        pose, rot, r = random_pose(rng)
        x = rng.normal(size=(7, 3))
        np.testing.assert_allclose(pose.transform(x), x @ rot.T + r, atol=1e-13)


def test_paper_convention_of_coefficients():
    # R = cos(γ/2) + sin(γ/2)(a1 e23 + a2 e31 + a3 e12), and e13 = −e31 (the paper's order).
    g = 0.7
    s = Pose.rotation([0, 1, 0], g)
    np.testing.assert_allclose(s.coefficients, [np.cos(g / 2), 0, 0, 0, 0, -np.sin(g / 2), 0, 0], atol=1e-16)
    t = Pose.translation([2, 4, 6])
    np.testing.assert_allclose(t.coefficients, [1, 1, 2, 3, 0, 0, 0, 0])


def test_transform_matches_matrix(rng):
    for _ in range(20):
        pose, _, _ = random_pose(rng)
        pose = pose * 1.7  # a non-unit pose: the same transform
        x = rng.normal(size=(11, 3))
        m = pose.matrix()
        assert m.shape == (4, 4)
        np.testing.assert_allclose(m[3], [0, 0, 0, 1])
        homogeneous = np.hstack([x, np.ones((11, 1))]) @ m.T
        np.testing.assert_allclose(pose.transform(x), homogeneous[:, :3], atol=1e-13)
        np.testing.assert_allclose(pose.transform(x[0]), homogeneous[0, :3], atol=1e-13)
        assert pose.transform(x[0]).shape == (3,)
        assert pose.transform(np.zeros((0, 3))).shape == (0, 3)


def test_from_matrix_and_quaternion_round_trip(rng):
    for _ in range(20):
        pose, rot, r = random_pose(rng)
        m = np.eye(4)
        m[:3, :3] = rot
        m[:3, 3] = r
        back = Pose.from_matrix(m)
        np.testing.assert_allclose(back.matrix(), m, atol=1e-13)
        # The same pose up to sign (S and −S are the same transform).
        c, d = back.coefficients, pose.coefficients
        assert min(np.abs(c - d).max(), np.abs(c + d).max()) < 1e-13
        q = pose.quaternion
        assert q.shape == (4,)
        w, x, y, z = q
        qm = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                       [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                       [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
        np.testing.assert_allclose(qm, rot, atol=1e-13)
        np.testing.assert_allclose(Pose.from_quaternion_translation(3 * q, r).matrix(), m, atol=1e-13)
        np.testing.assert_allclose(pose.translation_part, r, atol=1e-13)


def test_position_axis_angle_read_back(rng):
    for _ in range(20):
        r = rng.normal(size=3)
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        g = rng.uniform(0.1, 2 * np.pi - 0.1)
        rr, aa, gg = Pose.from_position_axis_angle(r, 2.5 * a, g).position_axis_angle()
        np.testing.assert_allclose(rr, r, atol=1e-13)
        np.testing.assert_allclose(aa, a, atol=1e-12)
        assert gg == pytest.approx(g, abs=1e-12)
    # A negative angle comes back as the opposite axis and a positive angle (sin(γ/2) ≥ 0).
    _, aa, gg = Pose.rotation([0, 0, 1], -1.0).position_axis_angle()
    np.testing.assert_allclose(aa, [0, 0, -1], atol=1e-15)
    assert gg == pytest.approx(1.0)
    assert not Pose().axis_defined
    assert Pose.rotation([1, 0, 0], 0.3).axis_defined


def test_product_acts_left_first(rng):
    for _ in range(20):
        a, ra, ta = random_pose(rng)
        b, rb, tb = random_pose(rng)
        x = rng.normal(size=(5, 3))
        np.testing.assert_allclose((a * b).transform(x), b.transform(a.transform(x)), atol=1e-12)
        # Matrices compose the other way round: B·A.
        np.testing.assert_allclose((a * b).matrix(), b.matrix() @ a.matrix(), atol=1e-12)


def test_reverse_and_inverse(rng):
    pose, _, _ = random_pose(rng)
    c = pose.coefficients
    np.testing.assert_allclose(pose.reverse().coefficients, c * [1, -1, -1, -1, -1, -1, -1, 1])
    np.testing.assert_allclose((pose * pose.reverse()).coefficients, Pose().coefficients, atol=1e-13)
    # A general even element (non-unit, S̄S with an εω part): S S⁻¹ = S⁻¹ S = 1.
    general = Pose(rng.normal(size=8))
    one = Pose().coefficients
    np.testing.assert_allclose((general * general.inverse()).coefficients, one, atol=1e-12)
    np.testing.assert_allclose((general.inverse() * general).coefficients, one, atol=1e-12)
    a, b = general.norm()
    q = general.coefficients
    assert a == pytest.approx(q[0] ** 2 + q[4] ** 2 + q[5] ** 2 + q[6] ** 2)
    na, nb = general.normalized().norm()
    assert na == pytest.approx(1.0) and nb == pytest.approx(0.0, abs=1e-14)
    with pytest.raises(ValueError):
        Pose(np.zeros(8)).inverse()


def test_arithmetic():
    a = Pose(np.arange(8.0))
    b = Pose(np.ones(8))
    np.testing.assert_array_equal((a + b).coefficients, np.arange(8.0) + 1)
    np.testing.assert_array_equal((a - b).coefficients, np.arange(8.0) - 1)
    np.testing.assert_array_equal((2 * a).coefficients, 2 * np.arange(8.0))
    np.testing.assert_array_equal((a / 2).coefficients, np.arange(8.0) / 2)
    np.testing.assert_array_equal((-a).coefficients, -np.arange(8.0))
    assert a == Pose(np.arange(8.0)) and not (a == b)


def test_repr_is_the_papers_notation():
    s = Pose([0.782, 0.167, 0.167, 0.167, 0.5, -0.333, 0.167, 0.213])
    assert str(s) == "0.782 + 0.167εe01 + 0.167εe02 + 0.167εe03 + 0.5e12 - 0.333e13 + 0.167e23 + 0.213εω"
    assert repr(s) == "Pose(" + str(s) + ")"


def test_bad_input():
    with pytest.raises(ValueError, match="8 coefficients"):
        Pose([1, 2, 3])
    with pytest.raises(TypeError):
        Pose("not numbers")
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        Pose().transform(np.zeros((4, 2)))
    with pytest.raises(ValueError):
        Pose().transform(np.zeros((2, 3, 3)))
    with pytest.raises(ValueError, match="rigid"):
        Pose.from_matrix(np.diag([1.0, 2.0, 1.0, 1.0]))
    with pytest.raises(ValueError, match="4×4"):
        Pose.from_matrix(np.eye(3))
    with pytest.raises(ValueError):
        Pose.from_quaternion_translation([0, 0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError):
        Pose.from_quaternion_translation([1, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="zero axis"):
        Pose.from_position_axis_angle([0, 0, 0], [0, 0, 0], 1.0)
    np.testing.assert_array_equal(Pose.from_position_axis_angle([0, 0, 0], [0, 0, 0], 0.0).coefficients,
                                  Pose().coefficients)
    with pytest.raises(TypeError):
        Pose() * "x"


def test_package_reexports_everything():
    from g4motion import _g4motion

    for name in g4motion.__all__:
        assert getattr(g4motion, name) is getattr(_g4motion, name)
    assert issubclass(g4motion.InfeasibleEndError, g4motion.UnmetConstraintError)
    assert issubclass(g4motion.UnmetConstraintError, g4motion.InputError)
    assert issubclass(g4motion.InputError, ValueError)
    assert issubclass(g4motion.CalcError, ValueError)
    np.testing.assert_allclose(rotation_matrix([0, 0, 1], np.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
