"""calc(): exact G4 expressions (Lemma 2.4), floats, and the error messages of `g4motion calc`."""

from fractions import Fraction

import numpy as np
import pytest

import g4motion


def test_lemma_2_4_exactly():
    # T̄PT = [1 − εu² − 2ε(u·v)]e0 + (2u + v) − εuvu with u = e1 + 2e2, v = 3e3, evaluated here
    # independently: for vectors, uvu = 2(u·v)u − u²v.
    u, v = np.array([1, 2, 0]), np.array([0, 0, 3])
    uvu = 2 * (u @ v) * u - (u @ u) * v
    text, blades = g4motion.calc("u = 1*e1 + 2*e2; T = 1 + eps*e0*u; P = e0 + 3*e3; rev(T)*P*T")
    assert text == "(1 - 5ε) e0 + 2 e1 + 4 e2 + (3 + 15ε) e3"
    expected = {"e0": {0: Fraction(1), 1: Fraction(int(-(u @ u) - 2 * (u @ v)))}}
    for k, name in enumerate(("e1", "e2", "e3")):
        terms = {0: Fraction(int(2 * u[k] + v[k]))}
        if uvu[k]:
            terms[1] = Fraction(int(-uvu[k]))
        expected[name] = {p: c for p, c in terms.items() if c != 0}
    assert blades == expected
    for terms in blades.values():
        for c in terms.values():
            assert isinstance(c, Fraction)


def test_exact_and_float_coefficients():
    text, blades = g4motion.calc("0.1*e1 + 1/3")
    assert blades == {"1": {0: Fraction(1, 3)}, "e1": {0: Fraction(1, 10)}}
    assert "1/3" in text
    text, blades = g4motion.calc("0.1*e1 + 1/3", exact=False)
    assert blades["1"][0] == pytest.approx(1 / 3, rel=1e-16)
    assert isinstance(blades["e1"][0], float) and blades["e1"][0] == 0.1
    # e0² = 1/ε: a negative power.
    assert g4motion.calc("e0*e0")[1] == {"1": {-1: Fraction(1)}}
    assert g4motion.calc("e1 - e1") == ("0", {})


def test_truncated_series():
    text, blades = g4motion.calc("1/(1+eps)")
    assert text.endswith("+ O(ε⁸)")
    assert blades == {"1": {k: Fraction((-1) ** k) for k in range(8)}}


def test_calc_errors():
    with pytest.raises(g4motion.CalcError) as info:
        g4motion.calc("1 + * 2")
    e = info.value
    assert isinstance(e, ValueError)
    assert str(e).startswith("malformed expression: ")
    assert "^" in str(e) and e.position == 4
    with pytest.raises(g4motion.CalcError, match="^cannot evaluate: "):
        g4motion.calc("e1/e2")
    with pytest.raises(g4motion.CalcError, match="cannot evaluate"):
        g4motion.calc("nosuchname + 1")
    with pytest.raises(TypeError):
        g4motion.calc(3)
