#pragma once
// Numbers printed the same way on every platform (the report must be byte-identical across
// reruns); reading and quoting CSV is common/csv.h.
#include <string>

#include "retractbench/common/csv.h"

namespace rb {

// %.*g in the C locale; NaN prints as "" (an empty cell reads as missing in every tool, and
// gnuplot skips it).
std::string FormatNumber(double value, int significant = 6);
// Fixed decimals, e.g. FormatFixed(0.3349, 2) == "0.33"; NaN prints as "".
std::string FormatFixed(double value, int decimals);

}  // namespace rb
