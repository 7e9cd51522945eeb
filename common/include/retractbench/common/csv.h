#pragma once
// The one CSV reader and writer of retractbench: every CSV file the project reads (phantom
// measurements, demonstrations, dVRK recordings, run folders, report tables, training progress)
// goes through it, so all of them follow one rule set:
//   - Records are lines ending in '\n'; a '\r' before it is dropped (CRLF files). Blank lines
//     are skipped. Line numbers count every line from 1, blank ones included.
//   - A line whose first character is '#' is a comment: it is not split, and the format's reader
//     decides what it means (metadata, or an error for formats without comments).
//   - Fields are separated by ','. Blanks (spaces, tabs) around a field are dropped.
//   - A field may be quoted (RFC 4180): "a, b" holds a comma, "say ""hi""" a quote, " x " keeps its
//     blanks. A quoted field does not span lines. An unterminated quote, text after a closing
//     quote, or a quote inside an unquoted field is an error.
//   - Numbers are read locale-free (std::from_chars) in full: "1.5x", "", "nan" and "inf" are
//     refused; a leading '+' is allowed.
// Every error is an rb::Error naming SOURCE:LINE, the column (by name where the format has one)
// and what was expected, e.g.
//   data/phantom/p.csv:12: column 'marker_x_mm': expected a finite number, got "abc"
// The writer (CsvField, CsvLine) quotes exactly the fields the reader would otherwise change.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rb {

// Splits one record by the rules above; `where` ("SOURCE:LINE") prefixes any error.
std::vector<std::string> SplitCsvRecord(std::string_view line, const std::string& where);

// Reads CSV text line by line: Next() moves to the next non-blank line, comment() tells whether
// it is a comment, fields() holds a record's fields. The typed getters name the column in errors.
class CsvReader {
 public:
  // `source` names the text in messages (normally the file's path).
  CsvReader(std::string text, std::string source);

  // Moves to the next non-blank line; false at the end of the text. Splits records (a quoting
  // error throws here).
  bool Next();

  int line() const { return line_; }               // 1-based number of the current line
  bool comment() const { return comment_; }        // the line starts with '#'
  const std::string& text() const { return text_; }  // the line without its end of line
  const std::vector<std::string>& fields() const { return fields_; }  // empty for a comment
  const std::string& source() const { return source_; }
  std::string Where() const;  // "SOURCE:LINE"

  // Names the columns for messages (normally the header's fields); until then a column is named
  // by its 1-based position.
  void SetColumnNames(std::vector<std::string> names) { names_ = std::move(names); }
  std::string ColumnName(size_t i) const;

  // Throws "SOURCE:LINE: WHAT".
  [[noreturn]] void Fail(const std::string& what) const;
  // Throws unless the record has exactly n fields: "SOURCE:LINE: expected N columns, got M".
  void ExpectFields(size_t n) const;
  // Throws "SOURCE:LINE: column 'NAME': expected EXPECTED, got "FIELD"".
  [[noreturn]] void FailColumn(size_t i, const std::string& expected) const;

  // Field i as a finite number, or as a whole number in [lo, hi] (digits with an optional sign:
  // "12.5" and "1e3" are refused).
  double Number(size_t i) const;
  std::int64_t Integer(size_t i, std::int64_t lo, std::int64_t hi) const;

 private:
  std::string all_;
  std::string source_;
  size_t pos_ = 0;
  int line_ = 0;
  bool comment_ = false;
  std::string text_;
  std::vector<std::string> fields_;
  std::vector<std::string> names_;
};

// A field parsed as a finite number / whole number in [lo, hi]; `what` ("SOURCE:LINE: column 'x'")
// prefixes the error. For text that does not come from a CsvReader (options, single cells).
double ParseCsvNumber(std::string_view field, const std::string& what);
std::int64_t ParseCsvInteger(std::string_view field, const std::string& what, std::int64_t lo,
                             std::int64_t hi);

// Quotes a field if the reader would not give it back as it is: it holds a comma, a quote, an
// end of line, blanks at either end, or starts with '#'.
std::string CsvField(const std::string& field);
// The fields as one record, quoted where needed, with its '\n'.
std::string CsvLine(const std::vector<std::string>& fields);

}  // namespace rb
