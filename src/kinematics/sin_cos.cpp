// sinCos (sin_cos.hpp), compiled once per instruction set Highway targets (foreach_target.h
// re-includes this file) and dispatched at run time, like the collision module's batched
// narrow phase. Only IEEE double adds, subtractions and multiplies, no fused multiply-add (and
// this file is compiled with -ffp-contract=off), so every target gives the same bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sin_cos.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "multiarm/kinematics/sin_cos.hpp"

#include <cmath>
#include <cstdint>

#ifndef MULTIARM_SIN_COS_CONSTANTS
#define MULTIARM_SIN_COS_CONSTANTS
namespace multiarm::kinematics::sincos_detail {
// pi/2 in four parts (fdlibm's pio2_1, pio2_2, pio2_3, pio2_3t): the first three have 33
// significant bits, so k * part is exact for |k| < 2^20 and the reduction loses nothing to
// cancellation near a multiple of pi/2.
constexpr double kPio2[4] = {1.57079632673412561417e+00, 6.07710050630396597660e-11, 2.02226624871116645580e-21,
                             8.47842766036889956997e-32};
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: x + kRound - kRound rounds x to an integer
constexpr double kFastLimit = 8.0e5;           // |x| / (pi/2) < 2^19: the reduction is exact enough
// fdlibm's __kernel_sin / __kernel_cos on [-pi/4, pi/4] (error < 1 ulp there).
constexpr double kS[6] = {-1.66666666666666324348e-01, 8.33333333332248946124e-03,  -1.98412698298579493134e-04,
                          2.75573137070700676789e-06,  -2.50507602534068634195e-08, 1.58969099521155010221e-10};
constexpr double kC[6] = {4.16666666666666019037e-02,  -1.38888888888741095749e-03, 2.48015872894767294178e-05,
                          -2.75573143513906633035e-07, 2.08757232129817482790e-09,  -1.13596475577881948265e-11};
constexpr int kMaxLanes = 8;  // AVX-512's doubles
}  // namespace multiarm::kinematics::sincos_detail
#endif

HWY_BEFORE_NAMESPACE();
namespace multiarm::kinematics {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace sincos_detail;

using D = hn::CappedTag<double, kMaxLanes>;
using V = hn::Vec<D>;

/// One vector of angles.
inline void sinCosVector(V x, V& s, V& c) {
  const D d;
  const hn::RebindToUnsigned<D> du;
  const V round = hn::Set(d, kRound);
  const V t = hn::Add(hn::Mul(x, hn::Set(d, kTwoOverPi)), round);
  const auto q = hn::BitCast(du, t);  // its low bits: the quadrant, round(x / (pi/2)) mod 4
  const V m = hn::Sub(t, round);
  V r = x;
  for (int i = 0; i < 4; ++i) r = hn::Sub(r, hn::Mul(m, hn::Set(d, kPio2[i])));
  const V z = hn::Mul(r, r);
  V ps = hn::Set(d, kS[5]);
  for (int i = 4; i >= 0; --i) ps = hn::Add(hn::Set(d, kS[i]), hn::Mul(z, ps));
  const V sr = hn::Add(r, hn::Mul(hn::Mul(z, r), ps));
  V pc = hn::Set(d, kC[5]);
  for (int i = 4; i >= 0; --i) pc = hn::Add(hn::Set(d, kC[i]), hn::Mul(z, pc));
  const V one = hn::Set(d, 1.0);
  const V hz = hn::Mul(hn::Set(d, 0.5), z);
  const V w = hn::Sub(one, hz);
  const V cr = hn::Add(w, hn::Add(hn::Sub(hn::Sub(one, w), hz), hn::Mul(z, hn::Mul(z, pc))));
  // Quadrant q: sin = sr, cr, -sr, -cr and cos = cr, -sr, -cr, sr.
  const auto one_u = hn::Set(du, 1);
  const auto two_u = hn::Set(du, 2);
  const auto swap = hn::RebindMask(d, hn::Eq(hn::And(q, one_u), one_u));
  const auto sin_sign = hn::ShiftLeft<62>(hn::And(q, two_u));
  const auto cos_sign = hn::ShiftLeft<62>(hn::And(hn::Add(q, one_u), two_u));
  s = hn::BitCast(d, hn::Xor(hn::BitCast(du, hn::IfThenElse(swap, cr, sr)), sin_sign));
  c = hn::BitCast(d, hn::Xor(hn::BitCast(du, hn::IfThenElse(swap, sr, cr)), cos_sign));
  s = hn::IfThenElse(hn::Eq(x, hn::Zero(d)), x, s);  // ±0 itself (the polynomial's sum gives +0 for -0)
}

/// Lanes sinCosVector does not serve: large or not finite.
inline bool anyOutside(V x) {
  const D d;
  return !hn::AllTrue(d, hn::Lt(hn::Abs(x), hn::Set(d, kFastLimit)));
}

/// Returns true when some angle needs libm (sinCos's second pass).
bool SinCosImpl(const double* x, int n, double* s, double* c) {
  const D d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  bool outside = false;
  int k = 0;
  for (; k + lanes <= n; k += lanes) {
    V vs, vc;
    const V vx = hn::LoadU(d, x + k);
    outside = outside || anyOutside(vx);
    sinCosVector(vx, vs, vc);
    hn::StoreU(vs, d, s + k);
    hn::StoreU(vc, d, c + k);
  }
  if (k < n) {  // the last angles, padded with zeros
    alignas(64) double xb[kMaxLanes] = {}, sb[kMaxLanes], cb[kMaxLanes];
    for (int i = k; i < n; ++i) xb[i - k] = x[i];
    V vs, vc;
    const V vx = hn::Load(d, xb);
    outside = outside || anyOutside(vx);
    sinCosVector(vx, vs, vc);
    hn::Store(vs, d, sb);
    hn::Store(vc, d, cb);
    for (int i = k; i < n; ++i) {
      s[i] = sb[i - k];
      c[i] = cb[i - k];
    }
  }
  return outside;
}

}  // namespace HWY_NAMESPACE
}  // namespace multiarm::kinematics
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace multiarm::kinematics {

HWY_EXPORT(SinCosImpl);

void sinCos(const double* x, int n, double* s, double* c) noexcept {
  if (!HWY_DYNAMIC_DISPATCH(SinCosImpl)(x, n, s, c)) return;
  for (int k = 0; k < n; ++k) {
    if (!(std::abs(x[k]) < sincos_detail::kFastLimit)) {  // large or not finite: libm (rare)
      s[k] = std::sin(x[k]);
      c[k] = std::cos(x[k]);
    }
  }
}

}  // namespace multiarm::kinematics
#endif  // HWY_ONCE
