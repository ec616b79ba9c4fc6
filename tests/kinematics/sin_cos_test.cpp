// kinematics::sinCos against long-double sin/cos: accuracy, signs, the special inputs, and the
// same bits whatever the batch size or an angle's position in it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "multiarm/kinematics/sin_cos.hpp"

namespace {

using multiarm::kinematics::sinCos;

/// Distance in units in the last place between two doubles of any sign.
std::int64_t ulps(double a, double b) {
  auto key = [](double v) {
    std::int64_t i;
    std::memcpy(&i, &v, sizeof i);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = key(a) - key(b);
  return d < 0 ? -d : d;
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// Angles as joints see them (within a few turns), near multiples of pi/2, tiny ones, and up
/// to the fast path's limit.
std::vector<double> angles(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> out;
  for (int k = 0; k < n; ++k) {
    switch (k % 4) {
      case 0:
        out.push_back(10.0 * unit(rng));
        break;
      case 1:
        out.push_back(std::nextafter(std::round(40.0 * unit(rng)) * M_PI / 2, unit(rng) > 0 ? 1e9 : -1e9));
        break;
      case 2:
        out.push_back(std::ldexp(unit(rng), -static_cast<int>(rng() % 80)));
        break;
      default:
        out.push_back(7.9e5 * unit(rng));
    }
  }
  return out;
}

TEST(SinCos, WithinTwoUlpOfTheExactValues) {
  const std::vector<double> x = angles(200000, 7);
  std::vector<double> s(x.size()), c(x.size());
  sinCos(x.data(), static_cast<int>(x.size()), s.data(), c.data());
  std::int64_t worst_s = 0, worst_c = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const long double xl = x[k];
    worst_s = std::max(worst_s, ulps(s[k], static_cast<double>(std::sin(xl))));
    worst_c = std::max(worst_c, ulps(c[k], static_cast<double>(std::cos(xl))));
  }
  EXPECT_LE(worst_s, 2);
  EXPECT_LE(worst_c, 2);
}

TEST(SinCos, SameBitsForAnyBatchSizeAndPositionAndOddEvenSymmetry) {
  const std::vector<double> x = angles(4000, 11);
  std::vector<double> s(x.size()), c(x.size());
  sinCos(x.data(), static_cast<int>(x.size()), s.data(), c.data());
  for (int n : {1, 2, 3, 5, 6, 7, 9, 13}) {
    for (std::size_t start = 0; start + n <= x.size(); start += 97) {
      double sb[16], cb[16];
      sinCos(x.data() + start, n, sb, cb);
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(bits(sb[i]), bits(s[start + i])) << "n " << n << " x " << x[start + i];
        ASSERT_EQ(bits(cb[i]), bits(c[start + i])) << "n " << n << " x " << x[start + i];
      }
    }
  }
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double m = -x[k];
    double sm, cm;
    sinCos(&m, 1, &sm, &cm);
    ASSERT_EQ(bits(sm), bits(-s[k])) << x[k];
    ASSERT_EQ(bits(cm), bits(c[k])) << x[k];
  }
}

TEST(SinCos, SpecialInputs) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> x = {0.0,  -0.0,  1e-300, -1e-310, 1e6,
                                 -3e9, 1e300, inf,    -inf,    std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> s(x.size()), c(x.size());
  sinCos(x.data(), static_cast<int>(x.size()), s.data(), c.data());
  EXPECT_EQ(bits(s[0]), bits(0.0));
  EXPECT_EQ(bits(s[1]), bits(-0.0));
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(c[1], 1.0);
  EXPECT_EQ(s[2], 1e-300);
  EXPECT_EQ(s[3], -1e-310);
  for (std::size_t k = 4; k < 7; ++k) {  // beyond the fast path: libm's values
    EXPECT_EQ(s[k], std::sin(x[k])) << x[k];
    EXPECT_EQ(c[k], std::cos(x[k])) << x[k];
  }
  for (std::size_t k = 7; k < x.size(); ++k) {
    EXPECT_TRUE(std::isnan(s[k])) << x[k];
    EXPECT_TRUE(std::isnan(c[k])) << x[k];
  }
  // Exact quadrant signs at the multiples of pi/2 of joint ranges.
  for (int q = -8; q <= 8; ++q) {
    const double a = q * M_PI / 2;
    double sa, ca;
    sinCos(&a, 1, &sa, &ca);
    EXPECT_LE(ulps(sa, static_cast<double>(std::sin(static_cast<long double>(a)))), 2) << q;
    EXPECT_LE(ulps(ca, static_cast<double>(std::cos(static_cast<long double>(a)))), 2) << q;
  }
}

}  // namespace
