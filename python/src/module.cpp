// g4motion._g4motion: the pybind11 bindings of g4motion, re-exported by the pure-Python
// package g4motion (python/g4motion/__init__.py).
//
// What is bound (Mullineux, Cripps & Cross, CAGD 63 (2018) 135–148):
//   Pose                      the 8-coefficient even element of G4 (algebra/pose.hpp), coefficients
//                             in the paper's order 1, εe01, εe02, εe03, e12, e13, e23, εω
//   BezierMotion, BSplineMotion, SlerpMotion   the motions of Sections 3–4 (motion/), each with
//                             the reference point of its motion file; sample() reports what
//                             `g4motion sample` does, from exact derivatives (motion/kinematics.hpp)
//   solve(spec), load_motion(d)  app::solve (app/solve.hpp) and the io layer (io/spec.hpp,
//                             io/motion_file.hpp): a Python dict of the JSON structure is converted
//                             to nlohmann::json recursively (JSON text is parsed as the command
//                             line parses it), so errors carry the same JSON pointers
//   end_control_pose, end_control_pose_family   Theorem 5.1 (fitting/end_construction.hpp)
//   calc(expr, exact)         the calc language (io/calc.hpp)
//   methods, default_methods, method_claims, method_motion (ComparedMotion), compare
//                             the comparison of `g4motion compare` (fitting/methods.hpp,
//                             experiments/compare.hpp), only when built with g4motion::experiments
//                             (G4MOTION_PYTHON_HAS_EXPERIMENTS; the attribute has_compare says so)
//
// Errors: io::InputError → InputError (a ValueError; .pointer, .message), io::UnmetConstraintError
// → UnmetConstraintError (an InputError), io::InfeasibleEndError (infeasible ends of solve() and
// of the methods, translated once by app/spec_errors.hpp) and fitting::InfeasibleEndError →
// InfeasibleEndError (an UnmetConstraintError; .degree, the smallest degree that works,
// .omega_norm, .rate), calc errors → CalcError (a ValueError; .position), other io::Error and
// std::invalid_argument/std::domain_error → ValueError, wrong array shapes → ValueError,
// arguments of the wrong type → TypeError.
//
// Batches (Pose.transform, sample) take and return NumPy arrays and run without the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/app/spec_errors.hpp"
#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/io/calc.hpp"
#include "g4motion/io/calc_parser.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/json.hpp"
#include "g4motion/io/limits.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/io/samples.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/slerp.hpp"

#ifdef G4MOTION_PYTHON_HAS_EXPERIMENTS
#include "g4motion/experiments/compare.hpp"
#endif

namespace py = pybind11;

namespace g4motion::python {

namespace {

using PoseD = Pose<double>;
using Vec3 = Vector3<double>;
/// A C-contiguous float64 array; other dtypes and nested sequences are converted (forcecast).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---- exception types ----------------------------------------------------------------------------

/// The Python exception classes, created once in PYBIND11_MODULE (never freed: module lifetime).
struct ExceptionTypes {
  PyObject* input = nullptr;       // InputError(ValueError)
  PyObject* unmet = nullptr;       // UnmetConstraintError(InputError)
  PyObject* infeasible = nullptr;  // InfeasibleEndError(UnmetConstraintError)
  PyObject* calc = nullptr;        // CalcError(ValueError)
};
ExceptionTypes& exception_types() {
  static ExceptionTypes types;
  return types;
}

/// Theorem 5.1 refused by end_control_pose, with the smallest Bézier degree that works on its
/// domain (an InfeasibleEndError without a pointer: no spec).
struct EndInfeasible {
  std::string what;
  int degree;
  double omega_norm, rate;
};

/// A calc error with its formatted message (caret diagnostic).
struct CalcFailure {
  std::string message;
  std::size_t position;
};

/// Raises `type(message)` with the given attributes set on the instance.
void raise_with(PyObject* type, const std::string& message,
                const std::vector<std::pair<const char*, py::object>>& attributes) {
  py::object instance = py::reinterpret_borrow<py::object>(type)(py::str(message));
  for (const auto& [name, value] : attributes) instance.attr(name) = value;
  PyErr_SetObject(type, instance.ptr());
}

template <class T>
py::object optional_object(const std::optional<T>& x) {
  return x ? py::cast(*x) : py::none();
}

// ---- array helpers --------------------------------------------------------------------------------

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// h as a float64 array. A str or bytes is a TypeError; anything else NumPy cannot convert raises
/// NumPy's error (TypeError for objects that are not numbers, ValueError for ragged nesting or
/// strings inside a sequence).
Array as_array(const py::handle& h, const char* name) {
  if (py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h))
    throw py::type_error(std::string(name) + ": expected an array of numbers, got a string");
  Array a;
  try {
    a = py::cast<Array>(h);
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(name) + ": expected an array of numbers");
  }
  if (!a) throw py::type_error(std::string(name) + ": expected an array of numbers");
  return a;
}

Vec3 vec3(const py::handle& h, const char* name) {
  const Array a = as_array(h, name);
  if (a.ndim() != 1 || a.shape(0) != 3)
    throw py::value_error(std::string(name) + ": expected 3 numbers (shape (3,)), got shape " +
                          shape_text(a));
  const double* p = a.data();
  return Vec3(p[0], p[1], p[2]);
}

std::pair<double, double> domain_of(const py::handle& h) {
  const Array a = as_array(h, "domain");
  if (a.ndim() != 1 || a.shape(0) != 2)
    throw py::value_error("domain: expected (t0, t1), got shape " + shape_text(a));
  const double t0 = a.data()[0], t1 = a.data()[1];
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t1 > t0))
    throw py::value_error("domain: expected finite t0 < t1");
  return {t0, t1};
}

PoseD pose_from_coefficients(const py::handle& h) {
  const Array a = as_array(h, "coefficients");
  if (a.ndim() != 1 || a.shape(0) != 8)
    throw py::value_error("Pose: expected 8 coefficients (1, εe01, εe02, εe03, e12, e13, e23, εω), "
                          "got shape " + shape_text(a));
  std::array<double, 8> c{};
  for (std::size_t i = 0; i < 8; ++i) c[i] = a.data()[i];
  return PoseD(c);
}

std::vector<PoseD> poses_from_array(const py::handle& h) {
  const Array a = as_array(h, "control_poses");
  if (a.ndim() != 2 || a.shape(1) != 8)
    throw py::value_error("control_poses: expected an (n + 1, 8) array of pose coefficients, got shape " +
                          shape_text(a));
  std::vector<PoseD> out(static_cast<std::size_t>(a.shape(0)));
  const double* p = a.data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t j = 0; j < 8; ++j) {
      const double x = p[8 * i + j];
      if (!std::isfinite(x))
        throw py::value_error("control_poses[" + std::to_string(i) + "][" + std::to_string(j) +
                              "]: expected a finite number");
      out[i].coefficients()[j] = x;
    }
  }
  return out;
}

py::array_t<double> pose_array(const std::vector<PoseD>& poses) {
  py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{8}});
  double* p = out.mutable_data();
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (std::size_t j = 0; j < 8; ++j) p[8 * i + j] = poses[i].coefficients()[j];
  return out;
}

py::array_t<double> array3(const Vec3& v) {
  py::array_t<double> out(3);
  double* p = out.mutable_data();
  p[0] = v.x();
  p[1] = v.y();
  p[2] = v.z();
  return out;
}

// ---- Python objects ↔ nlohmann::json -------------------------------------------------------------

/// A Python value of the JSON structure (dict with str keys, list/tuple, str, int, float, bool,
/// None; NumPy arrays and scalars through tolist()) as JSON. NaN and infinities are kept as
/// numbers, so that the io layer reports them at their pointer. Deeper than kMaxJsonDepth, or an
/// object of another type, is a TypeError/ValueError naming the pointer.
io::Json to_json(const py::handle& h, const std::string& pointer, int depth) {
  const std::string where = pointer.empty() ? "(document)" : pointer;
  if (depth > io::kMaxJsonDepth)
    throw py::value_error(where + ": nested deeper than " + std::to_string(io::kMaxJsonDepth) + " levels");
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) {
    try {
      return h.cast<long long>();
    } catch (const py::cast_error&) {
      return h.cast<double>();  // beyond 64 bits: a (large) number, as JSON text would read it
    }
  }
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    io::Json obj = io::Json::object();
    for (const auto& [k, v] : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(where + ": object keys must be strings, got " +
                             std::string(py::str(py::type::of(k).attr("__name__"))));
      const std::string key = k.cast<std::string>();
      std::string escaped;  // RFC 6901: ~ → ~0, / → ~1
      for (char c : key) escaped += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
      obj[key] = to_json(v, pointer + "/" + escaped, depth + 1);
    }
    return obj;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    io::Json arr = io::Json::array();
    std::size_t i = 0;
    for (const auto& v : h) arr.push_back(to_json(v, pointer + "/" + std::to_string(i++), depth + 1));
    return arr;
  }
  if (py::hasattr(h, "tolist") && (py::isinstance<py::array>(h) || py::hasattr(h, "dtype")))
    return to_json(h.attr("tolist")(), pointer, depth);
  throw py::type_error(where + ": cannot be represented in JSON (" +
                       std::string(py::str(py::type::of(h).attr("__name__"))) + ")");
}

py::object from_json(const io::Json& j) {
  switch (j.type()) {
    case io::Json::value_t::null: return py::none();
    case io::Json::value_t::boolean: return py::bool_(j.get<bool>());
    case io::Json::value_t::number_integer: return py::int_(j.get<long long>());
    case io::Json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case io::Json::value_t::number_float: return py::float_(j.get<double>());
    case io::Json::value_t::string: return py::str(j.get<std::string>());
    case io::Json::value_t::array: {
      py::list l;
      for (const auto& x : j) l.append(from_json(x));
      return l;
    }
    case io::Json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = from_json(v);
      return d;
    }
    default: return py::none();
  }
}

// ---- motions ------------------------------------------------------------------------------------

/// A motion with the reference point of its motion file (the point sample() follows by default).
template <class M>
struct Bound {
  M motion;
  Vec3 reference_point = Vec3::Zero();
};
using BoundBezier = Bound<BezierMotion<double>>;
using BoundBSpline = Bound<BSplineMotion<double>>;
using BoundSlerp = Bound<SlerpMotion<double>>;

/// The Python class of a motion file's motion (io::make_motion holds one of the three types).
py::object wrap(const AnyMotion& m, const Vec3& reference_point) {
  if (const auto* b = m.target<BezierMotion<double>>()) return py::cast(BoundBezier{*b, reference_point});
  if (const auto* b = m.target<BSplineMotion<double>>()) return py::cast(BoundBSpline{*b, reference_point});
  if (const auto* b = m.target<SlerpMotion<double>>()) return py::cast(BoundSlerp{*b, reference_point});
  throw std::logic_error("wrap: a motion file's motion of another type");
}

template <class M>
io::MotionFile motion_file(const Bound<M>& b) {
  return io::make_motion_file(b.motion, b.reference_point);
}

/// The parameters of a sample() call: ts (a 1-D array) or n equally spaced ones over [t0, t1].
std::vector<double> sample_parameters(double t0, double t1, const py::object& ts_in,
                                      const std::optional<long long>& n) {
  if (n) {
    if (!ts_in.is_none()) throw py::value_error("sample: give either ts or n, not both");
    if (*n < 1 || *n > io::limits::kMaxSamples)
      throw py::value_error("sample: n must be between 1 and " + std::to_string(io::limits::kMaxSamples));
    return io::uniform_parameters(t0, t1, *n);
  }
  if (ts_in.is_none()) throw py::value_error("sample: give the parameters ts (or n)");
  const Array a = as_array(ts_in, "ts");
  if (a.ndim() > 1) throw py::value_error("ts: expected a 1-D array of parameters, got shape " + shape_text(a));
  if (a.size() > io::limits::kMaxSamples)
    throw py::value_error("ts: more than " + std::to_string(io::limits::kMaxSamples) + " parameters");
  return std::vector<double>(a.data(), a.data() + a.size());
}

/// Every quantity `g4motion sample` reports at the parameters, as arrays of N rows (the dict of
/// sample()), computed without the GIL: sample_at(t) gives the io::MotionSample at t (an io::Error
/// naming t, e.g. for a degenerate norm, becomes a ValueError). A parameter outside [t0, t1] is a
/// ValueError naming its index.
template <class SampleAt>
py::dict sample_arrays(double t0, double t1, const std::vector<double>& ts, SampleAt sample_at) {
  const auto count = static_cast<py::ssize_t>(ts.size());
  py::array_t<double> t_out(count), pose({count, py::ssize_t{8}}), position({count, py::ssize_t{3}}),
      velocity({count, py::ssize_t{3}}), angular({count, py::ssize_t{3}}), axis({count, py::ssize_t{3}}),
      angle(count), acceleration({count, py::ssize_t{3}}), angular_acceleration({count, py::ssize_t{3}});
  py::array_t<bool> defined(count);
  double* pt = t_out.mutable_data();
  double* pp = pose.mutable_data();
  double* pr = position.mutable_data();
  double* pv = velocity.mutable_data();
  double* pw = angular.mutable_data();
  double* pa = axis.mutable_data();
  double* pg = angle.mutable_data();
  bool* pd = defined.mutable_data();
  double* pc = acceleration.mutable_data();
  double* pq = angular_acceleration.mutable_data();
  {
    py::gil_scoped_release release;
    const auto put = [](double* dst, std::size_t i, const Vec3& v) {
      dst[3 * i] = v.x();
      dst[3 * i + 1] = v.y();
      dst[3 * i + 2] = v.z();
    };
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (!std::isfinite(ts[i]) || ts[i] < t0 || ts[i] > t1)
        throw py::value_error("ts[" + std::to_string(i) + "] = " + std::to_string(ts[i]) +
                              " is outside the domain [" + std::to_string(t0) + ", " + std::to_string(t1) + "]");
      const io::MotionSample s = sample_at(ts[i]);
      pt[i] = s.t;
      for (std::size_t j = 0; j < 8; ++j) pp[8 * i + j] = s.pose.coefficients()[j];
      put(pr, i, s.position);
      put(pv, i, s.velocity);
      put(pw, i, s.angular_velocity);
      put(pa, i, s.axis);
      pg[i] = s.angle;
      pd[i] = s.axis_defined;
      put(pc, i, s.acceleration);
      put(pq, i, s.angular_acceleration);
    }
  }
  py::dict d;
  d["t"] = t_out;
  d["pose"] = pose;
  d["position"] = position;
  d["velocity"] = velocity;
  d["angular_velocity"] = angular;
  d["angle"] = angle;
  d["axis"] = axis;
  d["axis_defined"] = defined;
  d["acceleration"] = acceleration;
  d["angular_acceleration"] = angular_acceleration;
  return d;
}

/// sample(): every quantity `g4motion sample` reports, as arrays of N rows, computed without the
/// GIL. An unevaluable or degenerate parameter raises ValueError naming t (io::sample_motion).
/// B is a bound motion: its `motion` (a Motion) and `reference_point`.
template <class B>
py::dict sample(const B& b, const py::object& ts_in, const std::optional<long long>& n,
                const py::object& point_in) {
  const Vec3 point = point_in.is_none() ? b.reference_point : vec3(point_in, "point");
  const std::vector<double> ts = sample_parameters(b.motion.t0(), b.motion.t1(), ts_in, n);
  const AnyMotion any(b.motion);
  const double norm_scale = io::reference_norm(any);  // O(control poses): once, not per sample
  return sample_arrays(b.motion.t0(), b.motion.t1(), ts,
                       [&](double t) { return io::sample_motion(any, t, point, norm_scale); });
}

/// poses(): S(t) alone at the parameters ts, or at n equally spaced ones (for a Bézier motion by
/// its uniform sampler, the Taylor-form Horner pass of motion/bezier.hpp that the C++ benchmark
/// motion_sample/bezier_n4_1e6 times), without the GIL. The (N, 8) array owns the poses computed
/// (no copy): a Pose<double> is exactly its 8 doubles.
static_assert(sizeof(PoseD) == 8 * sizeof(double) && std::is_standard_layout_v<PoseD>);
template <class B>
py::array_t<double> poses(const B& b, const py::object& ts_in, const std::optional<long long>& n) {
  std::vector<double> ts;
  if (n) {
    if (!ts_in.is_none()) throw py::value_error("poses: give either ts or n, not both");
    if (*n < 1 || *n > io::limits::kMaxSamples)
      throw py::value_error("poses: n must be between 1 and " + std::to_string(io::limits::kMaxSamples));
  } else {
    if (ts_in.is_none()) throw py::value_error("poses: give the parameters ts (or n)");
    const Array a = as_array(ts_in, "ts");
    if (a.ndim() > 1) throw py::value_error("ts: expected a 1-D array of parameters, got shape " + shape_text(a));
    if (a.size() > io::limits::kMaxSamples)
      throw py::value_error("ts: more than " + std::to_string(io::limits::kMaxSamples) + " parameters");
    ts.assign(a.data(), a.data() + a.size());
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (!std::isfinite(ts[i]) || ts[i] < b.motion.t0() || ts[i] > b.motion.t1())
        throw py::value_error("ts[" + std::to_string(i) + "] = " + std::to_string(ts[i]) +
                              " is outside the domain [" + std::to_string(b.motion.t0()) + ", " +
                              std::to_string(b.motion.t1()) + "]");
  }
  const std::size_t count = n ? static_cast<std::size_t>(*n) : ts.size();
  auto* out = new std::vector<PoseD>(count);
  py::capsule owner(out, [](void* p) { delete static_cast<std::vector<PoseD>*>(p); });
  {
    py::gil_scoped_release release;
    if constexpr (requires { b.motion.sample_uniform(std::span<PoseD>(*out)); }) {
      if (n) {
        b.motion.sample_uniform(std::span<PoseD>(*out));
      } else {
        b.motion.evaluate(std::span<const double>(ts), std::span<PoseD>(*out));
      }
    } else {
      if (n) ts = io::uniform_parameters(b.motion.t0(), b.motion.t1(), *n);
      b.motion.evaluate(std::span<const double>(ts), std::span<PoseD>(*out));
    }
  }
  double* data = out->empty() ? nullptr : out->front().coefficients().data();
  return py::array_t<double>({static_cast<py::ssize_t>(count), py::ssize_t{8}}, data, owner);
}

template <class M>
void check_parameter(const M& m, double t) {
  if (!std::isfinite(t) || t < m.t0() || t > m.t1())
    throw py::value_error("t = " + std::to_string(t) + " is outside the domain [" +
                          std::to_string(m.t0()) + ", " + std::to_string(m.t1()) + "]");
}

/// The methods every motion class shares (B: a bound motion, its `motion` and `reference_point`).
template <class B>
void bind_motion(py::class_<B>& c) {
  using M = decltype(B::motion);
  c.def("evaluate",
        [](const B& b, double t) {
          check_parameter(b.motion, t);
          return b.motion.evaluate(t);
        },
        py::arg("t"), "S(t) as evaluated (not normalized).")
      .def("__call__", [](const B& b, double t) {
        check_parameter(b.motion, t);
        return b.motion.evaluate(t);
      }, py::arg("t"))
      .def("derivative",
           [](const B& b, double t, int order) {
             check_parameter(b.motion, t);
             if (order < 0) throw py::value_error("derivative: order must be non-negative");
             if constexpr (M::kMaxDerivativeOrder >= 0) {
               if (order > M::kMaxDerivativeOrder)
                 throw py::value_error("derivative: this motion has exact derivatives up to order " +
                                       std::to_string(M::kMaxDerivativeOrder));
             }
             return b.motion.derivative(t, order);
           },
           py::arg("t"), py::arg("order") = 1, "d^k S/dt^k at t (exact).")
      .def("sample", &sample<B>, py::arg("ts") = py::none(), py::kw_only(), py::arg("n") = py::none(),
           py::arg("point") = py::none(),
           "Kinematics at the parameters ts (or n equally spaced ones, ends included) of the body "
           "point `point` (default: the reference point), from exact derivatives: a dict of arrays "
           "t (N,), pose (N, 8), position, velocity, angular_velocity (world frame, per unit "
           "parameter), axis (N, 3), angle (N,), axis_defined (N,), acceleration and "
           "angular_acceleration (world frame, per unit parameter squared; N, 3).")
      .def("poses", &poses<B>, py::arg("ts") = py::none(), py::kw_only(), py::arg("n") = py::none(),
           "S(t) alone (as evaluated, not normalized) at the parameters ts, or at n equally spaced "
           "ones (ends included): an (N, 8) array.")
      .def_property_readonly("domain", [](const B& b) { return py::make_tuple(b.motion.t0(), b.motion.t1()); })
      .def_property_readonly("reference_point", [](const B& b) { return array3(b.reference_point); });
}

/// The methods of the motion-file classes (Bézier, B-spline, slerp).
template <class M>
void bind_common(py::class_<Bound<M>>& c) {
  using B = Bound<M>;
  bind_motion(c);
  c.def_property_readonly("control_poses", [](const B& b) { return pose_array(b.motion.control_poses()); },
                             "The control poses, an (m, 8) array (coefficient order of Pose).")
      .def_property_readonly("degree", [](const B& b) { return b.motion.degree(); })
      .def("to_dict", [](const B& b) { return from_json(io::to_json(motion_file(b))); },
           "The motion file (io/motion_file.hpp) as a dict.")
      .def("to_json", [](const B& b) { return io::motion_file_text(motion_file(b)); },
           "The motion file's text, as `g4motion solve` writes it.")
      .def("__repr__", [](const B& b) {
        const io::MotionFile f = motion_file(b);
        std::ostringstream s;
        s << (f.kind == "bezier" ? "BezierMotion" : f.kind == "bspline" ? "BSplineMotion" : "SlerpMotion")
          << "(degree=" << f.degree << ", control poses=" << f.control_poses.size() << ", domain=["
          << f.t0 << ", " << f.t1 << "])";
        return s.str();
      });
}

// ---- Theorem 5.1 ---------------------------------------------------------------------------------

fitting::EndRoot root_of(const std::string& root) {
  if (root == "positive_cos" || root == "positive") return fitting::EndRoot::positive_cos;
  if (root == "negative_cos" || root == "negative") return fitting::EndRoot::negative_cos;
  throw py::value_error("root: expected \"positive_cos\" or \"negative_cos\", got \"" + root + "\"");
}

bool far_end_of(const std::string& end) {
  if (end == "start") return false;
  if (end == "end") return true;
  throw py::value_error("end: expected \"start\" or \"end\", got \"" + end + "\"");
}

struct EndInputs {
  Vec3 velocity, angular_velocity, reference_point;
  double t0, t1, rate;
  bool far;
};

EndInputs end_inputs(const py::handle& v, const py::handle& w, int degree, const py::handle& domain,
                     const py::handle& reference_point, const std::string& end) {
  if (degree < 1 || degree > kMaxDegree)
    throw py::value_error("degree: expected 1.." + std::to_string(kMaxDegree) + ", got " + std::to_string(degree));
  EndInputs in;
  in.velocity = vec3(v, "velocity");
  in.angular_velocity = vec3(w, "angular_velocity");
  in.reference_point = vec3(reference_point, "reference_point");
  for (const Vec3* x : {&in.velocity, &in.angular_velocity, &in.reference_point})
    if (!x->allFinite()) throw py::value_error("end_control_pose: the vectors must be finite");
  std::tie(in.t0, in.t1) = domain_of(domain);
  in.rate = fitting::bezier_end_rate(degree, in.t0, in.t1);
  in.far = far_end_of(end);
  return in;
}

void check_pose(const PoseD& s, const char* name) {
  if (!s.is_finite()) throw py::value_error(std::string(name) + ": the pose is not finite");
  if (!(s.norm().scalar > 0.0)) throw py::value_error(std::string(name) + ": the pose has zero norm S̄S");
}

PoseD end_control_pose(const PoseD& s, const py::handle& v, const py::handle& w, int degree,
                       const py::handle& domain, const py::handle& reference_point,
                       const std::string& root, const std::string& end) {
  check_pose(s, "pose");
  const EndInputs in = end_inputs(v, w, degree, domain, reference_point, end);
  const fitting::EndRoot r = root_of(root);
  try {
    return in.far ? fitting::far_end_control_pose(s, in.reference_point, in.velocity, in.angular_velocity, in.rate, r)
                  : fitting::end_control_pose(s, in.reference_point, in.velocity, in.angular_velocity, in.rate, r);
  } catch (const fitting::InfeasibleEndError& e) {
    throw EndInfeasible{e.what(), e.smallest_bezier_degree(in.t0, in.t1), e.omega_norm(), e.rate()};
  }
}

PoseD end_control_pose_family(const PoseD& s, const py::handle& v, const py::handle& w, int degree,
                              const py::object& free, const py::handle& domain,
                              const py::handle& reference_point, const std::string& end) {
  check_pose(s, "pose");
  const EndInputs in = end_inputs(v, w, degree, domain, reference_point, end);
  // The family's free parts are those of S̄0S1 for the motion as constructed (at the far end, of
  // the time-reversed one); unset: scalar 1 and the εω part that makes Y a scaled unit pose.
  fitting::EndFreeParts<double> parts{};
  if (free.is_none()) {
    const Vec3 vv = in.far ? Vec3(-in.velocity) : in.velocity;
    const Vec3 ww = in.far ? Vec3(-in.angular_velocity) : in.angular_velocity;
    parts = fitting::scaled_unit_free_parts(vv, ww, in.rate);
  } else {
    const Array a = as_array(free, "free");
    if (a.ndim() != 1 || a.shape(0) != 2)
      throw py::value_error("free: expected (scalar, omega), got shape " + shape_text(a));
    parts = {a.data()[0], a.data()[1]};
    if (!std::isfinite(parts.scalar) || !std::isfinite(parts.omega) || parts.scalar == 0.0)
      throw py::value_error("free: expected finite parts with a non-zero scalar");
  }
  return in.far ? fitting::far_end_control_pose_family(s, in.reference_point, in.velocity, in.angular_velocity, in.rate, parts)
                : fitting::end_control_pose_family(s, in.reference_point, in.velocity, in.angular_velocity, in.rate, parts);
}

// ---- solve, load_motion --------------------------------------------------------------------------

/// A spec given as a dict (to_json) or as JSON text (read as the command line reads a spec file:
/// syntax errors and duplicate keys are InputErrors at their pointer).
io::Json spec_json(const py::object& spec_in) {
  if (py::isinstance<py::str>(spec_in)) return io::parse_spec_text(spec_in.cast<std::string>());
  return to_json(spec_in, "", 0);
}

py::object solve(const py::object& spec_in) {
  const io::SolveSpec spec = io::parse_spec(spec_json(spec_in));
  io::MotionFile file;
  {
    py::gil_scoped_release release;
    file = app::solve(spec);
  }
  return wrap(io::make_motion(file), file.reference_point);
}

py::object load_motion(const py::object& d) {
  io::MotionFile file;
  if (py::isinstance<py::str>(d))
    file = io::parse_motion_file_text(d.cast<std::string>());
  else
    file = io::parse_motion_file(to_json(d, "", 0));
  return wrap(io::make_motion(file), file.reference_point);
}

// ---- calc ------------------------------------------------------------------------------------------

py::tuple calc(const std::string& program, bool exact) {
  io::CalcValue value;
  {
    py::gil_scoped_release release;
    try {
      value = io::evaluate_calc(program, exact ? io::CalcMode::exact : io::CalcMode::floating);
    } catch (const io::SourceError& e) {
      std::string message = io::format_calc_error(program, e);
      if (!message.empty() && message.back() == '\n') message.pop_back();
      throw CalcFailure{message, e.position()};
    }
  }
  const std::string text = io::to_text(value);
  const nlohmann::ordered_json j = io::to_json(value);
  const py::object fraction = py::module_::import("fractions").attr("Fraction");
  py::dict blades;
  for (const auto& [blade, series] : j.items()) {
    py::dict terms;
    for (const auto& [power, coefficient] : series.items()) {
      const std::string c = coefficient.get<std::string>();
      terms[py::int_(std::stoll(power))] = exact ? fraction(c) : py::float_(std::stod(c));
    }
    blades[py::str(blade)] = terms;
  }
  return py::make_tuple(text, blades);
}

// ---- the comparison methods of `g4motion compare` (experiments/compare.hpp) -----------

#ifdef G4MOTION_PYTHON_HAS_EXPERIMENTS

/// A motion of any registered method (AnyMotion) with the spec's reference point
/// (the point sample() follows by default) and the name of the method that built it.
struct BoundCompared {
  AnyMotion motion;
  Vec3 reference_point = Vec3::Zero();
  std::string method;
  std::optional<double> energy_error;  ///< an optimum's discretisation error |E_K − E_2K|
};

/// The problem of a spec dict, named "spec" unless told otherwise: converted as solve(spec) converts
/// it (to_json, io::parse_spec), so invalid input raises the same InputError with its pointer.
experiments::CompareProblem compare_problem_of(const py::object& spec_in, const std::string& name) {
  return experiments::problem_from_spec(io::parse_spec(spec_json(spec_in)), name);
}

/// The method names asked for: each registered (std::invalid_argument → ValueError naming the
/// known methods), none twice, at least one.
std::vector<std::string> method_names(const py::object& methods) {
  if (methods.is_none()) return experiments::default_methods();
  if (py::isinstance<py::str>(methods))
    throw py::type_error("methods: expected a list of method names, got a string");
  std::vector<std::string> names;
  for (const auto& h : methods) {
    if (!py::isinstance<py::str>(h)) throw py::type_error("methods: expected method names (str)");
    const std::string name = h.cast<std::string>();
    (void)experiments::find_method(name);
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw py::value_error("methods: method '" + name + "' given twice");
    names.push_back(name);
  }
  if (names.empty()) throw py::value_error("methods: no method given");
  return names;
}

/// Builds the motion of `method` for the problem without the GIL. A method that cannot meet the
/// constraints raises what solve() raises for them: the one translation of app/spec_errors.hpp.
experiments::MethodOutput construct_method(const fitting::Method& entry,
                                           const experiments::CompareProblem& problem) {
  py::gil_scoped_release release;
  return app::with_spec_errors([&] { return entry.construct(problem); });
}

BoundCompared method_motion(const py::object& spec, const std::string& method) {
  const fitting::Method& entry = experiments::find_method(method);
  const experiments::CompareProblem problem = compare_problem_of(spec, "spec");
  experiments::MethodOutput out = construct_method(entry, problem);
  return BoundCompared{std::move(out.motion), problem.problem.reference_point, method, out.energy_error};
}

py::array_t<double> points_array(const std::vector<Vec3>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  double* p = out.mutable_data();
  for (std::size_t i = 0; i < points.size(); ++i) {
    p[3 * i] = points[i].x();
    p[3 * i + 1] = points[i].y();
    p[3 * i + 2] = points[i].z();
  }
  return out;
}

py::array_t<double> values_array(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

/// One MethodRow (experiments/compare.hpp) as a dict of its fields. Unset values are None, and so
/// is every number of a failed row (results.csv leaves those fields empty); meets_constraints of a
/// failed row is False.
py::dict row_dict(const experiments::MethodRow& r) {
  py::dict d;
  d["problem"] = r.problem;
  d["method"] = r.method;
  d["ok"] = r.ok;
  d["reason"] = r.reason;
  for (const auto& [column, value] : experiments::row_numbers(r)) d[py::str(std::string(column))] = optional_object(value);
  d["homotopy_classes"] = r.ok && r.homotopy_classes ? py::object(py::str(*r.homotopy_classes)) : py::none();
  d["meets_constraints"] = r.ok && r.meets_constraints;
  return d;
}

/// compare(spec, methods, profiles): compare_problem on the spec's problem (without the GIL), one
/// dict per method in the order asked for; with profiles, each succeeded row also has "profile"
/// (t, position (N, 3), axes (3, N, 3), speed, angular_speed — profiles.json's sampling), a failed
/// row None.
py::list compare(const py::object& spec, const py::object& methods, bool profiles, const std::string& name) {
  const std::vector<std::string> names = method_names(methods);
  const experiments::CompareProblem problem = compare_problem_of(spec, name);
  experiments::CompareOptions options;
  options.profiles = profiles;
  experiments::ProblemResult result;
  {
    py::gil_scoped_release release;
    result = experiments::compare_problem(problem, names, options);
  }
  py::list out;
  for (const experiments::MethodRow& r : result.rows) {
    py::dict d = row_dict(r);
    if (profiles) {
      const auto p = std::find_if(result.profiles.begin(), result.profiles.end(),
                                  [&](const experiments::MethodProfile& mp) { return mp.method == r.method; });
      if (p == result.profiles.end()) {
        d["profile"] = py::none();
      } else {
        py::dict prof;
        prof["t"] = values_array(p->paths.t);
        prof["position"] = points_array(p->paths.reference);
        const std::size_t n = p->paths.t.size();
        py::array_t<double> axes({py::ssize_t{3}, static_cast<py::ssize_t>(n), py::ssize_t{3}});
        double* pa = axes.mutable_data();
        for (std::size_t k = 0; k < 3; ++k)
          for (std::size_t i = 0; i < n && i < p->paths.axes[k].size(); ++i)
            for (std::size_t c = 0; c < 3; ++c) pa[(k * n + i) * 3 + c] = p->paths.axes[k][i][static_cast<Eigen::Index>(c)];
        prof["axes"] = axes;
        prof["speed"] = values_array(p->speed);
        prof["angular_speed"] = values_array(p->angular_speed);
        d["profile"] = prof;
      }
    }
    out.append(d);
  }
  return out;
}

void bind_compare(py::module_& m) {
  py::class_<BoundCompared> compared(m, "ComparedMotion",
                                     "The motion of one method of `g4motion compare` "
                                     "(fitting/methods.hpp), built by method_motion(spec, method): "
                                     "exact S, S′, S″ on its domain.");
  bind_motion(compared);
  compared
      .def_property_readonly("breakpoints", [](const BoundCompared& b) { return values_array(b.motion.breakpoints()); },
                             "t0, the interior breakpoints (or knots) of the method's motion, t1.")
      .def_property_readonly("method", [](const BoundCompared& b) { return b.method; })
      .def_property_readonly("energy_error", [](const BoundCompared& b) { return optional_object(b.energy_error); },
                             "The discretisation error |E_K − E_2K| of the reference optimum (None for the other "
                             "methods).")
      .def("__repr__", [](const BoundCompared& b) {
        std::ostringstream s;
        s << "ComparedMotion(method=" << b.method << ", domain=[" << b.motion.t0() << ", " << b.motion.t1()
          << "], pieces=" << (b.motion.breakpoints().size() - 1) << ")";
        return s.str();
      });

  m.def("methods", [] {
    py::list out;
    for (const fitting::Method& e : fitting::method_registry()) out.append(py::make_tuple(e.name, e.description));
    return out;
  }, "The methods of `g4motion compare`: a list of (name, description), in the order of results.csv.");
  m.def("method_claims", [](const std::string& name) {
    const fitting::Method& method = fitting::find_method(name);
    py::list roles, properties;
    for (const fitting::MethodRole r : method.roles) roles.append(std::string(fitting::to_string(r)));
    for (const fitting::MethodProperty p : method.properties) properties.append(std::string(fitting::to_string(p)));
    py::dict d;
    d["roles"] = roles;
    d["properties"] = properties;
    return d;
  }, py::arg("method"),
        "What a method of `g4motion compare` claims (fitting/methods.hpp): {'roles': [...], "
        "'properties': [...]}, e.g. roles 'reference_optimum', 'path_reference', 'expensive' and "
        "properties 'meets_constraints', 'world_invariant'. ValueError for an unknown method.");
  m.def("default_methods", [] { return experiments::default_methods(); },
        "The methods compare() runs by default: every registered one that is not expensive.");
  m.def("method_motion", &method_motion, py::arg("spec"), py::arg("method"),
        "The motion the comparison method `method` builds for a spec (a dict of the JSON structure of "
        "io/spec.hpp; its degree and motion kind are not used), a ComparedMotion. ValueError naming "
        "the known methods for an unknown one; InputError/UnmetConstraintError/InfeasibleEndError "
        "when the method cannot meet the constraints.");
  m.def("compare", &compare, py::arg("spec"), py::arg("methods") = py::none(), py::kw_only(),
        py::arg("profiles") = false, py::arg("name") = "spec",
        "What `g4motion compare` measures for a spec: one dict per method (default: default_methods()) "
        "with the fields of results.csv (None for unset values and for the numbers of a failed row). A "
        "method that fails gives a row with ok False and its reason, never an exception. With "
        "profiles=True each row also has 'profile' (t, position, axes, speed, angular_speed; None "
        "for a failed row). The GIL is released while it runs.");
}

#endif  // G4MOTION_PYTHON_HAS_EXPERIMENTS

// ---- Pose helpers ----------------------------------------------------------------------------------

std::string paper_text(const PoseD& s) {
  std::ostringstream o;
  o.precision(6);
  o << s;
  return o.str();
}

PoseD inverse(const PoseD& s) {
  // S⁻¹ = S̄ (S̄S)⁻¹ with S̄S = a + εbω (which commutes with S) and (a + εbω)⁻¹ = 1/a − ε(b/a²)ω.
  const Pseudoscalar<double> n = s.norm();
  if (!(n.scalar > 0.0)) throw py::value_error("Pose.inverse: the pose has zero norm S̄S");
  return s.reverse() * Pseudoscalar<double>{1.0 / n.scalar, -n.omega / (n.scalar * n.scalar)};
}

py::array_t<double> transform(const PoseD& s, const py::handle& points) {
  const Array a = as_array(points, "points");
  const bool single = a.ndim() == 1;
  if (!((single && a.shape(0) == 3) || (a.ndim() == 2 && a.shape(1) == 3)))
    throw py::value_error("points: expected an (N, 3) array (or one point of shape (3,)), got shape " +
                          shape_text(a));
  if (!(s.norm().scalar > 0.0)) throw py::value_error("Pose.transform: the pose has zero norm S̄S");
  const std::size_t n = single ? 1 : static_cast<std::size_t>(a.shape(0));
  py::array_t<double> out = single ? py::array_t<double>(3)
                                   : py::array_t<double>({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  const double* in = a.data();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    const PointTransform<double> f(s);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 y = f(Vec3(in[3 * i], in[3 * i + 1], in[3 * i + 2]));
      o[3 * i] = y.x();
      o[3 * i + 1] = y.y();
      o[3 * i + 2] = y.z();
    }
  }
  return out;
}

}  // namespace

}  // namespace g4motion::python

PYBIND11_MODULE(_g4motion, m) {
  using namespace g4motion;
  using namespace g4motion::python;
  m.doc() = "g4motion: rigid-body motions in the geometric algebra G4 (Mullineux, Cripps & Cross, "
            "CAGD 2018) — poses, Bézier/B-spline/slerp motions, Theorem 5.1, solve and calc.";

  // ---- exceptions ----
  ExceptionTypes& ex = exception_types();
  ex.input = PyErr_NewExceptionWithDoc(
      "g4motion.InputError",
      "Invalid input, located by a JSON pointer (attributes: pointer, message); str() is the "
      "message of the g4motion command line, \"<pointer>: <message>\".",
      PyExc_ValueError, nullptr);
  ex.unmet = PyErr_NewExceptionWithDoc(
      "g4motion.UnmetConstraintError",
      "Valid constraints that cannot be met as asked (the command line's exit status 3).", ex.input, nullptr);
  ex.infeasible = PyErr_NewExceptionWithDoc(
      "g4motion.InfeasibleEndError",
      "Theorem 5.1 has no unit solution: |Omega| >= 2n/(t1 - t0) (sin beta0 >= 1). Attributes: "
      "degree (the smallest Bezier degree that works, or None when no degree does), omega_norm, "
      "rate (None from solve), pointer (the JSON pointer from solve, None from end_control_pose).",
      ex.unmet, nullptr);
  ex.calc = PyErr_NewExceptionWithDoc(
      "g4motion.CalcError",
      "A malformed calc expression or one that cannot be evaluated; str() is the command line's "
      "message with a caret under the offending character (attribute: position, 0-based offset).",
      PyExc_ValueError, nullptr);
  if (!ex.input || !ex.unmet || !ex.infeasible || !ex.calc) throw py::error_already_set();
  m.add_object("InputError", py::handle(ex.input));
  m.add_object("UnmetConstraintError", py::handle(ex.unmet));
  m.add_object("InfeasibleEndError", py::handle(ex.infeasible));
  m.add_object("CalcError", py::handle(ex.calc));

  py::register_exception_translator([](std::exception_ptr p) {
    const ExceptionTypes& types = exception_types();
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::InfeasibleEndError& e) {
      raise_with(types.infeasible, e.what(),
                 {{"degree", optional_object(e.degree())},
                  {"omega_norm", optional_object(e.omega_norm())},
                  {"rate", optional_object(e.rate())},
                  {"pointer", py::str(e.pointer())},
                  {"message", py::str(e.message())}});
    } catch (const EndInfeasible& e) {
      raise_with(types.infeasible, e.what,
                 {{"degree", py::int_(e.degree)},
                  {"omega_norm", py::float_(e.omega_norm)},
                  {"rate", py::float_(e.rate)},
                  {"pointer", py::none()},
                  {"message", py::str(e.what)}});
    } catch (const CalcFailure& e) {
      raise_with(types.calc, e.message, {{"position", py::int_(e.position)}});
    } catch (const fitting::InfeasibleEndError& e) {
      raise_with(types.infeasible, e.what(),
                 {{"degree", py::none()}, {"omega_norm", py::float_(e.omega_norm())},
                  {"rate", py::float_(e.rate())}, {"pointer", py::none()}, {"message", py::str(e.what())}});
    } catch (const io::UnmetConstraintError& e) {
      raise_with(types.unmet, e.what(), {{"pointer", py::str(e.pointer())}, {"message", py::str(e.message())}});
    } catch (const io::InputError& e) {
      raise_with(types.input, e.what(), {{"pointer", py::str(e.pointer())}, {"message", py::str(e.message())}});
    } catch (const io::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const io::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  // ---- Pose ----
  py::class_<PoseD>(m, "Pose",
                    "A pose: an even element of G4 reduced to the 8 coefficients the paper prints, in "
                    "the order 1, εe01, εe02, εe03, e12, e13, e23, εω. A point x maps to S̄xS; in a "
                    "product A * B, A acts first.")
      .def(py::init<>(), "The identity pose 1.")
      .def(py::init([](const py::object& c) { return pose_from_coefficients(c); }), py::arg("coefficients"),
           "From the 8 coefficients 1, εe01, εe02, εe03, e12, e13, e23, εω.")
      .def_static("identity", &PoseD::identity)
      .def_static("rotation",
                  [](const py::object& axis, double angle) { return PoseD::rotation(normalized_axis(vec3(axis, "axis")), angle); },
                  py::arg("axis"), py::arg("angle"), "Rotation through angle (right-handed) about axis through the origin.")
      .def_static("translation", [](const py::object& d) { return PoseD::translation(vec3(d, "d")); }, py::arg("d"),
                  "Translation through d: 1 + ½εe0d.")
      .def_static(
          "from_position_axis_angle",
          [](const py::object& r, const py::object& axis, double angle) {
            Vec3 a = vec3(axis, "axis");
            // As the solve spec: the axis is normalized; a zero axis only with a zero angle.
            if (a.squaredNorm() == 0.0) {
              if (angle != 0.0) throw py::value_error("axis: a zero axis needs a zero angle");
              a = Vec3(0, 0, 1);
            }
            if (!std::isfinite(angle)) throw py::value_error("angle: expected a finite number");
            const PoseD s = PoseD::from_position_axis_angle(vec3(r, "position"), normalized_axis(a), angle);
            if (!s.is_finite()) throw py::value_error("from_position_axis_angle: the pose is not finite");
            return s;
          },
          py::arg("position"), py::arg("axis"), py::arg("angle"),
          "The pose (r, a, γ) of Section 6: R(a, γ)·T(r) — rotate about the origin, then move the "
          "reference point to r. The axis is normalized.")
      .def_static(
          "from_matrix",
          [](const py::object& mat, double tolerance) {
            const Array a = as_array(mat, "matrix");
            if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
              throw py::value_error("matrix: expected a 4×4 array, got shape " + shape_text(a));
            Matrix4<double> mm;
            for (int i = 0; i < 4; ++i)
              for (int j = 0; j < 4; ++j) mm(i, j) = a.data()[4 * i + j];
            return PoseD::from_matrix(mm, tolerance);
          },
          py::arg("matrix"), py::arg("tolerance") = 1e-9,
          "From a rigid 4×4 homogeneous matrix (ValueError if it is not one, to tolerance).")
      .def_static(
          "from_quaternion_translation",
          [](const py::object& q, const py::object& t) {
            const Array a = as_array(q, "quaternion");
            if (a.ndim() != 1 || a.shape(0) != 4)
              throw py::value_error("quaternion: expected (w, x, y, z), got shape " + shape_text(a));
            Eigen::Quaterniond qq(a.data()[0], a.data()[1], a.data()[2], a.data()[3]);
            const double n = qq.norm();
            if (!(n > 0.0) || !std::isfinite(n)) throw py::value_error("quaternion: expected a non-zero finite quaternion");
            qq.coeffs() /= n;
            return PoseD::from_quaternion_translation(qq, vec3(t, "translation"));
          },
          py::arg("quaternion"), py::arg("translation"),
          "Rotation by the (Hamilton, x ↦ q x q*) quaternion q = (w, x, y, z), normalized, then "
          "translation.")
      .def_property_readonly("coefficients", [](const PoseD& s) {
        py::array_t<double> out(8);
        for (std::size_t i = 0; i < 8; ++i) out.mutable_data()[i] = s.coefficients()[i];
        return out;
      }, "The 8 coefficients 1, εe01, εe02, εe03, e12, e13, e23, εω (a copy).")
      .def("__mul__", [](const PoseD& a, const PoseD& b) { return a * b; }, py::is_operator())
      .def("__mul__", [](const PoseD& a, double k) { return a * k; }, py::is_operator())
      .def("__rmul__", [](const PoseD& a, double k) { return a * k; }, py::is_operator())
      .def("__truediv__", [](const PoseD& a, double k) { return a / k; }, py::is_operator())
      .def("__add__", [](const PoseD& a, const PoseD& b) { return a + b; }, py::is_operator())
      .def("__sub__", [](const PoseD& a, const PoseD& b) { return a - b; }, py::is_operator())
      .def("__neg__", [](const PoseD& a) { return -a; })
      .def("__eq__", [](const PoseD& a, const PoseD& b) { return a == b; }, py::is_operator())
      .def("reverse", &PoseD::reverse, "The reverse S̄ (bivectors change sign).")
      .def("inverse", &inverse, "S⁻¹ = S̄ (S̄S)⁻¹, so that S * S.inverse() = 1.")
      .def("norm", [](const PoseD& s) {
        const auto n = s.norm();
        return py::make_tuple(n.scalar, n.omega);
      }, "S̄S = a + εbω as (a, b).")
      .def("normalized", &PoseD::normalized, "S divided by √(S̄S): the same transform with S̄S = 1.")
      .def("transform", &transform, py::arg("points"),
           "The Cartesian points S̄PS of an (N, 3) array of points (or of one point, shape (3,)).")
      .def("matrix", [](const PoseD& s) {
        const Matrix4<double> mm = s.to_matrix();
        py::array_t<double> out({py::ssize_t{4}, py::ssize_t{4}});
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) out.mutable_data()[4 * i + j] = mm(i, j);
        return out;
      }, "The 4×4 homogeneous matrix of the transform.")
      .def_property_readonly("quaternion", [](const PoseD& s) {
        const auto qt = s.to_quaternion_translation();
        py::array_t<double> out(4);
        double* p = out.mutable_data();
        p[0] = qt.rotation.w();
        p[1] = qt.rotation.x();
        p[2] = qt.rotation.y();
        p[3] = qt.rotation.z();
        return out;
      }, "The rotation as a unit (Hamilton, x ↦ q x q*) quaternion (w, x, y, z).")
      .def_property_readonly("translation_part", [](const PoseD& s) { return array3(s.translation_part()); },
                             "Where the origin goes.")
      .def("position_axis_angle", [](const PoseD& s) {
        const auto r = s.to_position_axis_angle();
        return py::make_tuple(array3(r.position), array3(r.axis), r.angle);
      }, "(r, a, γ): γ ∈ [0, 2π], sin(γ/2) ≥ 0; at the identity rotation a = (0, 0, 1) "
         "(see axis_defined).")
      .def_property_readonly("axis_defined", [](const PoseD& s) { return s.to_position_axis_angle().axis_defined; })
      .def("__str__", &paper_text)
      .def("__repr__", [](const PoseD& s) { return "Pose(" + paper_text(s) + ")"; });

  // ---- motions ----
  py::class_<BoundBezier> bezier(m, "BezierMotion",
                                 "A Bézier motion S(t) = Σ B_{n,i}(u) S_i (Section 3, eqs. (5)–(6)) on [t0, t1].");
  bezier.def(py::init([](const py::object& poses, const py::object& domain, const py::object& reference_point) {
               const auto [t0, t1] = domain_of(domain);
               return BoundBezier{BezierMotion<double>(poses_from_array(poses), t0, t1),
                                  vec3(reference_point, "reference_point")};
             }),
             py::arg("control_poses"), py::arg("domain") = py::make_tuple(0.0, 1.0),
             py::arg("reference_point") = py::make_tuple(0.0, 0.0, 0.0),
             "From an (n + 1, 8) array of control poses.");
  bind_common(bezier);

  py::class_<BoundBSpline> bspline(m, "BSplineMotion",
                                   "A B-spline motion of degree d with m control poses and m + d + 1 knots; "
                                   "domain [knots[d], knots[m]].");
  bspline.def(py::init([](const py::object& poses, const py::object& knots, int degree, const py::object& reference_point) {
                const Array k = as_array(knots, "knots");
                if (k.ndim() != 1) throw py::value_error("knots: expected a 1-D array, got shape " + shape_text(k));
                return BoundBSpline{BSplineMotion<double>(poses_from_array(poses),
                                                          std::vector<double>(k.data(), k.data() + k.size()), degree),
                                    vec3(reference_point, "reference_point")};
              }),
              py::arg("control_poses"), py::arg("knots"), py::arg("degree"),
              py::arg("reference_point") = py::make_tuple(0.0, 0.0, 0.0));
  bspline.def_static("clamped_uniform",
                     [](const py::object& poses, int degree, const py::object& domain, const py::object& reference_point) {
                       const auto [t0, t1] = domain_of(domain);
                       return BoundBSpline{BSplineMotion<double>::clamped_uniform(poses_from_array(poses), degree, t0, t1),
                                           vec3(reference_point, "reference_point")};
                     },
                     py::arg("control_poses"), py::arg("degree"), py::arg("domain") = py::make_tuple(0.0, 1.0),
                     py::arg("reference_point") = py::make_tuple(0.0, 0.0, 0.0),
                     "Clamped knots (degree + 1 at each end) with uniform interior knots.");
  bind_common(bspline);
  bspline.def_property_readonly("knots", [](const BoundBSpline& b) {
    const auto& k = b.motion.knots();
    py::array_t<double> out(static_cast<py::ssize_t>(k.size()));
    std::copy(k.begin(), k.end(), out.mutable_data());
    return out;
  });

  py::class_<BoundSlerp> slerp(m, "SlerpMotion",
                               "The multiplicative (slerp) tableau U(ŪV)^t on the same control poses (normalized).");
  slerp.def(py::init([](const py::object& poses, const py::object& domain, const py::object& reference_point) {
              const auto [t0, t1] = domain_of(domain);
              return BoundSlerp{SlerpMotion<double>(poses_from_array(poses), t0, t1),
                                vec3(reference_point, "reference_point")};
            }),
            py::arg("control_poses"), py::arg("domain") = py::make_tuple(0.0, 1.0),
            py::arg("reference_point") = py::make_tuple(0.0, 0.0, 0.0));
  bind_common(slerp);

  // ---- functions ----
  m.def("solve", &solve, py::arg("spec"),
        "The motion `g4motion solve` builds from a spec (a dict of the JSON structure of io/spec.hpp, "
        "or its JSON text): "
        "a BezierMotion or BSplineMotion. Raises InputError/UnmetConstraintError (with the command "
        "line's JSON-pointer message) or InfeasibleEndError.");
  m.def("load_motion", &load_motion, py::arg("motion_file"),
        "A motion from a motion file (a dict, or its JSON text) as `g4motion sample` reads it.");
  m.def("end_control_pose", &end_control_pose, py::arg("pose"), py::arg("velocity"), py::arg("angular_velocity"),
        py::arg("degree"), py::kw_only(), py::arg("domain") = py::make_tuple(0.0, 1.0),
        py::arg("reference_point") = py::make_tuple(0.0, 0.0, 0.0), py::arg("root") = "positive_cos",
        py::arg("end") = "start",
        "Theorem 5.1: the control pose next to `pose` (S1 from S0 at end='start', S_{n-1} from S_n at "
        "end='end') of a Bézier motion of the given degree on `domain` whose reference point has "
        "velocity v and whose world angular velocity is Ω there. Raises InfeasibleEndError (with "
        "the smallest degree that works) when |Ω| ≥ 2n/(t1 − t0).");
  m.def("end_control_pose_family", &end_control_pose_family, py::arg("pose"), py::arg("velocity"),
        py::arg("angular_velocity"), py::arg("degree"), py::kw_only(), py::arg("free") = py::none(),
        py::arg("domain") = py::make_tuple(0.0, 1.0), py::arg("reference_point") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("end") = "start",
        "The whole solution family of Theorem 5.1: `free` = (scalar, omega), the free scalar and εω "
        "parts of S̄0S1; default (1, (Ω·v)/(4m²)), which exists for every |Ω|. Meets the velocity "
        "constraints; S1 is unit only for the roots of end_control_pose.");
  m.def("calc", &calc, py::arg("expr"), py::arg("exact") = true,
        "Evaluates a calc program (g4motion calc): returns (text, {blade: {ε power: coefficient}}), "
        "coefficients fractions.Fraction when exact, float otherwise; the scalar blade is \"1\". "
        "Raises CalcError.");
  m.attr("kMaxDegree") = kMaxDegree;

  // ---- the comparison methods, when the module is built with g4motion::experiments ----
#ifdef G4MOTION_PYTHON_HAS_EXPERIMENTS
  bind_compare(m);
  m.attr("has_compare") = true;
#else
  m.attr("has_compare") = false;
#endif
}
