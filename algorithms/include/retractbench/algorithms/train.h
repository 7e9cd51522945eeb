#pragma once
// The training entry point the CLI calls: runs PPO (with GAIL/BC if configured) on an
// environment, writes metrics and checkpoints into a run folder, and resumes from the folder's
// latest checkpoint if there is one.
//
// Run folder:
//   config.yaml            the resolved hyperparameters
//   episodes.csv           step,episode,return,length,reward_<signal>...   (one row per episode;
//                          reward_<signal> is the episode's strength-scaled signal reward)
//   updates.csv            step,update,buffer,policy_loss,value_loss,entropy,approx_kl,
//                          clip_fraction,learning_rate,epsilon,beta,d_loss,d_gradient_penalty,
//                          d_accuracy_policy,d_accuracy_expert,d_mean_policy,d_mean_expert,bc_loss
//   diagnostics.csv        step,update, then what the update was fed and did (UpdateDiagnostics,
//                          ppo.h): adv_mean,adv_std,adv_positive,entropy_before,entropy_after,
//                          kl_before_after,entropy_drive, and per signal <column>_<signal> for
//                          adv_mean,adv_std,adv_abs_mean,return_mean,value_mean,
//                          value_squared_error,value_loss,value_clipped,entropy_drive
//   checkpoints/step-<env steps, 12 digits>.ckpt
//   timing.csv             unix_time_s,step,event: "start" when a session starts training (at
//                          the resumed step), "checkpoint" after each checkpoint, "end" at
//                          max_steps. Appended across resumes, never cut: the one file that
//                          differs between identical runs (it is wall-clock time).
// CSV rows are appended and flushed as they happen; a checkpoint records each CSV's length,
// and resuming cuts rows written after it, so a killed and resumed run has the same files as
// an uninterrupted one.
#include <cstdint>
#include <filesystem>
#include <string>

#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/algorithms/environment.h"
#include "retractbench/algorithms/options.h"

namespace rb {

// Where this session's training loop spent its time, read from steady_clock at coarse
// boundaries only (around each environment call, action, trajectory chunk and update), so the
// measurement costs a few clock reads per step. Seconds; the parts sum to at most `seconds`.
struct TrainTiming {
  double seconds = 0;             // wall time of the loop (what env_steps_per_s divides by)
  double cpu_seconds = 0;         // the training thread's CPU time over the same span
  double environment_s = 0;       // Environment::Step and Reset: the task and its physics
  double inference_s = 0;         // PpoTrainer::Act: actor forward pass and sampling
  double trajectory_s = 0;        // ProcessTrajectory: critic values, GAIL rewards, GAE
  double update_s = 0;            // Update: PPO epochs, discriminator steps, BC
  // The rest (buffers, CSV rows, checkpoints): seconds minus the four parts above.
  double other_s() const { return seconds - environment_s - inference_s - trajectory_s - update_s; }
};

struct TrainResult {
  double final_mean_return = 0;  // mean return of the last 20 episodes (NaN if none)
  std::int64_t steps = 0;        // environment steps of the whole run
  std::int64_t episodes = 0;
  std::int64_t updates = 0;
  double env_steps_per_s = 0;    // this session's steps over its wall time, updates included
  TrainTiming timing;            // this session's time split
  double warm_start_loss = 0;    // mean cross-entropy of the warm start's last epoch (0: none)
  bool resumed = false;          // started from a checkpoint
  bool finished = false;         // reached max_steps (false if aborted by abort_after_steps)
};

// Behaviour cloning of the actor before the first step of a fresh run (never on resume): a
// warm start for benchmarks that need a policy past the approach from the first step. Plain
// supervised cross-entropy on `demos` with its own Adam, which is then discarded; PPO's
// optimisers, the critic and the discriminator start as they would without it.
struct WarmStart {
  const Demonstrations* demos = nullptr;  // state-action pairs to clone; null: no warm start
  int epochs = 30;                        // passes over demos
  int batch_size = 256;                   // [samples]; a smaller remainder is dropped
  double learning_rate = 1e-3;            // Adam, constant

  bool IsValid(std::string* why) const;  // demos may be null
};

// Trains for options.max_steps environment steps. `demos` is needed for GAIL/BC (else may be
// null); `warm_start` clones an actor first on a fresh run (not recorded in config.yaml; the
// checkpoints carry its result). Throws rb::Error for bad input (sizes, a corrupt or
// mismatched checkpoint).
TrainResult Train(const TrainOptions& options, Environment& env, const Demonstrations* demos,
                  const std::filesystem::path& run_dir, const WarmStart& warm_start = {});

// Process-wide glibc malloc tuning for training executables (call once from main). Without it
// glibc trims and regrows the heap around every minibatch's temporaries, and training spends a
// third of its time in brk() and page faults (measured: GAIL 4.5k -> 13k env steps/s).
void TuneMallocForTraining();

// The preset for a validation task and algorithm: data/hyperparameters/<task>-<algo>.yaml under
// `data_dir` (algo: ppo | gail).
std::filesystem::path PresetPath(const std::filesystem::path& data_dir, const std::string& task,
                                 const std::string& algo);

}  // namespace rb
