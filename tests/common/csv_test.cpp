#include "retractbench/common/csv.h"

#include <gtest/gtest.h>

#include <functional>

#include "retractbench/common/error.h"

namespace rb {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, SplitsTrimsAndUnquotes) {
  EXPECT_EQ(SplitCsvRecord("a, b ,c", "x"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(SplitCsvRecord(",,", "x"), (std::vector<std::string>{"", "", ""}));
  EXPECT_EQ(SplitCsvRecord("\"a, b\",\"say \"\"hi\"\"\", \" x \"", "x"),
            (std::vector<std::string>{"a, b", "say \"hi\"", " x "}));
  EXPECT_EQ(SplitCsvRecord("", "x"), (std::vector<std::string>{""}));
}

TEST(Csv, QuotingErrorsNameLineAndColumn) {
  EXPECT_EQ(ErrorOf([] { SplitCsvRecord("a,\"b", "f.csv:3"); }),
            "f.csv:3: column 2: unterminated quoted field (expected a closing '\"' on the same line)");
  EXPECT_NE(ErrorOf([] { SplitCsvRecord("\"b\"c", "f.csv:3"); }).find("f.csv:3: column 1: expected ','"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { SplitCsvRecord("a,b\"c", "f.csv:3"); }).find("f.csv:3: column 2: a quote inside"),
            std::string::npos);
}

TEST(Csv, WriterRoundTripsThroughTheReader) {
  const std::vector<std::string> fields = {"plain", "a,b", "q\"q", " pad ", "#hash", "", "1.5"};
  const std::string line = CsvLine(fields);
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(SplitCsvRecord(line.substr(0, line.size() - 1), "x"), fields);
  EXPECT_EQ(CsvLine({"a", "b"}), "a,b\n");  // nothing quoted that need not be
}

TEST(Csv, ReaderCountsEveryLineAndSkipsBlankOnes) {
  CsvReader in("# meta: 1\r\nh1,h2\r\n\r\n1,2\n3,x\n", "f.csv");
  ASSERT_TRUE(in.Next());
  EXPECT_TRUE(in.comment());
  EXPECT_EQ(in.text(), "# meta: 1");
  EXPECT_TRUE(in.fields().empty());
  ASSERT_TRUE(in.Next());
  EXPECT_EQ(in.line(), 2);
  in.SetColumnNames(in.fields());
  ASSERT_TRUE(in.Next());
  EXPECT_EQ(in.line(), 4);
  EXPECT_EQ(in.Where(), "f.csv:4");
  EXPECT_EQ(in.Number(1), 2.0);
  EXPECT_EQ(in.Integer(0, 0, 5), 1);
  EXPECT_EQ(ErrorOf([&] { in.Integer(0, 2, 5); }), "f.csv:4: column 'h1': expected a whole number in [2, 5], got \"1\"");
  EXPECT_EQ(ErrorOf([&] { in.ExpectFields(3); }), "f.csv:4: expected 3 columns, got 2");
  ASSERT_TRUE(in.Next());
  EXPECT_EQ(ErrorOf([&] { in.Number(1); }), "f.csv:5: column 'h2': expected a finite number, got \"x\"");
  EXPECT_FALSE(in.Next());
}

TEST(Csv, NumbersAreReadInFull) {
  EXPECT_EQ(ParseCsvNumber("+1.5", "w"), 1.5);
  EXPECT_EQ(ParseCsvNumber("-2e-3", "w"), -2e-3);
  EXPECT_EQ(ParseCsvNumber("0.1", "w"), 0.1);  // correctly rounded, as strtod
  for (const char* bad : {"", "1.5x", "nan", "inf", "1e999", "+-1", "0x10"}) {
    EXPECT_EQ(ErrorOf([&] { ParseCsvNumber(bad, "w"); }), std::string("w: expected a finite number, got \"") + bad + "\"")
        << bad;
  }
  EXPECT_EQ(ParseCsvInteger("12", "w", 0, 20), 12);
  for (const char* bad : {"12.5", "1e3", "", "21", "-1"}) {
    EXPECT_NE(ErrorOf([&] { ParseCsvInteger(bad, "w", 0, 20); }), "") << bad;
  }
}

}  // namespace
}  // namespace rb
