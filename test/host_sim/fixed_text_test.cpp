// fixedText (host_sim/sim/fixed_text.hpp) against std::snprintf's "%.Nf": log.csv's bytes.
#include "host_sim/sim/fixed_text.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace gcmsc::sim {
namespace {

std::string viaPrintf(double v, int prec) {
  char b[400];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

std::string viaFixedText(double v, int prec) {
  char b[400];
  return std::string(b, fixedText(b, b + sizeof b, v, prec));
}

TEST(FixedText, SpecialValuesAsPrintf) {
  const double inf = std::numeric_limits<double>::infinity();
  const double cases[] = {0.0,
                          -0.0,
                          0.00005,
                          -0.00005,
                          0.00015,
                          0.00025,
                          0.5,
                          1.5,
                          2.5,
                          -2.5,
                          1e-300,
                          -1e-300,
                          5e-324,
                          1e20,
                          1e9,
                          -1e9,
                          9007199254740991.0,
                          9007199254740992.0,
                          4503599627370495.5,
                          1.7976931348623157e308,
                          inf,
                          -inf,
                          std::nan(""),
                          -std::nan("")};
  for (int prec = 0; prec <= 9; ++prec) {
    for (double v : cases) EXPECT_EQ(viaFixedText(v, prec), viaPrintf(v, prec)) << v << " " << prec;
  }
}

TEST(FixedText, RandomValuesAndTiesAsPrintf) {
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> exp10(-15, 17);
  std::uniform_int_distribution<std::uint64_t> bits;
  int differ = 0;
  for (int i = 0; i < 100000; ++i) {
    const int prec = i % 10;
    double any;
    const std::uint64_t b = bits(g);
    std::memcpy(&any, &b, sizeof any);
    const double values[] = {
        u(g) * std::pow(10.0, exp10(g)),
        (std::floor(u(g) * 1e7) + 0.5) / std::pow(10.0, prec),  // decimal ties (inexact)
        std::ldexp(std::floor(u(g) * 1e6), -(i % 40)),          // exact binary ties
        any};
    for (double v : values) {
      if (viaFixedText(v, prec) != viaPrintf(v, prec)) {
        ++differ;
        ADD_FAILURE() << v << " at " << prec << ": " << viaFixedText(v, prec) << " vs "
                      << viaPrintf(v, prec);
      }
      if (differ > 5) return;
    }
  }
}

}  // namespace
}  // namespace gcmsc::sim
