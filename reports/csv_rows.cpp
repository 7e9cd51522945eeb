#include "csv_rows.h"

#include <algorithm>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"

namespace rb {

CsvRows ReadCsvRows(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  // Every writer ends each row with a newline: a last line without one is a cut-off write, whose
  // last number may be short ("-0.52" of "-0.5213").
  if (!text.empty() && text.back() != '\n') {
    const size_t lines = static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
    throw Error(path.string() + ":" + std::to_string(lines) +
                ": the last line does not end with a newline (a truncated file?)");
  }
  CsvReader in(text, path.string());
  if (!in.Next()) throw Error(path.string() + ":1: empty file, expected a header");
  if (in.comment()) in.Fail("expected the header, got a comment line");
  CsvRows csv;
  csv.header = in.fields();
  while (in.Next()) {
    if (in.comment()) in.Fail("expected a record, got a comment line (this file has none)");
    in.ExpectFields(csv.header.size());
    csv.rows.emplace_back(in.Where(), in.fields());
  }
  return csv;
}

}  // namespace rb
