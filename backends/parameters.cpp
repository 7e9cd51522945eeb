#include "retractbench/backends/parameters.h"

#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string_view>

#include "retractbench/common/error.h"
#include "retractbench/common/yaml_map.h"

namespace rb {

Parameters::Parameters(std::vector<ParameterSpec> specs) : specs_(std::move(specs)) {
  for (const ParameterSpec& s : specs_) values_[s.name] = s.fallback;
}

const ParameterSpec& Parameters::Spec(const std::string& name) const {
  for (const ParameterSpec& s : specs_) {
    if (s.name == name) return s;
  }
  std::string known;
  for (const ParameterSpec& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
  throw Error("unknown parameter '" + name + "' (expected one of: " + known + ")");
}

double Parameters::Get(const std::string& name) const {
  Spec(name);
  return values_.at(name);
}

int Parameters::GetInt(const std::string& name) const {
  return static_cast<int>(std::lround(Get(name)));
}

void Parameters::Set(const std::string& name, double value) {
  const ParameterSpec& s = Spec(name);
  std::ostringstream bounds;
  bounds << "[" << s.lower << ", " << s.upper << "] " << s.unit;
  if (!std::isfinite(value) || value < s.lower || value > s.upper) {
    throw Error("parameter '" + name + "': expected a value in " + bounds.str() + ", got " +
                std::to_string(value));
  }
  if (s.integer && std::abs(value - std::round(value)) > 0) {
    throw Error("parameter '" + name + "': expected a whole number in " + bounds.str());
  }
  values_[name] = value;
}

Parameters Parameters::Load(const std::filesystem::path& path, std::vector<ParameterSpec> specs,
                            const std::string& backend) {
  const YamlMap root = YamlMap::LoadFile(path);
  const std::string named = root.String("backend");
  if (named != backend) {
    throw Error(root.Where("backend") + ": expected \"" + backend + "\", got \"" + named + "\"");
  }
  root.String("provenance", "");
  Parameters p(std::move(specs));
  const YamlMap values = root.Map("parameters");
  for (const ParameterSpec& s : p.specs_) {
    if (!values.Has(s.name)) continue;
    if (s.integer) {
      p.values_[s.name] = values.Integer(s.name, int(s.lower), int(s.upper));
    } else {
      p.values_[s.name] = values.Number(s.name, s.lower, s.upper);
    }
  }
  values.RejectUnknownKeys();
  root.RejectUnknownKeys();
  return p;
}

std::string Parameters::ToYaml(const std::string& backend, const std::string& provenance) const {
  std::ostringstream out;
  out << "# Parameters of the " << backend << " tissue backend (see docs/backends.md).\n"
      << "backend: " << backend << "\n"
      << "provenance: \"" << provenance << "\"\n"
      << "parameters:\n";
  for (const ParameterSpec& s : specs_) {
    // The shortest decimal that parses back to the same double: a written fit replays exactly
    // (with 10 significant digits a fit reported at 3.460 mm replayed at 3.494 mm).
    char value[32];
    const auto written = std::to_chars(value, value + sizeof value, values_.at(s.name));
    out << "  " << s.name << ": " << std::string_view(value, written.ptr - value)
        << std::setprecision(10) << "    # " << s.unit << ", [" << s.lower << ", " << s.upper << "]"
        << (s.calibrated ? ", calibrated" : "") << ": " << s.meaning << "\n";
  }
  return out.str();
}

}  // namespace rb
