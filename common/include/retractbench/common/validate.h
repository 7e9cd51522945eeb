#pragma once
// The one convention for options structs (Ceres' Solver::Options::IsValid): every plain config
// struct has `bool IsValid(std::string* why) const`, true if every field is usable, else false
// with *why = "FIELD: expected ..., got ...". Every consumer (constructor or entry function)
// calls CheckValid, so options built in code get the same checks as options read from a file.
// The readers of YAML files keep their own per-key checks (file, line and key in the message)
// and call IsValid after, for the checks across fields.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>

#include "retractbench/common/error.h"

namespace rb {

// Throws rb::Error "WHAT: FIELD: expected ..., got ..." if `options` is not valid.
template <class Options>
const Options& CheckValid(const Options& options, const std::string& what) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(what + ": " + why);
  return options;
}

// The checks IsValid bodies are made of: each returns true if the value is fine, else sets
// *why (naming `field`) and returns false, so a body is one chain of `&&`.
namespace valid {

template <class T>
std::string Shown(T v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// lo <= v <= hi (and finite, for floating point).
template <class T>
bool InRange(std::string* why, const std::string& field, T v, T lo, T hi) {
  bool ok = lo <= v && v <= hi;
  if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(v);
  if (!ok) *why = field + ": expected a value in [" + Shown(lo) + ", " + Shown(hi) + "], got " + Shown(v);
  return ok;
}

// lo < v <= hi (and finite): for sizes and step lengths that must be positive.
inline bool Positive(std::string* why, const std::string& field, double v, double hi = 1e300) {
  const bool ok = std::isfinite(v) && v > 0 && v <= hi;
  if (!ok) *why = field + ": expected a number > 0" + (hi < 1e300 ? " and <= " + Shown(hi) : "") + ", got " + Shown(v);
  return ok;
}

// Any condition, with the expectation stated by the caller.
inline bool That(std::string* why, bool ok, const std::string& field, const std::string& expected) {
  if (!ok) *why = field + ": expected " + expected;
  return ok;
}

}  // namespace valid
}  // namespace rb
