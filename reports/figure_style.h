#pragma once
// What the report's figures share so an algorithm looks the same in every one: its colour and
// its label. Private to rb_reports.
#include <string>

namespace rb {

// PPO and GAIL fixed (docs/reports.md "Restyling a figure"), other names one of four colours.
std::string AlgoColour(const std::string& algo);
// The name as figures show it: upper case ("gail" -> "GAIL").
std::string AlgoLabel(const std::string& algo);

}  // namespace rb
