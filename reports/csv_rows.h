#pragma once
// The run folders' CSV files with a header line (episodes.csv, updates.csv), private to
// rb_reports: read by common/csv.h's rules, every record as many fields as the header.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rb {

// Environment steps of any run: far beyond any training, far below int64 overflow.
constexpr std::int64_t kMaxSteps = 1'000'000'000'000;

// A CSV file with a header line: the header's cells and each non-empty record's cells with its
// "FILE:LINE" for messages. Every record must have as many cells as the header.
struct CsvRows {
  std::vector<std::string> header;
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;  // (where, cells)

  std::optional<size_t> Column(const std::string& name) const {
    auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<size_t>(it - header.begin());
  }
};

// Reads `path`; throws rb::Error for an empty file, a record with another field count, a comment
// line, or a last line without its newline (a cut-off write).
CsvRows ReadCsvRows(const std::filesystem::path& path);

}  // namespace rb
