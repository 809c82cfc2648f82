#include "core/csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {

TEST(CsvTest, ReadsNamedColumnsInTheOrderAsked) {
  const auto c = ReadCsvColumns("a,b,c\n1,2,3\n\n4,5.5,6\n", {"c", "a"}, "t.csv");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0], (std::vector<double>{3, 6}));
  EXPECT_EQ(c[1], (std::vector<double>{1, 4}));
}

TEST(CsvTest, BadOrMissingCellsAreNanOrAnErrorNamingRowAndColumn) {
  const std::string text = "x,y\n1,\n2\n3,abc\n4,1e400x\n";
  const auto c = ReadCsvColumns(text, {"y"}, "t.csv");
  ASSERT_EQ(c[0].size(), 4u);
  for (double v : c[0]) EXPECT_TRUE(std::isnan(v));
  const std::string msg = ErrorOf([&] {
    ReadCsvColumns(text, {"x", "y"}, "t.csv", CsvCells::kStrict);
  });
  EXPECT_FALSE(msg.empty());
  EXPECT_EQ(msg, "t.csv: row 1, column 'y': not a number");
}

TEST(CsvTest, NoHeaderOrMissingColumnIsAnError) {
  EXPECT_THROW(ReadCsvColumns("", {"a"}, "t.csv"), Error);
  EXPECT_THROW(ReadCsvColumns("a,b", {"a"}, "t.csv"), Error);
  const std::string msg = ErrorOf([] { ReadCsvColumns("a,b\n1,2\n", {"c"}, "t.csv"); });
  EXPECT_FALSE(msg.empty());
  EXPECT_EQ(msg, "t.csv: no 'c' column");
  EXPECT_TRUE(ReadCsvColumns("a\n", {"a"}, "t.csv")[0].empty());
}

}  // namespace
}  // namespace qpole
