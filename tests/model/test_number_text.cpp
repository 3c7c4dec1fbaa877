// parse_double (model/number_text.hpp) against libstdc++'s std::from_chars for double, which
// it stands in for where the standard library lacks it (the WebAssembly build, web/).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "afsim/model/number_text.hpp"

namespace afsim {
namespace {

struct Both {
  std::from_chars_result mine, std;
  double mine_value = -12345, std_value = -12345;
};

Both parse_both(const std::string& s) {
  Both b;
  b.mine = parse_double(s.data(), s.data() + s.size(), b.mine_value);
  b.std = std::from_chars(s.data(), s.data() + s.size(), b.std_value);
  return b;
}

void expect_same(const std::string& s) {
  const Both b = parse_both(s);
  EXPECT_EQ(b.mine.ec, b.std.ec) << "'" << s << "'";
  EXPECT_EQ(b.mine.ptr - s.data(), b.std.ptr - s.data()) << "'" << s << "'";
  if (b.std.ec == std::errc{}) {
    if (std::isnan(b.std_value)) {
      EXPECT_TRUE(std::isnan(b.mine_value)) << "'" << s << "'";
      EXPECT_EQ(std::signbit(b.mine_value), std::signbit(b.std_value)) << "'" << s << "'";
    } else {
      EXPECT_EQ(b.mine_value, b.std_value) << "'" << s << "'";  // bit-for-bit, also -0
      EXPECT_EQ(std::signbit(b.mine_value), std::signbit(b.std_value)) << "'" << s << "'";
    }
  }
}

TEST(NumberText, AgreesWithFromCharsOnTheFormsOfTheInputs) {
  for (const char* s : {"0",
                        "-0",
                        "1",
                        "0.8",
                        "-0.5",
                        ".5",
                        "5.",
                        "-.5",
                        "1e3",
                        "1E-3",
                        "2.5e+2",
                        "1e",
                        "1e+",
                        "1e-x",
                        "1.2.3",
                        "12abc",
                        "0x10",
                        "+1",
                        " 1",
                        "1 ",
                        "",
                        "-",
                        ".",
                        "-.",
                        "e5",
                        "inf",
                        "-inf",
                        "Infinity",
                        "INF",
                        "infin",
                        "nan",
                        "-nan",
                        "NaN",
                        "nan(123abc_)",
                        "nan(",
                        "nan()",
                        "nan(1",
                        "1e400",
                        "-1e400",
                        "1e-400",
                        "4.9e-324",
                        "2.2250738585072014e-308",
                        "1.7976931348623157e308",
                        "1.7976931348623159e308",
                        "0e999999",
                        "0.000",
                        "00012",
                        "123456789012345678901234567890",
                        "0.1000000000000000055511151231257827",
                        "1,5",
                        "1;2",
                        "812.5\r",
                        "75bpm"})
    expect_same(s);
}

TEST(NumberText, AgreesBitForBitOnRandomDoublesInEveryNotation) {
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<std::uint64_t> bits;
  char buf[64];
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t u = bits(rng);
    double v;
    static_assert(sizeof v == sizeof u);
    std::memcpy(&v, &u, sizeof v);
    if (!std::isfinite(v)) continue;
    for (const char* fmt : {"%.17g", "%.6g", "%.3f", "%.12e"}) {
      std::snprintf(buf, sizeof buf, fmt, v);
      expect_same(buf);
    }
  }
  std::uniform_real_distribution<double> rr(0.25, 2.0);
  for (int i = 0; i < 2000; ++i) {
    std::snprintf(buf, sizeof buf, "%.4f", rr(rng));
    expect_same(buf);
  }
}

std::string std_to_chars(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

TEST(NumberText, FormatsAsToCharsOnTheValuesOfTheInputs) {
  for (double v : {0.0,
                   -0.0,
                   1.0,
                   -1.0,
                   2.42,
                   0.07,
                   1e-4,
                   1e-5,
                   0.0001234,
                   123456.0,
                   1234567.0,
                   1e15,
                   1e16,
                   1e17,
                   1e20,
                   1e21,
                   1e22,
                   1e23,
                   20150301.0,
                   0.1,
                   0.2,
                   0.3,
                   1.0 / 3,
                   5e-324,
                   2.2250738585072014e-308,
                   1.7976931348623157e308,
                   100.0,
                   1000.0,
                   0.000062,
                   0.0017,
                   9.5,
                   1e100,
                   std::ldexp(1.0, 60),
                   std::ldexp(1.0, -60)})
    EXPECT_EQ(format_double_shortest(v), std_to_chars(v)) << v;
  EXPECT_EQ(format_double_shortest(HUGE_VAL), "inf");
  EXPECT_EQ(format_double_shortest(-HUGE_VAL), "-inf");
  EXPECT_EQ(format_double_shortest(std::nan("")), "nan");
}

TEST(NumberText, FormatsAsToCharsOnRandomDoubles) {
  std::mt19937_64 rng(2115);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t u = bits(rng);
    double v;
    std::memcpy(&v, &u, sizeof v);
    if (!std::isfinite(v)) continue;
    ASSERT_EQ(format_double_shortest(v), std_to_chars(v)) << std::hexfloat << v;
    // Values of the size of parameters, with few digits (0.07, 2.42) and many.
    const double w = std::round(unit(rng) * 1000) / 100;
    ASSERT_EQ(format_double_shortest(w), std_to_chars(w)) << w;
    const double x = unit(rng) * std::pow(10.0, static_cast<int>(unit(rng) * 20) - 10);
    ASSERT_EQ(format_double_shortest(x), std_to_chars(x)) << x;
    checked += 3;
  }
  EXPECT_GT(checked, 50000);
}

}  // namespace
}  // namespace afsim
