#pragma once
// Typed access to the run folders' JSON objects (manifests, evaluations), private to rb_reports:
// every error names the file and key and what was expected.
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "retractbench/common/error.h"

namespace rb {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j_.is_object()) throw Error(where_ + ": expected a JSON object");
  }
  const nlohmann::json& Get(const std::string& key) const {
    auto it = j_.find(key);
    if (it == j_.end()) throw Error(where_ + ": missing key '" + key + "'");
    return *it;
  }
  std::string String(const std::string& key) const {
    const nlohmann::json& v = Get(key);
    if (!v.is_string()) throw Error(where_ + ": key '" + key + "': expected a string");
    return v.get<std::string>();
  }
  std::int64_t Integer(const std::string& key, std::int64_t lo) const {
    const nlohmann::json& v = Get(key);
    const bool too_big = v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX);
    if (!v.is_number_integer() || too_big || v.get<std::int64_t>() < lo) {
      throw Error(where_ + ": key '" + key + "': expected an integer >= " + std::to_string(lo));
    }
    return v.get<std::int64_t>();
  }
  double Number(const std::string& key) const {
    const nlohmann::json& v = Get(key);
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      throw Error(where_ + ": key '" + key + "': expected a finite number");
    }
    return v.get<double>();
  }
  bool Boolean(const std::string& key) const {
    const nlohmann::json& v = Get(key);
    if (!v.is_boolean()) throw Error(where_ + ": key '" + key + "': expected true or false");
    return v.get<bool>();
  }
  const std::string& where() const { return where_; }

 private:
  const nlohmann::json& j_;
  std::string where_;
};

}  // namespace rb
