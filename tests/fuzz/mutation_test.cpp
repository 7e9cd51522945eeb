// Deterministic mutation ("fuzz") tests, one per input reader: each starts from a valid input
// and applies seeded mutations -- byte flips, truncation, numbers swapped for NaN / 1e300 / -1
// / huge, duplicated lines (duplicate keys), inserted bytes. Every mutant must either be
// accepted or refused with rb::Error; any other exception fails the test, and a crash or hang
// fails it under CTest (and under the asan preset, any memory or UB error). A few hundred
// mutants per reader keep each test to seconds.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>
#include <regex>
#include <sstream>

#include "retractbench/algorithms/checkpoint.h"
#include "retractbench/algorithms/classic_control.h"
#include "retractbench/algorithms/options.h"
#include "retractbench/algorithms/policy.h"
#include "retractbench/algorithms/ppo.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/backends/scene.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/calibrate/measurements.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/common/yaml_map.h"
#include "retractbench/demos/demo_file.h"
#include "retractbench/testing/fake_runs.h"
#include "retractbench/reports/runs.h"
#include "retractbench/suite/suite_config.h"

namespace rb {
namespace {
namespace fs = std::filesystem;

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string Mutate(const std::string& in) {
    std::string s = in;
    const int edits = 1 + static_cast<int>(Below(3));
    for (int e = 0; e < edits && !s.empty(); ++e) {
      switch (Below(6)) {
        case 0: s[Below(s.size())] ^= static_cast<char>(1u << Below(8)); break;  // bit flip
        case 1: s.resize(Below(s.size())); break;                                  // truncation
        case 2: s = SwapNumber(s); break;
        case 3: s = SwapNumber(s); break;
        case 4: s = DuplicateLine(s); break;
        default: s.insert(Below(s.size() + 1), 1, kBytes[Below(sizeof kBytes - 1)]); break;
      }
    }
    return s;
  }

 private:
  static constexpr char kBytes[] = ",:\n\"'`{}[]-.e#&*\\ \t\r\0x";
  std::uint64_t Below(std::uint64_t n) { return n == 0 ? 0 : rng_() % n; }

  // One number of the text (digits with sign, dot, exponent) replaced by a hostile one.
  std::string SwapNumber(const std::string& s) {
    static const char* kNumbers[] = {"nan", "NaN", "inf", "-inf", "1e300", "-1e300", "-1", "-1e15",
                                     "1e30", "0", "-0", "1e-320", "99999999999999999999", "0.5", "2147483648"};
    std::vector<std::pair<size_t, size_t>> spans;
    for (size_t i = 0; i < s.size();) {
      if (std::isdigit(static_cast<unsigned char>(s[i]))) {
        size_t j = i;
        while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.' || s[j] == 'e')) ++j;
        spans.emplace_back(i, j - i);
        i = j;
      } else {
        ++i;
      }
    }
    if (spans.empty()) return s;
    const auto [at, n] = spans[Below(spans.size())];
    std::string out = s;
    out.replace(at, n, kNumbers[Below(std::size(kNumbers))]);
    return out;
  }

  std::string DuplicateLine(const std::string& s) {
    std::vector<size_t> starts = {0};
    for (size_t i = 0; i + 1 < s.size(); ++i) if (s[i] == '\n') starts.push_back(i + 1);
    const size_t a = starts[Below(starts.size())];
    const size_t b = s.find('\n', a);
    const std::string line = s.substr(a, b == std::string::npos ? std::string::npos : b - a + 1);
    std::string out = s;
    out.insert(starts[Below(starts.size())], line + (line.ends_with('\n') ? "" : "\n"));
    return out;
  }

  std::mt19937_64 rng_;
};

// Runs `read` on `mutants` mutations of `valid`; fails on any exception but rb::Error.
void Fuzz(const std::string& name, const std::string& valid, int mutants,
          const std::function<void(const std::string&)>& read) {
  ASSERT_NO_THROW(read(valid)) << name << ": the unmutated input must be valid";
  Mutator m(std::hash<std::string>{}(name) & 0xffff);  // a fixed seed per reader
  int refused = 0;
  for (int i = 0; i < mutants; ++i) {
    const std::string input = m.Mutate(valid);
    try {
      read(input);
    } catch (const Error&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " mutant " << i << ": " << typeid(e).name() << ": " << e.what()
                    << "\n--- input (first 400 bytes) ---\n" << input.substr(0, 400);
    }
  }
  EXPECT_GT(refused, 0) << name << ": no mutant was refused; the mutations do not reach the reader";
}

const Scene& PhantomScene() {
  static const Scene s = LoadScene(DefaultScenePath());
  return s;
}

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rb_fuzz_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(Mutation, SceneYaml) {
  Fuzz("scene", ReadFile(DefaultScenePath()), 400, [](const std::string& t) { ParseScene(t, "scene.yaml"); });
}

TEST(Mutation, Hyperparameters) {
  for (const char* preset : {"retraction-ppo.yaml", "retraction-gail.yaml"}) {
    Fuzz(preset, ReadFile(DataDir() / "hyperparameters" / preset), 300,
         [](const std::string& t) { ParseTrainOptions(YamlMap::Parse(t, "h.yaml")); });
  }
}

TEST(Mutation, SuiteFile) {
  const fs::path dir = Scratch("suite");
  Fuzz("suite", ReadFile(DataDir() / "suites" / "quick.yaml"), 200, [&](const std::string& t) {
    WriteFileAtomic(dir / "s.yaml", t);
    LoadSuite(dir / "s.yaml");
  });
  fs::remove_all(dir);
}

TEST(Mutation, BackendParameters) {
  for (const char* backend : {"xpbd", "simbody"}) {
    const fs::path dir = Scratch(std::string("params_") + backend);
    Fuzz(backend, ReadFile(DefaultParametersPath(backend)), 200, [&](const std::string& t) {
      WriteFileAtomic(dir / "p.yaml", t);
      LoadBackendParameters(backend, dir / "p.yaml");
    });
    fs::remove_all(dir);
  }
}

TEST(Mutation, PhantomMeasurements) {
  // The first grasp's first step is enough to reach every check.
  std::string valid;
  for (const std::string& line : [] {
         std::vector<std::string> lines;
         std::istringstream in(ReadFile(DataDir() / "phantom" / "phantom-v1.csv"));
         for (std::string l; std::getline(in, l);) lines.push_back(l);
         return lines;
       }()) {
    if (line.starts_with("0,15.0000,0.0000,1,")) break;
    valid += line + "\n";
  }
  Fuzz("phantom", valid, 400, [](const std::string& t) {
    CheckAgainstScene(ParseMeasurements(t, "phantom.csv"), PhantomScene());
  });
}

TEST(Mutation, Demonstrations) {
  // The first two episodes of the shipped set.
  std::string valid;
  std::istringstream in(ReadFile(DataDir() / "demos" / "expert-35.csv"));
  for (std::string l; std::getline(in, l);) {
    if (l.starts_with("2,")) break;
    valid += l + "\n";
  }
  Fuzz("demos", valid, 150, [](const std::string& t) { ParseDemoSet(t, "demos.csv", PhantomScene()); });
}

TEST(Mutation, StrictJson) {
  Fuzz("json", R"({"a": 1, "b": [1, 2, {"c": "x"}], "d": {"e": null, "f": 1.5e3}})", 400,
       [](const std::string& t) { ParseJsonStrict(t, "x.json"); });
}

// A run folder as the suite writes it; each file of it mutated in turn.
TEST(Mutation, RunFolder) {
  const fs::path runs = Scratch("runs");
  FakeRunsOptions o;
  o.seeds = 1;
  o.steps = 20000;
  o.backends = {"xpbd"};
  o.algos = {"gail"};
  WriteFakeRuns(runs, o);
  const fs::path run = runs / "xpbd-gail-seed1";
  const SceneOutline outline;
  for (const char* file : {"manifest.json", "episodes.csv", "updates.csv", "config.yaml", "timing.csv",
                           "evaluation-xpbd.json", "policy_field.csv"}) {
    const std::string valid = ReadFile(run / file);
    Fuzz(file, valid, 120, [&](const std::string& t) {
      WriteFileAtomic(run / file, t);
      LoadRun(run, outline);
    });
    WriteFileAtomic(run / file, valid);
  }
  fs::remove_all(runs);
}

std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Checkpoints carry a checksum; the mutants here get a matching one, so the checks behind it
// (counts, sizes, finite values) are what is exercised.
TEST(Mutation, Checkpoint) {
  const fs::path dir = Scratch("ckpt");
  TrainOptions o;
  o.batch_size = 32;
  o.buffer_size = 256;
  o.hidden_units = 8;
  o.max_steps = 800;
  o.checkpoint_interval = 400;
  o.seed = 5;
  CartPole env;
  Train(o, env, nullptr, dir / "run");
  const fs::path file = LatestCheckpoint(dir / "run");
  const std::string valid = ReadFile(file);
  Mutator m(77);
  std::mt19937_64 rng(78);
  auto resign = [](std::string bytes) {
    if (bytes.size() < 28) return bytes;
    std::string payload = bytes.substr(20, bytes.size() - 28);
    const std::uint64_t size = payload.size(), sum = Fnv1a(payload);
    std::memcpy(bytes.data() + 12, &size, 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
    return bytes;
  };
  auto read = [&](const std::string& bytes) {
    WriteFileAtomic(file, bytes);
    Policy::Load(file);
    CheckpointReader r = CheckpointReader::Open(file);  // the trainer's full state
    PpoTrainer trainer(o, env.observation_size(), env.branch_sizes(), nullptr);
    trainer.Load(r);
  };
  ASSERT_NO_THROW(read(valid));
  int refused = 0;
  for (int i = 0; i < 300; ++i) {
    std::string bytes = valid;
    // Overwrite one aligned 8-byte word with a hostile value, or a random byte, then re-sign.
    const size_t word = 20 + 8 * (rng() % ((valid.size() - 28) / 8));
    static const std::uint64_t kWords[] = {0, 1, ~0ull, 1ull << 62, 0x7ff8000000000000ull /*NaN*/,
                                           0x7ff0000000000000ull /*inf*/, 0xfff0000000000000ull, 1000000};
    if (i % 3 == 0) {
      bytes[20 + rng() % (valid.size() - 28)] ^= static_cast<char>(1u << (rng() % 8));
    } else {
      std::memcpy(bytes.data() + word, &kWords[rng() % std::size(kWords)], 8);
    }
    if (i % 10 == 9) bytes = m.Mutate(bytes);  // truncation or insertion: the size check
    try {
      read(resign(bytes));
    } catch (const Error&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "checkpoint mutant " << i << ": " << e.what();
    }
  }
  EXPECT_GT(refused, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rb
