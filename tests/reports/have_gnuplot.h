#pragma once
// Whether the gnuplot executable runs here: tests that render figures skip or render less without.
#include <cstdlib>

namespace rb {

inline bool HaveGnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

}  // namespace rb
