"""The shared bad-spec suite (tests/bad_specs/cases.json) through solve(): each case raises exactly
the exception class the case names — the class of the command line's exit status (InputError 2,
UnmetConstraintError and its InfeasibleEndError 3; tests/cli/bad_specs_test.cpp runs the same
cases through `g4motion solve`) — with the case's JSON pointer and message, whether the spec is
given as JSON text or (where JSON can say it as a dict) as a dict."""

import json

import pytest

import g4motion
from conftest import SOURCE_DIR

with open(SOURCE_DIR / "tests" / "bad_specs" / "cases.json", encoding="utf-8") as f:
    CASES = json.load(f)["cases"]

CLASSES = {"InputError": g4motion.InputError, "UnmetConstraintError": g4motion.UnmetConstraintError,
           "InfeasibleEndError": g4motion.InfeasibleEndError}
STATUS = {"InputError": 2, "UnmetConstraintError": 3, "InfeasibleEndError": 3}


def forms(case):
    """The spec as the command line reads it (text), and as a dict where it is one."""
    if "text" in case:
        return [case["text"]]
    return [json.dumps(case["spec"]), case["spec"]]


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_bad_spec(case):
    assert case["status"] == STATUS[case["class"]]
    for spec in forms(case):
        with pytest.raises(g4motion.InputError) as info:
            g4motion.solve(spec)
        e = info.value
        assert type(e) is CLASSES[case["class"]], (type(e).__name__, str(e))
        assert e.pointer == case["pointer"], str(e)
        assert case["message"] in e.message, str(e)
        where = case["pointer"] or "(document)"
        assert str(e) == where + ": " + e.message
        if case["class"] == "InfeasibleEndError":
            assert e.degree == case["degree"], str(e)


def test_the_suite_is_large_enough():
    assert len(CASES) >= 25
    assert {c["class"] for c in CASES} == set(CLASSES)


@pytest.mark.skipif(not g4motion.has_compare, reason="built without the comparison methods")
@pytest.mark.parametrize("name", ["bspline_parameters_too_close_for_its_knots",
                                  "bspline_infeasible_start_angular_velocity"])
def test_the_b_spline_method_raises_what_solve_raises(name):
    # The comparison's g4_bspline builds the B-spline solve() builds for these degree-3 specs: its
    # refusal goes through the same translation, so class, pointer and message agree.
    spec = next(c for c in CASES if c["name"] == name)["spec"]
    with pytest.raises(g4motion.InputError) as solved:
        g4motion.solve(spec)
    with pytest.raises(g4motion.InputError) as method:
        g4motion.method_motion(spec, "g4_bspline")
    assert type(method.value) is type(solved.value)
    assert (method.value.pointer, method.value.message) == (solved.value.pointer, solved.value.message)
