#include "retractbench/algorithms/value_heads.h"

#include <algorithm>
#include <regex>

#include "retractbench/algorithms/checkpoint.h"
#include "retractbench/common/error.h"

namespace rb {

ValueHeads ValueHeads::Load(const std::filesystem::path& checkpoint) {
  CheckpointReader r = CheckpointReader::Open(checkpoint);
  Policy policy = Policy::Read(r);
  // The trainer's section as PpoTrainer::Save writes it, up to the critic.
  r.ExpectTag("trainer");
  r.String();  // the options, as text
  if (r.I64() != policy.observation_size()) r.Fail("observation size differs from the policy's");
  if (r.Ints() != policy.branch_sizes()) r.Fail("action branches differ from the policy's");
  const std::vector<int> signals = r.Ints();  // {count, index of gail or -1}
  if (signals.size() != 2 || signals[0] < 1 || signals[0] > 2 || signals[1] < -1 || signals[1] >= signals[0]) {
    r.Fail("reward signals: expected {1 or 2, the gail index or -1}");
  }
  const std::int64_t step = r.I64In(0, 1'000'000'000'000, "trainer step");
  r.String();  // RNG state
  ReadMlp(r);  // the actor, as in the policy section
  Mlp critic = ReadMlp(r);
  if (critic.input_size() != policy.observation_size() || critic.output_size() != signals[0]) {
    r.Fail("the critic's sizes do not fit the policy and its reward signals");
  }
  std::vector<std::string> names;
  for (int i = 0; i < signals[0]; ++i) names.push_back(i == signals[1] ? "gail" : "extrinsic");
  return ValueHeads(std::move(policy), std::move(critic), std::move(names), step);
}

std::vector<double> ValueHeads::Values(const std::vector<double>& observation) const {
  if (static_cast<int>(observation.size()) != critic_.input_size()) {
    throw Error("value heads: observation has " + std::to_string(observation.size()) +
                " values, the critic expects " + std::to_string(critic_.input_size()));
  }
  Eigen::MatrixXd x = Eigen::Map<const Eigen::VectorXd>(observation.data(), critic_.input_size());
  if (policy_.normalizer()) x = policy_.normalizer()->Apply(x);
  const Eigen::MatrixXd v = critic_.Forward(x);
  return std::vector<double>(v.data(), v.data() + v.size());
}

std::vector<std::pair<std::int64_t, std::filesystem::path>> RunCheckpoints(const std::filesystem::path& run_dir) {
  static const std::regex kName("step-([0-9]{1,15})\\.ckpt");
  std::vector<std::pair<std::int64_t, std::filesystem::path>> out;
  const std::filesystem::path dir = run_dir / "checkpoints";
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(name, m, kName)) out.emplace_back(std::stoll(m[1]), e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace rb
