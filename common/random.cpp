#include "retractbench/common/random.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "retractbench/common/error.h"

namespace rb {

std::uint64_t Rng::UniformInt(std::uint64_t n) {
  if (n == 0) throw Error("Rng::UniformInt: n must be > 0");
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return x % n;
}

int Rng::UniformInt(int lo, int hi) {
  if (hi < lo) throw Error("Rng::UniformInt: expected lo <= hi");
  return lo + static_cast<int>(UniformInt(static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1));
}

double Rng::Normal() {
  // 1 - Uniform() is in (0, 1], so the log is finite.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double Rng::TruncatedNormal() {
  double x = Normal();
  while (std::abs(x) > 2.0) x = Normal();
  return x;
}

std::string Rng::State() const {
  std::ostringstream out;
  out << engine_;
  return out.str();
}

void Rng::SetState(const std::string& state) {
  std::istringstream in(state);
  std::mt19937_64 engine;
  in >> engine;
  if (in.fail()) throw Error("random generator state in checkpoint is malformed");
  engine_ = engine;
}

}  // namespace rb
