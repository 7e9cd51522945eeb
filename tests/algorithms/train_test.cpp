#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "retractbench/algorithms/bench.h"
#include "retractbench/algorithms/checkpoint.h"
#include "retractbench/algorithms/classic_control.h"
#include "retractbench/algorithms/policy.h"
#include "retractbench/algorithms/ppo.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rb_algorithms_test_" + name);
  fs::remove_all(p);
  return p;
}

TrainOptions Quick(bool gail) {
  TrainOptions o;
  o.batch_size = 32;
  o.buffer_size = 256;
  o.hidden_units = 16;
  o.max_steps = 3000;
  o.checkpoint_interval = 500;
  o.seed = 7;
  if (gail) {
    o.extrinsic.strength = 0.2;
    o.gail.enabled = true;
    o.gail.strength = 0.8;
    o.gail.hidden_units = 16;
    o.normalize = true;
  }
  return o;
}

const Demonstrations& Demos() {
  static const Demonstrations d = [] {
    Rng rng(3);
    return ScriptedCartPoleDemos(3, rng);
  }();
  return d;
}

TEST(Train, SameSeedGivesBitIdenticalMetrics) {
  const fs::path a = Scratch("det_a"), b = Scratch("det_b"), c = Scratch("det_c");
  CartPole env;
  TrainOptions o = Quick(true);
  const TrainResult ra = Train(o, env, &Demos(), a);
  const TrainResult rb_ = Train(o, env, &Demos(), b);
  EXPECT_EQ(ReadFile(a / "episodes.csv"), ReadFile(b / "episodes.csv"));
  EXPECT_EQ(ReadFile(a / "updates.csv"), ReadFile(b / "updates.csv"));
  EXPECT_EQ(ra.final_mean_return, rb_.final_mean_return);
  EXPECT_GT(ra.updates, 5);
  o.seed = 8;
  Train(o, env, &Demos(), c);
  EXPECT_NE(ReadFile(a / "episodes.csv"), ReadFile(c / "episodes.csv"));
}

std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The defaults train as they always did: the metrics of three short CartPole runs (PPO, GAIL
// with and without normalisation) hash to the values main's code gave at 7eaa79b, before the
// update diagnostics, the logit reward and the penalty modes existed. A change here means every
// committed run folder would train differently; if it is intended, say so and update the hashes.
TEST(Train, DefaultsGiveTheNumbersTheyAlwaysGave) {
  struct Expected {
    bool gail, normalize;
    std::uint64_t episodes, updates;
    double final_mean_return;
  };
  for (const Expected& e : {Expected{false, false, 0xa55f23e9483819dull, 0x11ff07b087bfba61ull, 21.399999999999999},
                            Expected{true, true, 0x2b980b161861c77dull, 0x83462171bfc16036ull, 23.100000000000001},
                            Expected{true, false, 0x6df515925461c0a7ull, 0x341433eecc144774ull, 27.850000000000001}}) {
    SCOPED_TRACE(std::string(e.gail ? "gail" : "ppo") + (e.normalize ? ", normalize" : ""));
    TrainOptions o = Quick(e.gail);
    o.normalize = e.normalize;
    const fs::path dir = Scratch("defaults");
    CartPole env;
    const TrainResult r = Train(o, env, &Demos(), dir);
    EXPECT_EQ(Fnv1a(ReadFile(dir / "episodes.csv")), e.episodes);
    EXPECT_EQ(Fnv1a(ReadFile(dir / "updates.csv")), e.updates);
    EXPECT_EQ(r.final_mean_return, e.final_mean_return);
  }
}

TEST(Train, KeepCheckpointEveryKeepsTheFirstOfEachIntervalAndChangesNoNumber) {
  const fs::path plain = Scratch("keep_plain"), kept = Scratch("keep_every");
  CartPole env;
  TrainOptions o = Quick(false);
  o.keep_checkpoints = 1;
  Train(o, env, nullptr, plain);
  o.keep_checkpoint_every = 1000;
  Train(o, env, nullptr, kept);
  EXPECT_EQ(ReadFile(kept / "episodes.csv"), ReadFile(plain / "episodes.csv"));
  EXPECT_EQ(ReadFile(kept / "updates.csv"), ReadFile(plain / "updates.csv"));
  std::vector<long long> steps;
  for (const auto& e : fs::directory_iterator(kept / "checkpoints"))
    steps.push_back(std::stoll(e.path().stem().string().substr(5)));
  std::sort(steps.begin(), steps.end());
  // Checkpoints come every 500 steps at an episode's end: the first of [0, 1000), [1000, 2000)
  // and [2000, 3000) stay, beside the newest (the final one at 3000).
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_GE(steps[0], 500);
  EXPECT_LT(steps[0], 1000);
  EXPECT_GE(steps[1], 1000);
  EXPECT_LT(steps[1], 1500);  // the first past 1000: the checkpoint after it came 500 steps later
  EXPECT_GE(steps[2], 2000);
  EXPECT_LT(steps[2], 2500);
  EXPECT_EQ(steps[3], 3000);
  int plain_count = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(plain / "checkpoints")) ++plain_count;
  EXPECT_EQ(plain_count, 1);
}

class ResumeTest : public ::testing::TestWithParam<bool> {};

TEST_P(ResumeTest, KilledAndResumedEqualsUninterrupted) {
  const bool gail = GetParam();
  const fs::path full = Scratch(std::string("full") + (gail ? "_gail" : ""));
  const fs::path cut = Scratch(std::string("cut") + (gail ? "_gail" : ""));
  CartPole env;
  const TrainOptions o = Quick(gail);
  const TrainResult ref = Train(o, env, &Demos(), full);
  ASSERT_TRUE(ref.finished);

  TrainOptions killed = o;
  killed.abort_after_steps = 1777;  // mid-episode, rows after the last checkpoint get cut
  const TrainResult part = Train(killed, env, &Demos(), cut);
  EXPECT_FALSE(part.finished);
  const TrainResult resumed = Train(o, env, &Demos(), cut);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_TRUE(resumed.finished);
  EXPECT_EQ(resumed.final_mean_return, ref.final_mean_return);
  EXPECT_EQ(resumed.steps, ref.steps);
  EXPECT_EQ(ReadFile(cut / "episodes.csv"), ReadFile(full / "episodes.csv"));
  EXPECT_EQ(ReadFile(cut / "updates.csv"), ReadFile(full / "updates.csv"));
  EXPECT_EQ(ReadFile(cut / "diagnostics.csv"), ReadFile(full / "diagnostics.csv"));
  // A finished run returns at once with the same result.
  const TrainResult again = Train(o, env, &Demos(), cut);
  EXPECT_EQ(again.final_mean_return, ref.final_mean_return);
  // timing.csv keeps both sessions: a start at step 0, one at the resumed checkpoint's step,
  // checkpoints in between, one end at max_steps; time never runs backwards.
  std::istringstream timing(ReadFile(cut / "timing.csv"));
  std::string line;
  std::getline(timing, line);
  EXPECT_EQ(line, "unix_time_s,step,event");
  std::vector<std::pair<long long, std::string>> events;
  double last_time = 0;
  while (std::getline(timing, line)) {
    const size_t c1 = line.find(','), c2 = line.find(',', c1 + 1);
    ASSERT_NE(c2, std::string::npos) << line;
    const double t = std::stod(line.substr(0, c1));
    EXPECT_GE(t, last_time);
    last_time = t;
    events.emplace_back(std::stoll(line.substr(c1 + 1, c2 - c1 - 1)), line.substr(c2 + 1));
  }
  ASSERT_GE(events.size(), 4u);
  EXPECT_EQ(events.front(), std::make_pair(0LL, std::string("start")));
  EXPECT_EQ(events.back(), std::make_pair(static_cast<long long>(o.max_steps), std::string("end")));
  int starts = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    if (events[i].second != "start") continue;
    ++starts;
    // A resumed session starts where the last checkpoint before it was taken.
    if (i > 0) {
      EXPECT_EQ(events[i - 1].second, "checkpoint");
      EXPECT_EQ(events[i].first, events[i - 1].first);
    }
  }
  EXPECT_EQ(starts, 2);
}

INSTANTIATE_TEST_SUITE_P(PpoAndGail, ResumeTest, ::testing::Bool(),
                         [](const auto& i) { return i.param ? "gail" : "ppo"; });

std::string Saved(const PpoTrainer& t) {
  CheckpointWriter w;
  t.Save(w);
  return w.Finish();
}

TEST(Train, KeepCheckpointsAtKeepsChosenStepsWithoutChangingTheNumbers) {
  const fs::path a = Scratch("keep_a"), b = Scratch("keep_b");
  CartPole env;
  TrainOptions o = Quick(false);
  o.keep_checkpoints = 1;
  Train(o, env, nullptr, a);
  o.keep_checkpoints_at = {1000, 2000};
  Train(o, env, nullptr, b);
  EXPECT_EQ(ReadFile(a / "episodes.csv"), ReadFile(b / "episodes.csv"));
  EXPECT_EQ(ReadFile(a / "updates.csv"), ReadFile(b / "updates.csv"));
  EXPECT_EQ(ReadFile(a / "config.yaml").find("keep_checkpoints_at"), std::string::npos);
  EXPECT_NE(ReadFile(b / "config.yaml").find("keep_checkpoints_at: [1000, 2000]"), std::string::npos);
  auto steps = [](const fs::path& run) {
    std::vector<long long> v;
    for (const auto& e : fs::directory_iterator(run / "checkpoints")) v.push_back(std::stoll(e.path().stem().string().substr(5)));
    std::sort(v.begin(), v.end());
    return v;
  };
  const std::vector<long long> plain = steps(a), kept = steps(b);
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_EQ(plain.back(), 3000);
  // The first checkpoint at or after each chosen step, and the newest.
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_GE(kept[0], 1000);
  EXPECT_LT(kept[0], 1000 + 500 + 500);  // an interval and at most an episode later
  EXPECT_GE(kept[1], 2000);
  EXPECT_EQ(kept[2], 3000);
}

TEST(Checkpoint, RoundTripRestoresEverything) {
  const TrainOptions o = Quick(true);
  PpoTrainer a(o, 4, {2}, &Demos());
  CartPole env;
  std::vector<double> obs = env.Reset(a.rng());
  Trajectory tr;
  for (int i = 0; i < 300; ++i) {
    double lp;
    const auto act = a.Act(obs, {}, &lp);
    const StepResult r = env.Step(act);
    tr.observations.insert(tr.observations.end(), obs.begin(), obs.end());
    tr.actions.insert(tr.actions.end(), act.begin(), act.end());
    tr.log_probs.push_back(lp);
    tr.rewards.push_back(r.reward);
    obs = r.terminal || r.truncated ? env.Reset(a.rng()) : r.observation;
    if (tr.size() == 64 || r.terminal || r.truncated) {
      tr.next_observation = r.observation;
      tr.terminal = r.terminal;
      a.ProcessTrajectory(tr);
      tr.clear();
      if (a.ReadyToUpdate()) a.Update();
    }
  }
  const std::string bytes = Saved(a);
  PpoTrainer b(o, 4, {2}, &Demos());
  double unused;
  for (int i = 0; i < 10; ++i) b.Act(obs, {}, &unused);  // b's state now differs from a's
  CheckpointReader r(bytes, "<memory>");
  b.Load(r);
  EXPECT_TRUE(Saved(b) == bytes);
  // Same future: same actions.
  double la, lb;
  EXPECT_EQ(a.Act(obs, {}, &la), b.Act(obs, {}, &lb));
  EXPECT_EQ(la, lb);
  // The policy section alone gives the same action distribution.
  CheckpointReader r2(bytes, "<memory>");
  const Policy p = Policy::Read(r2);
  Rng g1(5), g2(5);
  double lp1, lp2;
  a.MakePolicy().Act(obs, g1, false, {}, &lp1);
  p.Act(obs, g2, false, {}, &lp2);
  EXPECT_EQ(lp1, lp2);
}

void ExpectLoadFails(const std::string& bytes, const TrainOptions& o, const std::string& needle) {
  PpoTrainer t(o, 4, {2}, &Demos());
  try {
    CheckpointReader r(bytes, "ckpt");
    t.Load(r);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, CorruptOrMismatchedIsRefused) {
  const TrainOptions o = Quick(true);
  PpoTrainer a(o, 4, {2}, &Demos());
  const std::string good = Saved(a);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  ExpectLoadFails(flipped, o, "checksum");
  ExpectLoadFails(good.substr(0, good.size() - 3), o, "truncated");
  ExpectLoadFails("hello world, not a checkpoint at all", o, "not a retractbench checkpoint");
  std::string version = good;
  version[8] = 9;
  ExpectLoadFails(version, o, "version 9");
  TrainOptions wider = o;
  wider.hidden_units = 32;
  ExpectLoadFails(good, wider, "actor");
  TrainOptions no_gail = o;
  no_gail.gail.enabled = false;
  ExpectLoadFails(good, no_gail, "reward signals");
}

TEST(Policy, LoadsFromARunFolderAndActsGreedily) {
  const fs::path dir = Scratch("policy");
  CartPole env;
  TrainOptions o = Quick(false);
  o.max_steps = 600;
  Train(o, env, nullptr, dir);
  const Policy p = Policy::Load(dir);
  EXPECT_EQ(p.observation_size(), 4);
  Rng rng(1);
  const std::vector<double> obs = {0.01, 0.0, 0.02, 0.0};
  const auto a1 = p.Act(obs, rng, true), a2 = p.Act(obs, rng, true);
  EXPECT_EQ(a1, a2);
  EXPECT_THROW(Policy::Load(Scratch("empty_run")), Error);
}

// Guards against silent regressions: PPO with the CartPole preset, fixed seed, 50k steps.
TEST(Learning, PpoLiftsCartPoleFromTwentyToOver150In50kSteps) {
  const fs::path dir = Scratch("learn");
  CartPole env;
  TrainOptions o = LoadTrainOptions("data/hyperparameters/cartpole-ppo.yaml");
  o.seed = 1;
  o.max_steps = 50000;
  o.checkpoint_interval = 1000000;
  const TrainResult r = Train(o, env, nullptr, dir);
  // The first 20 episodes of a near-uniform policy average about 20.
  std::ifstream in(dir / "episodes.csv");
  std::string line;
  std::getline(in, line);
  double first = 0;
  for (int i = 0; i < 20 && std::getline(in, line); ++i) {
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    std::getline(ss, cell, ',');
    std::getline(ss, cell, ',');
    first += std::stod(cell) / 20;
  }
  EXPECT_LT(first, 40);
  EXPECT_GT(r.final_mean_return, 150) << "PPO no longer learns CartPole";
  RecordProperty("final_mean_return", std::to_string(r.final_mean_return));
  RecordProperty("env_steps_per_s", std::to_string(r.env_steps_per_s));
}

}  // namespace
}  // namespace rb
