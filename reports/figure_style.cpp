#include "figure_style.h"

#include <cctype>

namespace rb {

std::string AlgoColour(const std::string& algo) {
  if (algo == "ppo") return "#1f77b4";
  if (algo == "gail") return "#d95f02";
  // Not std::hash: its values differ between standard libraries, the report must not.
  static const char* kOthers[] = {"#1b9e77", "#7570b3", "#e7298a", "#66a61e"};
  unsigned sum = 0;
  for (unsigned char c : algo) sum += c;
  return kOthers[sum % 4];
}

std::string AlgoLabel(const std::string& algo) {
  std::string out = algo;
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace rb
