#include "retractbench/common/csv.h"

#include <charconv>
#include <cmath>

#include "retractbench/common/error.h"

namespace rb {
namespace {

bool Blank(char c) { return c == ' ' || c == '\t'; }

std::string Quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

}  // namespace

std::vector<std::string> SplitCsvRecord(std::string_view line, const std::string& where) {
  std::vector<std::string> fields;
  size_t i = 0;
  const size_t n = line.size();
  for (;;) {
    const int column = static_cast<int>(fields.size()) + 1;
    auto fail = [&](const std::string& what) {
      throw Error(where + ": column " + std::to_string(column) + ": " + what);
    };
    while (i < n && Blank(line[i])) ++i;
    std::string field;
    if (i < n && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= n) fail("unterminated quoted field (expected a closing '\"' on the same line)");
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      while (i < n && Blank(line[i])) ++i;
      if (i < n && line[i] != ',') fail("expected ',' or the end of the line after a closing quote");
    } else {
      const size_t begin = i;
      while (i < n && line[i] != ',') {
        if (line[i] == '"') fail("a quote inside an unquoted field (quote the whole field and double the quote)");
        ++i;
      }
      size_t end = i;
      while (end > begin && Blank(line[end - 1])) --end;
      field.assign(line.substr(begin, end - begin));
    }
    fields.push_back(std::move(field));
    if (i >= n) return fields;
    ++i;  // the comma
  }
}

CsvReader::CsvReader(std::string text, std::string source)
    : all_(std::move(text)), source_(std::move(source)) {}

bool CsvReader::Next() {
  while (pos_ < all_.size()) {
    const size_t end = all_.find('\n', pos_);
    const size_t stop = end == std::string::npos ? all_.size() : end;
    text_.assign(all_, pos_, stop - pos_);
    pos_ = end == std::string::npos ? all_.size() : end + 1;
    ++line_;
    if (!text_.empty() && text_.back() == '\r') text_.pop_back();
    if (text_.empty()) continue;
    comment_ = text_[0] == '#';
    fields_.clear();
    if (!comment_) fields_ = SplitCsvRecord(text_, Where());
    return true;
  }
  text_.clear();
  fields_.clear();
  comment_ = false;
  return false;
}

std::string CsvReader::Where() const { return source_ + ":" + std::to_string(line_); }

std::string CsvReader::ColumnName(size_t i) const {
  if (i < names_.size()) return "column '" + names_[i] + "'";
  return "column " + std::to_string(i + 1);
}

void CsvReader::Fail(const std::string& what) const { throw Error(Where() + ": " + what); }

void CsvReader::ExpectFields(size_t n) const {
  if (fields_.size() != n) {
    Fail("expected " + std::to_string(n) + " columns, got " + std::to_string(fields_.size()));
  }
}

void CsvReader::FailColumn(size_t i, const std::string& expected) const {
  Fail(ColumnName(i) + ": expected " + expected + ", got " + Quoted(i < fields_.size() ? fields_[i] : ""));
}

double CsvReader::Number(size_t i) const {
  return ParseCsvNumber(fields_.at(i), Where() + ": " + ColumnName(i));
}

std::int64_t CsvReader::Integer(size_t i, std::int64_t lo, std::int64_t hi) const {
  return ParseCsvInteger(fields_.at(i), Where() + ": " + ColumnName(i), lo, hi);
}

double ParseCsvNumber(std::string_view field, const std::string& what) {
  std::string_view s = field;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    throw Error(what + ": expected a finite number, got " + Quoted(field));
  }
  return v;
}

std::int64_t ParseCsvInteger(std::string_view field, const std::string& what, std::int64_t lo,
                             std::int64_t hi) {
  std::string_view s = field;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || v < lo || v > hi) {
    throw Error(what + ": expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "], got " + Quoted(field));
  }
  return v;
}

std::string CsvField(const std::string& field) {
  const bool plain = field.find_first_of(",\"\n\r") == std::string::npos &&
                     (field.empty() || (!Blank(field.front()) && !Blank(field.back()) && field[0] != '#'));
  if (plain) return field;
  std::string out = "\"";
  for (char c : field) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string out;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    out += CsvField(fields[i]);
  }
  return out + "\n";
}

}  // namespace rb
