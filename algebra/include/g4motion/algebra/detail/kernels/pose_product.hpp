// Vector kernels of the pose product of doubles (Pose<double>, pose.hpp), on plain arrays of the
// 8 coefficients in the paper's order 1, εe01, εe02, εe03, e12, e13, e23, εω. They know nothing of
// Pose: out = a·b, with the reduced product of pose.hpp's file comment (Mullineux, Cripps & Cross
// 2018, Section 2). Their scalar twin is Pose::product_generic; the tests check every supported
// kernel against it, bit for bit, on all 64 basis pairs and on random operands.
#pragma once

#include "g4motion/algebra/detail/kernels/target.hpp"

#if G4MOTION_HAVE_VECTOR_EXTENSIONS
namespace g4motion::detail::kernels {

// Kernels for the pose product of doubles, compiled for AVX2/FMA and for AVX-512F and chosen at
// run time by what the processor has (instruction_set.hpp).
//
// AVX2/FMA: four-lane vectors. With a quaternion held as lanes [w x y z], the Hamilton product is
//   q⊗r = q.w[r.w r.x r.y r.z] + q.x[−r.x r.w −r.z r.y] + q.y[−r.y r.z r.w −r.x]
//       + q.z[−r.z −r.y r.x r.w].
typedef double v4d __attribute__((vector_size(32)));
/// The right-hand factor r with its three signed lane permutations, prepared once and reused.
struct QuatOperand {
  v4d r, px, py, pz;
  __attribute__((target("avx2,fma"), always_inline)) explicit QuatOperand(const v4d& q)
      : r(q),
        px(__builtin_shufflevector(q, q, 1, 0, 3, 2) * v4d{-1, 1, -1, 1}),
        py(__builtin_shufflevector(q, q, 2, 3, 0, 1) * v4d{-1, 1, 1, -1}),
        pz(__builtin_shufflevector(q, q, 3, 2, 1, 0) * v4d{-1, -1, 1, 1}) {}
};
// (Vectors are passed by reference only: by value they would change the ABI without AVX.)
__attribute__((target("avx2,fma"), always_inline)) inline v4d quat_mul(const v4d& q, const QuatOperand& r) {
  return v4d{q[0], q[0], q[0], q[0]} * r.r + v4d{q[1], q[1], q[1], q[1]} * r.px +
         v4d{q[2], q[2], q[2], q[2]} * r.py + v4d{q[3], q[3], q[3], q[3]} * r.pz;
}
/// out = a·b for poses of doubles in the paper's coefficient order (the scalar twin is Pose::product_generic):
/// qa = (s, −b23, b13, −b12), qd = (p, t1, t2, t3); (qa, qd)(qa', qd') = (qa qa', qa qd' + qd qa').
__attribute__((target("avx2,fma"), noinline)) inline void pose_product_avx2(const double* a,
                                                                           const double* b,
                                                                           double* out) {
  v4d al, ah, bl, bh;  // [s t1 t2 t3], [b12 b13 b23 p]
  __builtin_memcpy(&al, a, sizeof al);
  __builtin_memcpy(&ah, a + 4, sizeof ah);
  __builtin_memcpy(&bl, b, sizeof bl);
  __builtin_memcpy(&bh, b + 4, sizeof bh);
  const v4d sign{1, -1, 1, -1};
  const v4d qa = __builtin_shufflevector(al, ah, 0, 6, 5, 4) * sign;
  const v4d qd = __builtin_shufflevector(al, ah, 7, 1, 2, 3);
  const QuatOperand ba(__builtin_shufflevector(bl, bh, 0, 6, 5, 4) * sign);
  const QuatOperand bd(__builtin_shufflevector(bl, bh, 7, 1, 2, 3));
  const v4d real = quat_mul(qa, ba);
  const v4d dual = quat_mul(qa, bd) + quat_mul(qd, ba);
  const v4d lo = __builtin_shufflevector(real, dual, 0, 5, 6, 7);
  const v4d hi = __builtin_shufflevector(real, dual, 3, 2, 1, 4) * v4d{-1, 1, -1, 1};
  __builtin_memcpy(out, &lo, sizeof lo);
  __builtin_memcpy(out + 4, &hi, sizeof hi);
}
/// Lane i of a product-matrix column: index k selects a_k, k + 8 selects −a_k; lanes not in
/// `nonzero` are 0.
__attribute__((target("avx512f"), always_inline)) inline __m512d avx512_column(
    const __m512d& pa, const __m512d& na, __mmask8 nonzero, long long i0, long long i1,
    long long i2, long long i3, long long i4, long long i5, long long i6, long long i7) {
  return _mm512_maskz_permutex2var_pd(nonzero, pa, _mm512_setr_epi64(i0, i1, i2, i3, i4, i5, i6, i7), na);
}
/// out = a·b for poses of doubles with AVX-512F: the product is bilinear, out = Σ_j b_j M(a)e_j,
/// and every column M(a)e_j of its 8×8 matrix is a signed selection of a's coefficients (or 0).
/// One two-source lane permutation of (a, −a) forms each column already in the output order, so
/// the whole product is 7 permutations and 8 broadcast multiply-adds with no sign or output
/// shuffles. The column tables are those of product_generic; the tests check all 64 basis pairs.
__attribute__((target("avx512f"), noinline)) inline void pose_product_avx512(const double* a,
                                                                             const double* b,
                                                                             double* out) {
  const __m512d pa = _mm512_loadu_pd(a);
  const __m512d na = _mm512_sub_pd(_mm512_setzero_pd(), pa);
  // Two accumulators (columns 0–3 and 4–7) halve the dependent chain of multiply-adds.
  __m512d acc0 = _mm512_mul_pd(pa, _mm512_set1_pd(b[0]));  // column of the scalar part: a itself
  __m512d acc1 = _mm512_mul_pd(avx512_column(pa, na, 0xff, 12, 10, 1, 15, 0, 14, 5, 3), _mm512_set1_pd(b[4]));
  acc0 = _mm512_fmadd_pd(avx512_column(pa, na, 0x8e, 0, 0, 12, 13, 0, 0, 0, 6), _mm512_set1_pd(b[1]), acc0);
  acc1 = _mm512_fmadd_pd(avx512_column(pa, na, 0xff, 13, 11, 7, 1, 6, 0, 12, 10), _mm512_set1_pd(b[5]), acc1);
  acc0 = _mm512_fmadd_pd(avx512_column(pa, na, 0x8e, 0, 4, 0, 14, 0, 0, 0, 13), _mm512_set1_pd(b[2]), acc0);
  acc1 = _mm512_fmadd_pd(avx512_column(pa, na, 0xff, 14, 15, 11, 2, 13, 4, 0, 1), _mm512_set1_pd(b[6]), acc1);
  acc0 = _mm512_fmadd_pd(avx512_column(pa, na, 0x8e, 0, 5, 6, 0, 0, 0, 0, 4), _mm512_set1_pd(b[3]), acc0);
  acc1 = _mm512_fmadd_pd(avx512_column(pa, na, 0x8e, 0, 14, 5, 12, 0, 0, 0, 0), _mm512_set1_pd(b[7]), acc1);
  _mm512_storeu_pd(out, _mm512_add_pd(acc0, acc1));
}

}  // namespace g4motion::detail::kernels
#endif
