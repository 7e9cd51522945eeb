// Crafted checkpoints: a file with a valid checksum but impossible content must be refused with
// a message naming the file, never train for ever, crash or load NaN weights; NaN in training
// stops the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "retractbench/algorithms/classic_control.h"
#include "retractbench/algorithms/options.h"
#include "retractbench/algorithms/policy.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/yaml_map.h"

namespace rb {
namespace {
namespace fs = std::filesystem;

constexpr size_t kHeader = 8 + 4 + 8;  // magic, version, payload size

std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The checkpoint's payload, edited by `edit`, written back with a matching checksum.
template <typename Edit>
void Craft(const fs::path& file, Edit edit) {
  std::string bytes = ReadFile(file);
  std::string payload = bytes.substr(kHeader, bytes.size() - kHeader - 8);
  edit(payload);
  const std::uint64_t sum = Fnv1a(payload), size = payload.size();
  bytes = bytes.substr(0, kHeader) + payload + std::string(reinterpret_cast<const char*>(&sum), 8);
  std::memcpy(bytes.data() + 12, &size, 8);  // an edit may shorten the payload
  WriteFileAtomic(file, bytes);
}

template <typename T>
void Put(std::string& payload, size_t at, T v) {
  ASSERT_LE(at + sizeof(T), payload.size());
  std::memcpy(payload.data() + at, &v, sizeof(T));
}

std::uint64_t U64At(const std::string& payload, size_t at) {
  std::uint64_t v = 0;
  std::memcpy(&v, payload.data() + at, 8);
  return v;
}

// Offset just past the first section tag `tag` (a length-prefixed string).
size_t AfterTag(const std::string& payload, const std::string& tag) {
  std::string needle(8, '\0');
  const std::uint64_t n = tag.size();
  std::memcpy(needle.data(), &n, 8);
  needle += tag;
  const size_t at = payload.find(needle);
  EXPECT_NE(at, std::string::npos) << tag;
  return at + needle.size();
}

class CraftedCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rb_hostile_ckpt_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    options_.batch_size = 32;
    options_.buffer_size = 256;
    options_.hidden_units = 8;
    options_.max_steps = 1200;
    options_.checkpoint_interval = 400;
    options_.abort_after_steps = 600;  // stops with a checkpoint on disk, as a killed run
    options_.seed = 3;
    Train(options_, env_, nullptr, dir_);
    checkpoint_ = LatestCheckpoint(dir_);
    ASSERT_FALSE(checkpoint_.empty());
    options_.abort_after_steps = 0;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Resuming must throw rb::Error naming the checkpoint and containing `expected`.
  void ExpectRefused(const std::string& expected) {
    try {
      Train(options_, env_, nullptr, dir_);
      FAIL() << "accepted a checkpoint with " << expected;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(checkpoint_.string()), std::string::npos) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << what;
    }
  }

  fs::path dir_, checkpoint_;
  TrainOptions options_;
  CartPole env_;
};

// A checkpoint written before diagnostics.csv existed ends before its section: it resumes, and
// diagnostics.csv starts again (header, then the updates after the resume only).
TEST_F(CraftedCheckpoint, ACheckpointWithoutTheDiagnosticsSectionStillResumes) {
  Craft(checkpoint_, [](std::string& p) {
    const size_t at = AfterTag(p, "diagnostics") - (8 + std::string("diagnostics").size());
    ASSERT_EQ(p.size(), at + 8 + 11 + 8);  // the last section: its tag and one u64
    p.resize(at);
  });
  const TrainResult r = Train(options_, env_, nullptr, dir_);
  EXPECT_TRUE(r.resumed);
  EXPECT_TRUE(r.finished);
  auto lines = [](const std::string& text) { return std::count(text.begin(), text.end(), '\n'); };
  const std::string diagnostics = ReadFile(dir_ / "diagnostics.csv");
  EXPECT_EQ(diagnostics.rfind("step,update,adv_mean,", 0), 0u);
  const long updates = lines(ReadFile(dir_ / "updates.csv")) - 1;
  EXPECT_GT(lines(diagnostics) - 1, 0);
  EXPECT_LT(lines(diagnostics) - 1, updates);
}

TEST_F(CraftedCheckpoint, NegativeStepCountIsRefusedNotTrainedForEver) {
  Craft(checkpoint_, [](std::string& p) { Put<std::int64_t>(p, AfterTag(p, "loop"), -1'000'000'000'000'000); });
  ExpectRefused("environment steps is -1000000000000000, expected 0..");
}

TEST_F(CraftedCheckpoint, MoreEpisodesThanStepsIsRefused) {
  Craft(checkpoint_, [](std::string& p) { Put<std::int64_t>(p, AfterTag(p, "loop") + 8, 1'000'000'000); });
  ExpectRefused("episodes is 1000000000");
}

TEST_F(CraftedCheckpoint, ZeroEpisodesFileSizeIsRefused) {
  // episodes.csv's size, then updates.csv's, then the diagnostics section (tag and size).
  Craft(checkpoint_, [](std::string& p) { Put<std::uint64_t>(p, p.size() - 27 - 16, 0); });
  ExpectRefused("episodes.csv size is 0");
}

TEST_F(CraftedCheckpoint, NanWeightIsRefused) {
  Craft(checkpoint_, [](std::string& p) {
    size_t at = AfterTag(p, "mlp");
    const std::uint64_t layers = U64At(p, at);
    at += 8 + layers * (8 + 4 * 8);  // each layer: a count and 4 integers
    Put(p, at + 8, std::numeric_limits<double>::quiet_NaN());  // after the parameter count
  });
  ExpectRefused("network parameters holds a non-finite value");
}

TEST_F(CraftedCheckpoint, NegativeAdamStepIsRefused) {
  Craft(checkpoint_, [](std::string& p) {
    size_t at = AfterTag(p, "adam");
    at += 8 + 8 * U64At(p, at);  // m
    at += 8 + 8 * U64At(p, at);  // v
    Put<std::int64_t>(p, at, -5);
  });
  ExpectRefused("Adam t is -5");
}

TEST_F(CraftedCheckpoint, HugeLayerIsRefusedBeforeAllocating) {
  Craft(checkpoint_, [](std::string& p) {
    const size_t at = AfterTag(p, "mlp");
    Put<std::int64_t>(p, at + 8 + 8, 2'000'000'000);  // layer 0's input size
    Put<std::int64_t>(p, at + 8 + 16, 2'000'000'000);  // and output size
  });
  ExpectRefused("implausibly large");
}

TEST_F(CraftedCheckpoint, LayersThatDoNotChainNameTheFile) {
  Craft(checkpoint_, [](std::string& p) {
    const size_t at = AfterTag(p, "mlp");
    Put<std::int64_t>(p, at + 8 + 16, 7);  // layer 0 outputs 7, layer 1 takes 8
  });
  ExpectRefused("layer sizes do not chain");
}

// An environment whose reward turns NaN: training must stop with an error, not log NaN.
class NanCartPole : public CartPole {
 public:
  StepResult Step(const std::vector<int>& actions) override {
    StepResult r = CartPole::Step(actions);
    if (++steps_ > 300) r.reward = std::numeric_limits<double>::quiet_NaN();
    return r;
  }

 private:
  int steps_ = 0;
};

TEST(NonFiniteTraining, StopsWithAnError) {
  const fs::path dir = fs::temp_directory_path() / "rb_hostile_nan_training";
  fs::remove_all(dir);
  TrainOptions o;
  o.batch_size = 32;
  o.buffer_size = 256;
  o.hidden_units = 8;
  o.max_steps = 3000;
  NanCartPole env;
  try {
    Train(o, env, nullptr, dir);
    FAIL() << "trained on NaN rewards";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(HyperparameterRanges, HugeValuesAreRefusedWithTheKey) {
  auto error = [](const std::string& yaml) {
    try {
      ParseTrainOptions(YamlMap::Parse(yaml, "h.yaml"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("hidden_units: 100000\n").find("h.yaml:1: key 'hidden_units'"), std::string::npos);
  EXPECT_NE(error("hidden_units: 2048\nnum_layers: 8\n").find("hidden_units^2 * num_layers"), std::string::npos);
  EXPECT_NE(error("reward_signals:\n  extrinsic:\n    strength: 1e300\n").find("reward_signals.extrinsic.strength"),
            std::string::npos);
  EXPECT_NE(error("buffer_size: 2000000000\n").find("key 'buffer_size'"), std::string::npos);
  EXPECT_NE(error("max_steps: 1e15\n").find("key 'max_steps'"), std::string::npos);
  EXPECT_EQ(error("hidden_units: 2048\nnum_layers: 4\n"), "");
}

}  // namespace
}  // namespace rb
