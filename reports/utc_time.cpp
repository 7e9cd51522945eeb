// ParseUtcTime (runs.h): the manifests' start_time and end_time.
#include <cstdio>
#include <ctime>

#include "retractbench/common/error.h"
#include "retractbench/reports/runs.h"

namespace rb {

double ParseUtcTime(const std::string& text, const std::string& where) {
  std::tm tm{};
  char z = 0;
  int n = std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &tm.tm_year, &tm.tm_mon,
                      &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &z);
  if (n != 7 || z != 'Z') {
    throw Error(where + ": expected a UTC time like 2026-01-31T12:00:00Z, got \"" + text + "\"");
  }
  // timegm would normalise 2026-02-30 to March 2nd: every field is checked by a round trip.
  const std::tm given = tm;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const std::time_t t = timegm(&tm);
  std::tm back{};
  gmtime_r(&t, &back);
  if (given.tm_year < 1970 || given.tm_year > 9999 || back.tm_year + 1900 != given.tm_year ||
      back.tm_mon + 1 != given.tm_mon || back.tm_mday != given.tm_mday || back.tm_hour != given.tm_hour ||
      back.tm_min != given.tm_min || back.tm_sec != given.tm_sec || given.tm_sec > 59) {
    throw Error(where + ": \"" + text + "\" is not a valid date and time (expected 1970..9999, "
                "months 01-12, days of the month, hours 00-23, minutes and seconds 00-59)");
  }
  return static_cast<double>(t);
}

}  // namespace rb
