// sin and cos of one angle in one call, for the forward-kinematics hot path, inline and without
// branches on the quadrant. glibc's sincos (x86-64, FMA variant) takes about 112 instructions a call
// (callgrind, FK of the five chains), this about 97 with the stores; alone it is about 16 % faster
// (9.5 vs 11.4 ns, loaded host). Its real gain is that it inlines, so the FK can compute every joint's
// sin and cos ahead of the rotation updates. It agrees with std::sin / std::cos to 1.1e-16 over
// [-4, 4] and 1e-14 up to |x| = 1e5 (tests/naomo/kinematics/fast_trig_test.cpp, natively and under
// qemu's x87).
//
// Method: x = k * pi/2 + r with |r| <= pi/4 (k rounded to nearest; pi/2 split into three parts, the first
// two with 33 significant bits so that k * part is exact for |k| < 2^20, Cody and Waite's reduction),
// then polynomials of degree 13 (sin) and 14 (cos) in r, and the quadrant k mod 4 picks and signs
// them. Outside |x| <= 1e5 (and for NaN and infinities) it falls back to std::sin and std::cos, so it
// is defined for every input.
#pragma once

#include <cmath>

namespace naomo {

inline void sinCos(double x, double* s, double* c) {
  if (!(std::fabs(x) <= 1e5)) {
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  constexpr double kTwoOverPi = 0.6366197723675814;
  constexpr double kPio2Hi = 0x1.921fb544p+0;  // pi/2 = hi + mid + lo
  constexpr double kPio2Mid = 0x1.0b4611a6p-34;
  constexpr double kPio2Lo = 0x1.3198a2e037073p-69;
  const double kd = x * kTwoOverPi;
  const int k = static_cast<int>(kd + std::copysign(0.5, kd));
  const double kf = k;
  const double r = ((x - kf * kPio2Hi) - kf * kPio2Mid) - kf * kPio2Lo;
  const double z = r * r;
  // sin r = r + r^3 P(r^2), cos r = 1 - r^2/2 + r^4 Q(r^2): P and Q of degree 5 interpolate
  // (sin r - r) / r^3 and (cos r - 1 + r^2/2) / r^4 at the six Chebyshev nodes of z = r^2 in [0, (pi/4)^2]
  // (computed with mpmath at 200 bits); their own error is below 2e-17 for |r| <= pi/4.
  const double sp =
      -0.16666666666666666 +
      z * (0.008333333333330948 +
           z * (-0.00019841269836758574 +
                z * (2.755731610255244e-06 + z * (-2.5051131845003624e-08 + z * 1.5918129294866608e-10))));
  const double cp = 0.041666666666666664 +
                    z * (-0.0013888888888887398 +
                         z * (2.480158729876569e-05 + z * (-2.7557317271729793e-07 +
                                                           z * (2.08761462684032e-09 + z * -1.1382632425521717e-11))));
  const double sr = r + r * z * sp;
  const double cr = 1.0 - 0.5 * z + z * z * cp;
  // Quadrant k mod 4 (two's complement, so negative k works): 0 (s, c), 1 (c, -s), 2 (-s, -c), 3 (-c, s).
  // Picked through a two-entry array and signed by multiplying with +-1, without branches (k is random
  // across joints, and a mispredicted branch costs more than the arithmetic).
  const unsigned quadrant = static_cast<unsigned>(k);
  const double v[2] = {sr, cr};
  const unsigned swap = quadrant & 1u;
  *s = v[swap] * static_cast<double>(1 - static_cast<int>(quadrant & 2u));
  *c = v[swap ^ 1u] * static_cast<double>(1 - static_cast<int>((quadrant + 1u) & 2u));
}

}  // namespace naomo
