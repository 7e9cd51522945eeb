#include "retractbench/common/json_file.h"

#include <set>
#include <vector>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/names.h"

namespace rb {

nlohmann::json ParseJsonStrict(const std::string& text, const std::string& source) {
  using nlohmann::json;
  // One set of keys per open object; arrays push an unused set so depths line up.
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
            duplicate.empty()) {
          duplicate = parsed.get<std::string>();
        }
        break;
      default:
        break;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text, check);
  } catch (const json::parse_error& e) {
    throw Error(source + ": malformed JSON (byte " + std::to_string(e.byte) + "): " + e.what());
  }
  if (!duplicate.empty()) {
    throw Error(source + ": key '" + ShownText(duplicate) +
                "' appears twice in one object (expected each key once)");
  }
  return j;
}

nlohmann::json LoadJsonFile(const std::filesystem::path& path) {
  return ParseJsonStrict(ReadFile(path), path.string());
}

}  // namespace rb
