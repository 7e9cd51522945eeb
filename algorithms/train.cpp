// GCC 12 reports a false -Wrestrict inside std::string's operator+ at -O3 (GCC bug 105651).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "retractbench/algorithms/train.h"

#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <numeric>

#include "retractbench/algorithms/algorithm_names.h"
#include "retractbench/algorithms/checkpoint.h"
#include "retractbench/algorithms/ppo.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/cpu_time.h"
#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool WarmStart::IsValid(std::string* why) const {
  return valid::InRange(why, "epochs", epochs, 1, 1'000'000) &&
         valid::InRange(why, "batch_size", batch_size, 1, 1'000'000) &&
         valid::That(why, learning_rate > 0 && learning_rate <= 10, "learning_rate",
                     "a number in (0, 10], got " + valid::Shown(learning_rate));
}
namespace {

namespace fs = std::filesystem;
constexpr int kReturnWindow = 20;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// An append-only CSV whose rows reach the file when written.
class CsvLog {
 public:
  CsvLog(const fs::path& path, const std::string& header, bool fresh) : path_(path) {
    if (fresh) WriteFileAtomic(path, header + "\n");
    out_.open(path, std::ios::app | std::ios::binary);
    if (!out_) throw Error("cannot open " + path.string() + " for appending");
  }
  void Row(const std::string& row) {
    out_ << row << '\n';
    out_.flush();
    if (!out_) throw Error("cannot write " + path_.string());
  }
  std::uint64_t size() { return static_cast<std::uint64_t>(out_.tellp()); }

 private:
  fs::path path_;
  std::ofstream out_;
};

// Training-loop state beyond the trainer's, saved in checkpoints.
struct LoopState {
  std::int64_t env_steps = 0, episodes = 0, updates = 0, last_checkpoint = 0;
  std::deque<double> recent_returns;
  std::uint64_t episodes_csv_size = 0, updates_csv_size = 0;
  // 0: the checkpoint predates diagnostics.csv (its trailing section), which then restarts.
  std::uint64_t diagnostics_csv_size = 0;
};

// The env step of a checkpoint file name "step-<12 digits>.ckpt"; -1 for any other name.
std::int64_t CheckpointStep(const fs::path& file) {
  const std::string stem = file.stem().string();
  if (stem.size() != 17 || stem.rfind("step-", 0) != 0 ||
      stem.find_first_not_of("0123456789", 5) != std::string::npos)
    return -1;
  return std::stoll(stem.substr(5));
}

void SaveCheckpoint(const fs::path& run_dir, const PpoTrainer& trainer, const LoopState& s,
                    int keep, const std::vector<std::int64_t>& keep_at, std::int64_t keep_every) {
  CheckpointWriter w;
  trainer.Save(w);
  w.Tag("loop");
  w.I64(s.env_steps);
  w.I64(s.episodes);
  w.I64(s.updates);
  w.I64(s.last_checkpoint);
  w.Doubles(std::vector<double>(s.recent_returns.begin(), s.recent_returns.end()));
  w.U64(s.episodes_csv_size);
  w.U64(s.updates_csv_size);
  w.Tag("diagnostics");  // last, optional for the reader (older checkpoints end before it)
  w.U64(s.diagnostics_csv_size);
  const fs::path dir = run_dir / "checkpoints";
  char name[40];
  std::snprintf(name, sizeof name, "step-%012lld.ckpt", static_cast<long long>(s.env_steps));
  w.WriteTo(dir / name);
  // Keep the newest `keep`, and for each step of `keep_at` the first checkpoint at or after it.
  std::vector<fs::path> all;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".ckpt") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  // Kept for good: for each step of `keep_at` the first checkpoint at or after it, and with
  // `keep_every` the first checkpoint of each keep_every-step bucket (never removed, so still
  // the first in the listing). The rest beyond the newest `keep` go.
  std::vector<bool> kept(all.size(), false);
  for (std::int64_t at : keep_at) {
    for (size_t i = 0; i < all.size(); ++i) {
      if (CheckpointStep(all[i]) >= at) {
        kept[i] = true;
        break;
      }
    }
  }
  std::int64_t last_bucket = -1;
  for (size_t i = 0; i < all.size(); ++i) {
    if (keep_every > 0 && CheckpointStep(all[i]) >= 0) {
      const std::int64_t bucket = CheckpointStep(all[i]) / keep_every;
      if (bucket != last_bucket) kept[i] = true;
      last_bucket = bucket;
    }
  }
  for (size_t i = 0; i + keep < all.size(); ++i) {
    if (!kept[i]) fs::remove(all[i]);
  }
}

LoopState LoadCheckpoint(const fs::path& file, PpoTrainer& trainer, std::int64_t min_episodes_csv,
                         std::int64_t min_updates_csv, std::int64_t min_diagnostics_csv) {
  CheckpointReader r = CheckpointReader::Open(file);
  trainer.Load(r);
  r.ExpectTag("loop");
  LoopState s;
  // A crafted count (env_steps -1e15) would train for ever; each is checked against the others.
  s.env_steps = r.I64In(0, 1'000'000'000'000, "environment steps");
  s.episodes = r.I64In(0, s.env_steps, "episodes");
  s.updates = r.I64In(0, s.env_steps, "updates");
  s.last_checkpoint = r.I64In(0, s.env_steps, "last checkpoint step");
  const std::vector<double> rr = r.Doubles();
  if (rr.size() > static_cast<size_t>(kReturnWindow)) r.Fail("recent returns hold " + std::to_string(rr.size()) + " values, expected at most " + std::to_string(kReturnWindow));
  r.RequireFinite(rr.data(), rr.size(), "recent returns");
  s.recent_returns.assign(rr.begin(), rr.end());
  // Each log keeps at least its header line.
  s.episodes_csv_size = static_cast<std::uint64_t>(r.I64In(min_episodes_csv, 1'000'000'000'000'000, "episodes.csv size"));
  s.updates_csv_size = static_cast<std::uint64_t>(r.I64In(min_updates_csv, 1'000'000'000'000'000, "updates.csv size"));
  if (!r.AtEnd()) {
    r.ExpectTag("diagnostics");
    s.diagnostics_csv_size = static_cast<std::uint64_t>(
        r.I64In(min_diagnostics_csv, 1'000'000'000'000'000, "diagnostics.csv size"));
  }
  return s;
}

using Clock = std::chrono::steady_clock;

// Adds the time since `since` to `total` and moves `since` to now: one clock read per boundary.
void Lap(Clock::time_point& since, double& total) {
  const Clock::time_point now = Clock::now();
  total += std::chrono::duration<double>(now - since).count();
  since = now;
}

// NaN or inf in a loss poisons every later update without an error: stop at the first one.
void CheckFinite(const UpdateStats& u, const fs::path& run_dir, const LoopState& st) {
  std::vector<std::pair<const char*, double>> values = {
      {"policy loss", u.policy_loss}, {"value loss", u.value_loss}, {"entropy", u.entropy}};
  if (u.has_gail) {
    values.push_back({"discriminator loss", u.discriminator.loss});
    values.push_back({"gradient penalty", u.discriminator.gradient_penalty});
  }
  if (u.has_bc) values.push_back({"behavioral cloning loss", u.bc_loss});
  for (const auto& [name, v] : values) {
    if (!std::isfinite(v)) {
      throw Error(run_dir.string() + ": update " + std::to_string(st.updates) + " at step " +
                  std::to_string(st.env_steps) + ": the " + name +
                  " is not finite (NaN or inf); training stopped (check reward strengths, learning "
                  "rates and the environment's rewards)");
    }
  }
}

double MeanReturn(const std::deque<double>& r) {
  if (r.empty()) return std::nan("");
  return std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(r.size());
}

void CutTo(const fs::path& path, std::uint64_t size) {
  std::error_code ec;
  if (!fs::exists(path) || fs::file_size(path) < size)
    throw Error(path.string() + " is shorter than its checkpoint records; the run folder is damaged");
  fs::resize_file(path, size);
}

}  // namespace

void TuneMallocForTraining() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
}

fs::path PresetPath(const fs::path& data_dir, const std::string& task, const std::string& algo) {
  if (!IsAlgorithmName(algo))
    throw Error("unknown algorithm '" + algo + "' (expected " + AlgorithmNamesText() + ")");
  return data_dir / "hyperparameters" / (task + "-" + algo + ".yaml");
}

TrainResult Train(const TrainOptions& options, Environment& env, const Demonstrations* demos,
                  const fs::path& run_dir, const WarmStart& warm_start) {
  CheckValid(options, "hyperparameters");
  CheckValid(warm_start, "warm start");
  const int obs_size = env.observation_size();
  PpoTrainer trainer(options, obs_size, env.branch_sizes(), demos);
  fs::create_directories(run_dir / "checkpoints");

  std::string episode_header = "step,episode,return,length";
  for (const auto& s : trainer.signal_names()) episode_header += ",reward_" + s;
  const std::string update_header =
      "step,update,buffer,policy_loss,value_loss,entropy,approx_kl,clip_fraction,learning_rate,"
      "epsilon,beta,d_loss,d_gradient_penalty,d_accuracy_policy,d_accuracy_expert,d_mean_policy,"
      "d_mean_expert,bc_loss";
  // Beside updates.csv rather than in it, so that file and its readers stay as they were.
  std::string diagnostics_header =
      "step,update,adv_mean,adv_std,adv_positive,entropy_before,entropy_after,kl_before_after,"
      "entropy_drive";
  for (const auto& s : trainer.signal_names())
    for (const char* c : {"adv_mean", "adv_std", "adv_abs_mean", "return_mean", "value_mean",
                          "value_squared_error", "value_loss", "value_clipped", "entropy_drive"})
      diagnostics_header += std::string(",") + c + "_" + s;

  TrainResult result;
  LoopState st;
  const fs::path latest = LatestCheckpoint(run_dir);
  const fs::path episodes_path = run_dir / "episodes.csv", updates_path = run_dir / "updates.csv";
  const fs::path diagnostics_path = run_dir / "diagnostics.csv";
  if (!latest.empty()) {
    st = LoadCheckpoint(latest, trainer, static_cast<std::int64_t>(episode_header.size()) + 1,
                        static_cast<std::int64_t>(update_header.size()) + 1,
                        static_cast<std::int64_t>(diagnostics_header.size()) + 1);
    CutTo(episodes_path, st.episodes_csv_size);
    CutTo(updates_path, st.updates_csv_size);
    if (st.diagnostics_csv_size > 0) CutTo(diagnostics_path, st.diagnostics_csv_size);
    result.resumed = true;
  } else {
    WriteFileAtomic(run_dir / "config.yaml", TrainOptionsToYaml(options));
    if (warm_start.demos != nullptr)
      result.warm_start_loss = trainer.CloneBehavior(*warm_start.demos, warm_start.epochs,
                                                     warm_start.batch_size,
                                                     warm_start.learning_rate);
  }
  CsvLog episodes_csv(episodes_path, episode_header, latest.empty());
  CsvLog updates_csv(updates_path, update_header, latest.empty());
  // A checkpoint from before diagnostics.csv existed: the file starts again from here.
  CsvLog diagnostics_csv(diagnostics_path, diagnostics_header,
                         latest.empty() || st.diagnostics_csv_size == 0);
  // Wall-clock progress, kept across resumes (never cut): what the run's active training time
  // was, without the gaps between a kill and its resume.
  const fs::path timing_path = run_dir / "timing.csv";
  CsvLog timing_csv(timing_path, "unix_time_s,step,event", !fs::exists(timing_path));
  auto timing = [&](const char* event) {
    const double now = std::chrono::duration<double>(
                           std::chrono::system_clock::now().time_since_epoch()).count();
    char row[96];
    std::snprintf(row, sizeof row, "%.1f,%lld,%s", now, static_cast<long long>(st.env_steps), event);
    timing_csv.Row(row);
  };

  auto finish = [&](bool finished) {
    result.final_mean_return = MeanReturn(st.recent_returns);
    result.steps = st.env_steps;
    result.episodes = st.episodes;
    result.updates = st.updates;
    result.finished = finished;
    return result;
  };
  if (st.env_steps >= options.max_steps) return finish(true);

  timing("start");
  TrainTiming& tt = result.timing;
  const double cpu0 = ThreadCpuSeconds();
  const Clock::time_point t0 = Clock::now();
  Clock::time_point lap = t0;
  const std::int64_t start_steps = st.env_steps;
  const int horizon = options.time_horizon;
  Trajectory traj;
  std::vector<double> obs = env.Reset(trainer.rng());
  Lap(lap, tt.environment_s);
  double episode_return = 0;
  std::int64_t episode_length = 0;
  std::vector<double> episode_signals(trainer.signal_names().size(), 0.0);
  bool aborted = false;

  while (st.env_steps < options.max_steps) {
    lap = Clock::now();  // bookkeeping since the last lap is left to other_s()
    const std::vector<std::uint8_t> mask = env.ActionMask();
    double log_prob = 0;
    const std::vector<int> actions = trainer.Act(obs, mask, &log_prob);
    Lap(lap, tt.inference_s);
    StepResult sr = env.Step(actions);
    Lap(lap, tt.environment_s);
    if (static_cast<int>(sr.observation.size()) != obs_size)
      throw Error(env.name() + ": Step returned an observation of the wrong size");
    ++st.env_steps;
    traj.observations.insert(traj.observations.end(), obs.begin(), obs.end());
    traj.actions.insert(traj.actions.end(), actions.begin(), actions.end());
    traj.masks.insert(traj.masks.end(), mask.begin(), mask.end());
    traj.log_probs.push_back(log_prob);
    traj.rewards.push_back(sr.reward);
    episode_return += sr.reward;
    ++episode_length;
    const bool episode_end = sr.terminal || sr.truncated;

    // Cut the trajectory at time_horizon or at the episode's end (docs/algorithms.md §1.2).
    if (episode_end || traj.size() >= horizon) {
      traj.next_observation = sr.observation;
      traj.terminal = sr.terminal;
      lap = Clock::now();
      const std::vector<double> sums = trainer.ProcessTrajectory(traj);
      Lap(lap, tt.trajectory_s);
      for (size_t k = 0; k < sums.size(); ++k) episode_signals[k] += sums[k];
      traj.clear();
      if (trainer.ReadyToUpdate()) {
        const UpdateStats u = trainer.Update();
        Lap(lap, tt.update_s);
        ++st.updates;
        CheckFinite(u, run_dir, st);
        std::string row = std::to_string(st.env_steps) + "," + std::to_string(st.updates) + "," +
                          std::to_string(u.buffer) + "," + Num(u.policy_loss) + "," +
                          Num(u.value_loss) + "," + Num(u.entropy) + "," + Num(u.approx_kl) +
                          "," + Num(u.clip_fraction) + "," + Num(u.learning_rate) + "," +
                          Num(u.epsilon) + "," + Num(u.beta);
        if (u.has_gail) {
          const auto& d = u.discriminator;
          row += "," + Num(d.loss) + "," + Num(d.gradient_penalty) + "," + Num(d.accuracy_policy) +
                 "," + Num(d.accuracy_expert) + "," + Num(d.mean_d_policy) + "," +
                 Num(d.mean_d_expert);
        } else {
          row += ",,,,,,";
        }
        row += "," + (u.has_bc ? Num(u.bc_loss) : std::string());
        updates_csv.Row(row);
        const UpdateDiagnostics& dg = u.diagnostics;
        std::string drow = std::to_string(st.env_steps) + "," + std::to_string(st.updates);
        for (double v : {dg.adv_mean, dg.adv_std, dg.adv_positive, dg.entropy_before,
                         dg.entropy_after, dg.kl_before_after, dg.entropy_drive})
          drow += "," + Num(v);
        for (const SignalDiagnostics& d : dg.signals)
          for (double v : {d.adv_mean, d.adv_std, d.adv_abs_mean, d.return_mean, d.value_mean,
                           d.value_squared_error, d.value_loss, d.value_clipped, d.entropy_drive})
            drow += "," + Num(v);
        diagnostics_csv.Row(drow);
      }
    }

    if (episode_end) {
      ++st.episodes;
      if (!std::isfinite(episode_return)) {
        throw Error(run_dir.string() + ": episode " + std::to_string(st.episodes) + " at step " +
                    std::to_string(st.env_steps) + ": the return is not finite; training stopped");
      }
      std::string row = std::to_string(st.env_steps) + "," + std::to_string(st.episodes) + "," +
                        Num(episode_return) + "," + std::to_string(episode_length);
      for (double s : episode_signals) row += "," + Num(s);
      episodes_csv.Row(row);
      st.recent_returns.push_back(episode_return);
      if (st.recent_returns.size() > kReturnWindow) st.recent_returns.pop_front();
      episode_return = 0;
      episode_length = 0;
      std::fill(episode_signals.begin(), episode_signals.end(), 0.0);
      // Checkpoints are taken between episodes, where the whole state is the trainer's.
      if (st.env_steps - st.last_checkpoint >= options.checkpoint_interval &&
          st.env_steps < options.max_steps) {
        st.last_checkpoint = st.env_steps;
        st.episodes_csv_size = episodes_csv.size();
        st.updates_csv_size = updates_csv.size();
        st.diagnostics_csv_size = diagnostics_csv.size();
        SaveCheckpoint(run_dir, trainer, st, options.keep_checkpoints, options.keep_checkpoints_at,
                       options.keep_checkpoint_every);
        timing("checkpoint");
      }
      lap = Clock::now();
      obs = env.Reset(trainer.rng());
      Lap(lap, tt.environment_s);
    } else {
      obs = std::move(sr.observation);
    }
    if (options.abort_after_steps > 0 && st.env_steps >= options.abort_after_steps) {
      aborted = true;
      break;
    }
  }

  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  tt.seconds = seconds;
  tt.cpu_seconds = ThreadCpuSeconds() - cpu0;
  result.env_steps_per_s = seconds > 0 ? static_cast<double>(st.env_steps - start_steps) / seconds : 0;
  if (aborted) return finish(false);
  // Final checkpoint: the run is complete; a later call returns at once.
  st.last_checkpoint = st.env_steps;
  st.episodes_csv_size = episodes_csv.size();
  st.updates_csv_size = updates_csv.size();
  st.diagnostics_csv_size = diagnostics_csv.size();
  SaveCheckpoint(run_dir, trainer, st, options.keep_checkpoints, options.keep_checkpoints_at,
                 options.keep_checkpoint_every);
  timing("end");
  return finish(true);
}

}  // namespace rb
