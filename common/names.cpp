#include "retractbench/common/names.h"

#include <cstdio>

#include "retractbench/common/error.h"

namespace rb {

bool IsValidName(std::string_view name) {
  if (name.empty() || name.size() > kMaxNameLength) return false;
  auto lower_or_digit = [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); };
  if (!lower_or_digit(name[0])) return false;
  for (char c : name) {
    if (!lower_or_digit(c) && c != '_' && c != '-') return false;
  }
  return true;
}

std::string ShownText(std::string_view text) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < 80; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c >= 0x7f || c == '\\') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > 80) out += "...";
  return out;
}

const std::string& CheckName(const std::string& name, const std::string& where) {
  if (!IsValidName(name)) {
    throw Error(where + ": expected a name of 1-" + std::to_string(kMaxNameLength) +
                " characters a-z, 0-9, '_' or '-' (starting with a letter or digit), got \"" +
                ShownText(name) + "\"");
  }
  return name;
}

}  // namespace rb
