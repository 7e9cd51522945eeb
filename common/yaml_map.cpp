#include "retractbench/common/yaml_map.h"

#include <cmath>
#include <map>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/names.h"

namespace rb {
namespace {

std::string Line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? std::to_string(m.line + 1) : "?";
}

std::string Shown(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "\"" + n.Scalar() + "\"";
  if (n.IsSequence()) return "a list";
  return "a mapping";
}

std::string FormatNumber(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}

// yaml-cpp keeps every entry of a mapping and node[key] answers the first, so a key given twice
// would silently drop the second value; refused here for every mapping of the document.
// `budget` bounds the nodes visited: aliases can make a small file a huge tree.
void RejectDuplicateKeys(const YAML::Node& n, const std::string& source, int depth, long& budget) {
  if (depth > 64 || --budget < 0) {
    throw Error(source + ":" + Line(n) + ": nested too deeply or too large (expected at most 64 "
                "levels and 100000 nodes)");
  }
  if (n.IsMap()) {
    std::map<std::string, std::string> seen;  // key -> its line
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (!kv.first.IsScalar()) {
        throw Error(source + ":" + Line(kv.first) + ": expected a plain key, got " + Shown(kv.first));
      }
      if (!seen.emplace(key, Line(kv.first)).second) {
        throw Error(source + ":" + Line(kv.first) + ": key '" + ShownText(key) +
                    "' given twice in one mapping (first on line " + seen[key] + ")");
      }
      RejectDuplicateKeys(kv.second, source, depth + 1, budget);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) RejectDuplicateKeys(item, source, depth + 1, budget);
  }
}

}  // namespace

YamlMap::YamlMap(YAML::Node node, std::string source, std::string prefix)
    : node_(std::move(node)),
      source_(std::move(source)),
      prefix_(std::move(prefix)),
      used_(std::make_shared<std::set<std::string>>()) {}

YamlMap YamlMap::LoadFile(const std::filesystem::path& path) {
  return Parse(ReadFile(path), path.string());
}

YamlMap YamlMap::Parse(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw Error(source + ": expected a YAML mapping at the top level");
  long budget = 100000;
  RejectDuplicateKeys(root, source, 0, budget);
  return YamlMap(root, source, "");
}

bool YamlMap::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

std::string YamlMap::Where(const std::string& key) const {
  const YAML::Node n = node_[key];
  return source_ + ":" + (n ? Line(n) : Line(node_)) + ": key '" + prefix_ + key + "'";
}

void YamlMap::Fail(const std::string& key, const YAML::Node& value,
                   const std::string& expected) const {
  throw Error(Where(key) + ": expected " + expected + ", got " + Shown(value));
}

YAML::Node YamlMap::Require(const std::string& key) const {
  used_->insert(key);
  const YAML::Node n = node_[key];
  if (!n) throw Error(source_ + ":" + Line(node_) + ": missing key '" + prefix_ + key + "'");
  return n;
}

double YamlMap::Number(const std::string& key) const {
  const YAML::Node n = Require(key);
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    Fail(key, n, "a finite number");
  }
  return v;
}

double YamlMap::Number(const std::string& key, double lo, double hi) const {
  const double v = Number(key);
  if (v < lo || v > hi) {
    Fail(key, node_[key], "a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  }
  return v;
}

double YamlMap::Number(const std::string& key, double lo, double hi, double fallback) const {
  used_->insert(key);
  return Has(key) ? Number(key, lo, hi) : fallback;
}

int YamlMap::Integer(const std::string& key, int lo, int hi) const {
  const YAML::Node n = Require(key);
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) Fail(key, n, "a whole number");
  if (v < lo || v > hi) {
    Fail(key, n, "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

int YamlMap::Integer(const std::string& key, int lo, int hi, int fallback) const {
  used_->insert(key);
  return Has(key) ? Integer(key, lo, hi) : fallback;
}

std::string YamlMap::String(const std::string& key) const {
  const YAML::Node n = Require(key);
  if (!n.IsScalar()) Fail(key, n, "a string");
  return n.Scalar();
}

std::string YamlMap::String(const std::string& key, const std::string& fallback) const {
  used_->insert(key);
  return Has(key) ? String(key) : fallback;
}

bool YamlMap::Boolean(const std::string& key) const {
  const YAML::Node n = Require(key);
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) Fail(key, n, "true or false");
  return v;
}

bool YamlMap::Boolean(const std::string& key, bool fallback) const {
  used_->insert(key);
  return Has(key) ? Boolean(key) : fallback;
}

std::vector<double> YamlMap::Numbers(const std::string& key) const {
  const YAML::Node n = Require(key);
  if (!n.IsSequence()) Fail(key, n, "a list of numbers");
  std::vector<double> out;
  for (const auto& item : n) {
    double v = 0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, v) || !std::isfinite(v)) {
      throw Error(source_ + ":" + Line(item) + ": key '" + prefix_ + key +
                  "': expected a list of numbers, got " + Shown(item) + " in it");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> YamlMap::Strings(const std::string& key) const {
  const YAML::Node n = Require(key);
  if (!n.IsSequence()) Fail(key, n, "a list of strings");
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.IsScalar()) {
      throw Error(source_ + ":" + Line(item) + ": key '" + prefix_ + key +
                  "': expected a list of strings, got " + Shown(item) + " in it");
    }
    out.push_back(item.Scalar());
  }
  return out;
}

Eigen::Vector3d YamlMap::Vector3(const std::string& key) const {
  const std::vector<double> v = Numbers(key);
  if (v.size() != 3) Fail(key, node_[key], "a list of 3 numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}

YamlMap YamlMap::Map(const std::string& key) const {
  const YAML::Node n = Require(key);
  if (!n.IsMap()) Fail(key, n, "a mapping");
  return YamlMap(n, source_, prefix_ + key + ".");
}

std::optional<YamlMap> YamlMap::OptionalMap(const std::string& key) const {
  used_->insert(key);
  if (!Has(key)) return std::nullopt;
  return Map(key);
}

void YamlMap::RejectUnknownKeys() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!used_->count(key)) {
      std::string known;
      for (const auto& k : *used_) known += (known.empty() ? "" : ", ") + k;
      throw Error(source_ + ":" + Line(kv.first) + ": unknown key '" + prefix_ + key +
                  "' (expected one of: " + known + ")");
    }
  }
}

}  // namespace rb
