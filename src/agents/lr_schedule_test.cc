#include "agents/lr_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qpole {
namespace {

LrSchedule Of(LrScheduleKind kind) {
  LrSchedule s;
  s.kind = kind;
  s.start = 1e-3;
  s.end = 1e-4;
  s.span = 1000;
  return s;
}

TEST(LrSchedule, ConstantIsTheStartBitForBit) {
  LrSchedule s = Of(LrScheduleKind::kConstant);
  s.span = 0;  // a constant rate needs no budget
  for (int64_t t : {0, 1, 500, 1000, 5000}) EXPECT_EQ(s.At(t), 1e-3) << t;
}

TEST(LrSchedule, LinearAtStartMiddleEndAndBeyond) {
  const LrSchedule s = Of(LrScheduleKind::kLinear);
  EXPECT_EQ(s.At(0), 1e-3);  // lr0 + (lrf - lr0) * 0, exactly
  EXPECT_DOUBLE_EQ(s.At(500), 5.5e-4);
  EXPECT_DOUBLE_EQ(s.At(250), 7.75e-4);
  EXPECT_DOUBLE_EQ(s.At(999), 1e-4 + 9e-7);
  EXPECT_EQ(s.At(1000), 1e-4);  // the floor itself, kept past the budget
  EXPECT_EQ(s.At(1001), 1e-4);
  EXPECT_EQ(s.At(50000), 1e-4);
}

TEST(LrSchedule, CosineAtStartMiddleEndAndBeyond) {
  const LrSchedule s = Of(LrScheduleKind::kCosine);
  EXPECT_DOUBLE_EQ(s.At(0), 1e-3);
  EXPECT_DOUBLE_EQ(s.At(500), 5.5e-4);  // cos(pi/2) = 0: the midpoint of the rates
  // At a quarter: lrf + (lr0 - lrf) * (1 + cos(pi/4)) / 2, above the linear one.
  EXPECT_DOUBLE_EQ(s.At(250), 1e-4 + 9e-4 * 0.5 * (1 + std::sqrt(0.5)));
  EXPECT_GT(s.At(250), Of(LrScheduleKind::kLinear).At(250));
  EXPECT_EQ(s.At(1000), 1e-4);  // the floor itself
  EXPECT_EQ(s.At(1001), 1e-4);
  EXPECT_EQ(s.At(50000), 1e-4);
  // Decreasing throughout.
  for (int64_t t = 1; t <= 1000; ++t) EXPECT_LE(s.At(t), s.At(t - 1)) << t;
}

}  // namespace
}  // namespace qpole
