// A Hamilton quaternion w + xi + yj + zk over any scalar type, written out so that products
// inline fully: the value type of the two halves (qa, qd) of a pose (pose.hpp, file comment), in
// which the reduced product of G4's even subalgebra is the dual-quaternion product
//     (qa, qd)(qa', qd') = (qa qa', qa qd' + qd qa')
// (Mullineux, Cripps & Cross 2018, Section 2). Not Eigen::Quaternion: the operations below fix
// their order of floating-point operations, on which the library's bit-identical results rest.
#pragma once

#include <type_traits>

#include "g4motion/algebra/eigen_types.hpp"

namespace g4motion {

template <class T>
struct Quaternion {
  T w, x, y, z;
};

/// The Hamilton product a b.
template <class T>
inline Quaternion<T> operator*(const Quaternion<T>& a, const Quaternion<T>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
/// The component-wise sum a + b.
template <class T>
inline Quaternion<T> operator+(const Quaternion<T>& a, const Quaternion<T>& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
/// Every component times k (on the right: a.w·k, ...).
template <class T>
inline Quaternion<T> operator*(const Quaternion<T>& a, const T& k) {
  return {a.w * k, a.x * k, a.y * k, a.z * k};
}
/// The conjugate w − xi − yj − zk.
template <class T>
inline Quaternion<T> conjugate(const Quaternion<T>& a) {
  return {a.w, -a.x, -a.y, -a.z};
}
/// The Euclidean inner product of the four components (|a|² for a = b).
template <class T>
inline T dot(const Quaternion<T>& a, const Quaternion<T>& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
/// The pure quaternion 0 + v.
template <class T>
inline Quaternion<T> pure_quaternion(const Vector3<T>& v) {
  return {T(0), v.x(), v.y(), v.z()};
}
/// The same for an Eigen expression of a 3-vector.
template <class D>
  requires std::is_base_of_v<Eigen::MatrixBase<D>, D>
Quaternion<typename D::Scalar> pure_quaternion(const Eigen::MatrixBase<D>& v) {
  return pure_quaternion(Vector3<typename D::Scalar>(v));
}
/// The vector part (x, y, z).
template <class T>
inline Vector3<T> vector_part(const Quaternion<T>& a) {
  return Vector3<T>(a.x, a.y, a.z);
}

}  // namespace g4motion
