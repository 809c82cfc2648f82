#include "core/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {

// What aggregate writes, ReadCsvColumns reads back: exact numbers, and NaN
// as an empty cell.
TEST(CsvTest, CsvNumberReadsBackExactlyAndNanAsEmpty) {
  EXPECT_EQ(CsvNumber(std::nan("")), "");
  EXPECT_EQ(CsvNumber(0.1), "0.1");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::infinity()), "inf");
  const double third = 1.0 / 3.0;
  const auto c = ReadCsvColumns("a,b\n" + CsvNumber(third) + "," + CsvNumber(std::nan("")) + "\n",
                                {"a", "b"}, "t.csv");
  EXPECT_EQ(c[0][0], third);
  EXPECT_TRUE(std::isnan(c[1][0]));
}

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

TEST(CsvTest, TableKeepsTextCellsAndTheirLines) {
  const CsvTable t = ReadCsvTable("point, seed ,x\r\n\nppo,0,1.5\r\n  \ndqn,1\n", "t.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"point", "seed", "x"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 3u);
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"ppo", "0", "1.5"}));
  EXPECT_EQ(t.rows[1].line, 5u);
  EXPECT_EQ(t.rows[1].cells, (std::vector<std::string>{"dqn", "1"}));
  EXPECT_TRUE(ReadCsvTable("a,b", "t.csv").rows.empty());
  EXPECT_EQ(ErrorOf([] { ReadCsvTable("\n \r\n", "t.csv"); }),
            "t.csv: no header row (the file is empty)");
}

}  // namespace
}  // namespace qpole
