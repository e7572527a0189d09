"""g4motion: rigid-body motions in the geometric algebra G4.

Python bindings of the g4motion C++ toolkit (Mullineux, Cripps & Cross, "Bézier motions with
end-constraints on speed", CAGD 63 (2018) 135-148). Everything is implemented in the extension
``g4motion._g4motion`` (python/src/module.cpp); this package re-exports it.

Poses carry the 8 coefficients the paper prints, in the order 1, εe01, εe02, εe03, e12, e13,
e23, εω. A point x maps to S̄xS; in a product ``A * B``, A acts first.

* :class:`Pose` -- from coefficients, (r, a, γ), a 4×4 matrix or quaternion + translation.
* :class:`BezierMotion`, :class:`BSplineMotion`, :class:`SlerpMotion` -- from control poses or
  from :func:`solve`; ``evaluate``, ``derivative`` and ``sample`` (exact kinematics, NumPy
  arrays, computed without the GIL).
* :func:`solve` -- the motion ``g4motion solve`` builds from a spec (a dict of the JSON spec's
  structure); :func:`load_motion` -- a motion from a motion-file dict or text.
* :func:`end_control_pose`, :func:`end_control_pose_family` -- Theorem 5.1.
* :func:`calc` -- the exact G4 expression language of ``g4motion calc``.
* :func:`methods`, :func:`default_methods`, :func:`method_claims`, :func:`method_motion` (a :class:`ComparedMotion`),
  :func:`compare` -- the comparison methods and metrics of ``g4motion compare``, when
  the extension was built with the experiments library (``has_compare``; it is built with the
  command line, ``G4MOTION_BUILD_CLI``).

Errors: :class:`InputError` (a ``ValueError`` whose message is the command line's
"<JSON pointer>: <message>"), :class:`UnmetConstraintError` (an ``InputError``),
:class:`InfeasibleEndError` (an ``UnmetConstraintError`` with ``degree``, the smallest degree
that works), :class:`CalcError` (a ``ValueError``).
"""

from ._g4motion import (  # noqa: F401  (re-exports)
    BezierMotion,
    BSplineMotion,
    CalcError,
    InfeasibleEndError,
    InputError,
    Pose,
    SlerpMotion,
    UnmetConstraintError,
    calc,
    end_control_pose,
    end_control_pose_family,
    has_compare,
    kMaxDegree,
    load_motion,
    solve,
)

if has_compare:
    from ._g4motion import (  # noqa: F401  (re-exports)
        ComparedMotion,
        compare,
        default_methods,
        method_claims,
        method_motion,
        methods,
    )

__all__ = [
    "BezierMotion",
    "BSplineMotion",
    "CalcError",
    "InfeasibleEndError",
    "InputError",
    "Pose",
    "SlerpMotion",
    "UnmetConstraintError",
    "calc",
    "end_control_pose",
    "end_control_pose_family",
    "has_compare",
    "kMaxDegree",
    "load_motion",
    "solve",
]
if has_compare:
    __all__ += ["ComparedMotion", "compare", "default_methods", "method_claims", "method_motion",
                "methods"]
