#pragma once
// The one rule for names read from files (backends, algorithms, suites, jobs, variants): they
// become parts of file names (evaluation-BACKEND.json, exposure_heatmap-BACKEND.svg) and of
// figure scripts, so a name is 1 to 64 characters of [a-z0-9_-], starting with a letter or
// digit. Nothing else -- no '/', '.', quotes, spaces or control characters -- can reach a path
// or a script through a name.
#include <string>
#include <string_view>

namespace rb {

inline constexpr size_t kMaxNameLength = 64;

bool IsValidName(std::string_view name);
// Returns `name`, or throws rb::Error "WHERE: expected a name of ... got \"...\"" (the bad
// value shown with control characters escaped).
const std::string& CheckName(const std::string& name, const std::string& where);
// `text` for a message: at most 80 characters, control and non-ASCII bytes as \xNN.
std::string ShownText(std::string_view text);

}  // namespace rb
