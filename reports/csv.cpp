#include "retractbench/reports/csv.h"

#include <cmath>
#include <cstdio>

namespace rb {

// snprintf formats with the C locale unless a program calls setlocale, which retractbench
// never does, so these are the same bytes on every machine.
std::string FormatNumber(double value, int significant) {
  if (std::isnan(value)) return "";
  if (value == 0) value = 0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, value);
  return buf;
}

std::string FormatFixed(double value, int decimals) {
  if (std::isnan(value)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

}  // namespace rb
