#include "retractbench/algorithms/policy.h"

#include <algorithm>

#include "retractbench/algorithms/checkpoint.h"
#include "retractbench/common/error.h"

namespace rb {

Policy::Policy(Mlp actor, std::vector<int> branch_sizes, std::optional<Normalizer> normalizer)
    : actor_(std::move(actor)), dist_(std::move(branch_sizes)), normalizer_(std::move(normalizer)) {
  if (actor_.output_size() != dist_.total())
    throw Error("Policy: actor outputs do not match the action branches");
}

Eigen::MatrixXd Policy::Logits(const std::vector<double>& observation) const {
  if (static_cast<int>(observation.size()) != observation_size())
    throw Error("Policy: observation has " + std::to_string(observation.size()) +
                " values, the policy expects " + std::to_string(observation_size()));
  Eigen::MatrixXd x = Eigen::Map<const Eigen::VectorXd>(observation.data(), observation_size());
  if (normalizer_) x = normalizer_->Apply(x);
  return actor_.Forward(x);
}

std::vector<double> Policy::Probabilities(const std::vector<double>& observation) const {
  const Eigen::MatrixXd logits = Logits(observation);
  std::vector<double> probs(dist_.total());
  dist_.Probs(logits.data(), nullptr, probs.data());
  return probs;
}

std::vector<int> Policy::Act(const std::vector<double>& observation, Rng& rng, bool greedy,
                             const std::vector<std::uint8_t>& mask, double* log_prob) const {
  if (!mask.empty() && static_cast<int>(mask.size()) != dist_.total())
    throw Error("Policy::Act: action mask size does not match the branches");
  const Eigen::MatrixXd logits = Logits(observation);
  std::vector<int> actions(dist_.num_branches());
  const std::uint8_t* m = mask.empty() ? nullptr : mask.data();
  dist_.Sample(logits.data(), m, rng, greedy, actions.data());
  if (log_prob) *log_prob = dist_.LogProb(logits.data(), m, actions.data());
  return actions;
}

void Policy::Write(CheckpointWriter& w) const {
  w.Tag("policy");
  w.Ints(dist_.branch_sizes());
  w.Bool(normalizer_.has_value());
  if (normalizer_) {
    Normalizer copy = *normalizer_;
    WriteNormalizer(w, copy);
  }
  WriteMlp(w, actor_);
}

Policy Policy::Read(CheckpointReader& r) {
  r.ExpectTag("policy");
  std::vector<int> branches = r.Ints();
  std::optional<Normalizer> normalizer;
  const bool has_norm = r.Bool();
  // The normaliser's size is the actor's input size, which follows it; read into a large one
  // and check afterwards.
  std::vector<double> mean, m2;
  double steps = 0;
  if (has_norm) {
    r.ExpectTag("normalizer");
    mean = r.Doubles();
    m2 = r.Doubles();
    steps = r.F64();
  }
  Mlp actor = ReadMlp(r);
  if (has_norm) {
    if (static_cast<int>(mean.size()) != actor.input_size() || m2.size() != mean.size())
      r.Fail("normaliser size does not match the actor");
    Normalizer n(actor.input_size());
    n.mean() = Eigen::Map<const Eigen::VectorXd>(mean.data(), mean.size());
    n.m2() = Eigen::Map<const Eigen::VectorXd>(m2.data(), m2.size());
    n.steps_ref() = steps;
    CheckNormalizer(r, n.mean(), n.m2(), n.steps_ref(), "observation normaliser");
    normalizer = n;
  }
  try {
    return Policy(std::move(actor), std::move(branches), std::move(normalizer));
  } catch (const Error& e) {
    r.Fail(e.what());
  }
}

Policy Policy::Load(const std::filesystem::path& path) {
  std::filesystem::path file = path;
  if (std::filesystem::is_directory(path)) {
    file = LatestCheckpoint(path);
    if (file.empty()) throw Error("run folder " + path.string() + " has no checkpoint");
  }
  CheckpointReader r = CheckpointReader::Open(file);
  return Read(r);
}

std::filesystem::path LatestCheckpoint(const std::filesystem::path& run_dir) {
  // Names are step-<12 digits>.ckpt, so the lexicographic maximum is the newest.
  const std::filesystem::path dir = run_dir / "checkpoints";
  std::filesystem::path best;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return best;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step-", 0) == 0 && e.path().extension() == ".ckpt" &&
        (best.empty() || name > best.filename().string()))
      best = e.path();
  }
  return best;
}

}  // namespace rb
