#pragma once
// Strict JSON reading: a syntax error names the file and byte, and a key given twice in one
// object is refused (nlohmann::json would silently keep the last one, so a hand-edited or
// crafted file could carry two different values for the same key).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace rb {

// Parses `text`; `source` names it in messages (a file name or "<string>").
nlohmann::json ParseJsonStrict(const std::string& text, const std::string& source);
// Reads and parses a file (a missing file, a directory or an unreadable one throws rb::Error).
nlohmann::json LoadJsonFile(const std::filesystem::path& path);

}  // namespace rb
