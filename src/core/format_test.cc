#include "core/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace qpole {
namespace {

TEST(FormatNumberTest, RoundTripsAndIsShortest) {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, 5e-324, -2.5, 123456789.0, 0.0,
                   std::numeric_limits<double>::max()}) {
    const std::string s = FormatNumber(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(195.0), "195");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace qpole
