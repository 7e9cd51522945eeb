#include "retractbench/reports/tables.h"

#include <gtest/gtest.h>

#include "retractbench/common/error.h"

namespace rb {
namespace {

Table Sample() {
  Table t;
  t.name = "sample";
  t.caption = "A table";
  t.notes = "Notes with 95% & an_underscore.";
  t.columns = {"Backend", "ATE", "Cell, with comma"};
  t.rows = {{"xpbd", "0.330", "0.33 [0.30, 0.36]"}, {"sim \"body\"", "", "x|y"}};
  return t;
}

TEST(Tables, CsvRoundTrips) {
  const Table t = Sample();
  const Table back = ParseCsv(ToCsv(t), "sample.csv");
  EXPECT_EQ(back.columns, t.columns);
  EXPECT_EQ(back.rows, t.rows);
}

TEST(Tables, MarkdownAndLatexEscape) {
  const Table t = Sample();
  const std::string md = ToMarkdown(t);
  EXPECT_NE(md.find("| Backend | ATE | Cell, with comma |"), std::string::npos);
  EXPECT_NE(md.find("x\\|y"), std::string::npos);
  const std::string tex = ToLatex(t);
  EXPECT_NE(tex.find("\\toprule"), std::string::npos);
  EXPECT_NE(tex.find("95\\% \\& an\\_underscore"), std::string::npos);
  EXPECT_NE(ToHtml(t).find("sim &quot;body&quot;"), std::string::npos);
}

TEST(Tables, RaggedInputIsRefusedWithTheLine) {
  try {
    ParseCsv("a,b\n1,2\n3\n", "t.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:3"), std::string::npos) << e.what();
  }
  Table t = Sample();
  t.rows[0].pop_back();
  EXPECT_THROW(ToCsv(t), Error);
}

}  // namespace
}  // namespace rb
