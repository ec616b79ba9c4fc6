#pragma once
/// @file
/// sin and cos of several angles at once, for forward kinematics' revolute joints.

namespace multiarm::kinematics {

/// s[k] = sin(x[k]), c[k] = cos(x[k]) for k < n, within 2 ulp of the exact values (fdlibm's
/// kernels after a four-part Cody-Waite reduction by pi/2; |x| above 8e5 and non-finite x go
/// to std::sin/std::cos). One pass over all angles that the compiler vectorises: several
/// robots' wrists cost about one libm call. Only IEEE double adds and multiplies (no fused
/// multiply-add on the x86-64 baseline), so for |x| <= 8e5 the bits are the same on every machine
/// (above, they are libm's) and for any n or position in the array; sin(-x) == -sin(x) and
/// cos(-x) == cos(x) bit for bit.
void sinCos(const double* x, int n, double* s, double* c) noexcept;

}  // namespace multiarm::kinematics
