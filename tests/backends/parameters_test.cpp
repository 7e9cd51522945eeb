// Parameter files round-trip exactly: a fit written by `calibrate` must replay to the RMSE it
// reported, so every value read back is the double that was written, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "retractbench/backends/tissue.h"

namespace rb {
namespace {

uint64_t Bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

class ParametersRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(ParametersRoundTrip, WrittenValuesReadBackBitForBit) {
  const std::string backend = GetParam();
  Parameters p(BackendParameterSpecs(backend));
  // Values that need all 17 significant digits (10 digits change them), spread over each
  // parameter's range; whole-number parameters keep their defaults.
  int k = 0;
  for (const ParameterSpec& s : p.specs()) {
    if (s.integer) continue;
    const double lo = s.lower > 0 ? s.lower : s.upper * 1e-3;
    const double t = (0.1 + 0.2) * (0.3 + 0.07 * k++);  // 0.30000000000000004 * (...)
    const double v = std::nextafter(lo * std::pow(s.upper / lo, t), s.upper);
    ASSERT_TRUE(v > s.lower && v < s.upper) << s.name;
    p.Set(s.name, v);
  }
  const auto path = std::filesystem::temp_directory_path() / ("rb_parameters_" + backend + ".yaml");
  {
    std::ofstream out(path);
    out << p.ToYaml(backend, "round-trip test");
  }
  const Parameters q = LoadBackendParameters(backend, path);
  std::filesystem::remove(path);
  int tight = 0;
  for (const ParameterSpec& s : p.specs()) {
    EXPECT_EQ(Bits(q.Get(s.name)), Bits(p.Get(s.name))) << s.name << ": wrote " << p.Get(s.name);
    // The values are chosen so that fewer digits would not do (the test can fail).
    char ten[32];
    std::snprintf(ten, sizeof ten, "%.10g", p.Get(s.name));
    if (std::strtod(ten, nullptr) != p.Get(s.name)) ++tight;
  }
  EXPECT_GT(tight, 2);
}

INSTANTIATE_TEST_SUITE_P(Backends, ParametersRoundTrip, ::testing::Values("xpbd", "simbody"));

}  // namespace
}  // namespace rb
