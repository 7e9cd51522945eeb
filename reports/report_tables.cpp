#include "report_tables.h"

#include <algorithm>
#include <cmath>

#include "retractbench/reports/bootstrap.h"
#include "retractbench/reports/csv.h"

namespace rb {
namespace {

// Steps in millions ("1.24M"), or thousands ("19.8k") for runs under a million steps, where
// millions would round every bin to the same number.
std::string Steps(std::optional<double> steps, std::int64_t total) {
  if (!steps) return "not reached";
  return total >= 1'000'000 ? FormatFixed(*steps / 1e6, 2) + "M" : FormatFixed(*steps / 1e3, 1) + "k";
}

std::vector<double> CountedExposures(const EvaluationRecord& e) {
  std::vector<double> v;
  for (const StartRecord& s : e.per_start) v.push_back(s.CountedExposure());
  return v;
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / v.size();
}

}  // namespace

std::string StepsCell(std::optional<double> steps, std::int64_t total) { return Steps(steps, total); }
double MeanOf(const std::vector<double>& v) { return Mean(v); }

std::optional<double> LateSuccessShare(const RunRecord& r) {
  int late = 0, successes = 0;
  for (const EpisodeRecord& e : r.episodes) {
    if (static_cast<double>(e.step) <= 0.75 * static_cast<double>(r.steps)) continue;
    ++late;
    successes += r.Succeeded(e);
  }
  if (late == 0) return std::nullopt;
  return static_cast<double>(successes) / late;
}

Table AteTable(const Context& c) {
  Table t;
  t.name = "ate";
  t.caption = "Average tumour exposure (ATE) over the " + std::to_string(c.outline.nx * c.outline.ny) +
              "-start grid, evaluated on the training backend";
  t.columns = {"Backend", "Algorithm", "Seeds", "ATE", "95% CI low", "95% CI high",
               "Paper ATE (sim)", "Paper ATE (real)", "Success rate", "Tear rate", "TE at p_T",
               "Episodes at p_T"};
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) {
      std::vector<std::vector<double>> groups;
      std::vector<double> success, tear;
      double at_target_sum = 0;
      int at_target = 0, episodes = 0;
      for (const RunRecord* r : runs) {
        auto it = r->evaluations.find(backend);
        if (it == r->evaluations.end()) continue;
        groups.push_back(CountedExposures(it->second));
        success.push_back(it->second.success_rate);
        tear.push_back(it->second.tear_rate);
        for (const StartRecord& s : it->second.per_start) {
          ++episodes;
          if (!s.success || !s.exposure) continue;
          ++at_target;
          at_target_sum += *s.exposure;
        }
      }
      if (groups.empty()) continue;
      const Interval ci = BootstrapMean(groups, c.options.bootstrap);
      auto paper = c.options.paper_ate.find(algo);
      const bool has_paper = paper != c.options.paper_ate.end();
      t.rows.push_back({backend, algo, std::to_string(groups.size()), FormatFixed(ci.estimate, 3),
                        FormatFixed(ci.low, 3), FormatFixed(ci.high, 3),
                        has_paper ? FormatFixed(paper->second.simulation, 2) : "",
                        has_paper ? FormatFixed(paper->second.real, 2) : "",
                        FormatFixed(Mean(success), 3), FormatFixed(Mean(tear), 3),
                        at_target > 0 ? FormatFixed(at_target_sum / at_target, 3) : "",
                        std::to_string(at_target) + " of " + std::to_string(episodes)});
    }
  }
  const BootstrapOptions& b = c.options.bootstrap;
  t.notes = "TE of an unsuccessful episode counts 0. ATE is the mean over seeds and starts. "
            "TE at p_T is the other reading of the paper's \"we evaluate TE each time the EE "
            "reaches p_T\": the mean TE over the episodes that reached p_T (all seeds and starts "
            "pooled; empty if none did), beside their count, so ATE = TE at p_T x the share at "
            "p_T. The " +
            FormatNumber(b.confidence * 100) + "% interval is a percentile bootstrap with " +
            std::to_string(b.resamples) + " resamples (seed " + std::to_string(b.seed) +
            ") drawing seeds with replacement, then starts with replacement within each seed. "
            "Paper: Pore et al. 2021, simulation and real phantom.";
  return t;
}

Table SelectionTable(const Context& c) {
  Table t;
  t.name = "selection";
  t.caption = "The final policy and the checkpoint chosen on the validation starts, ATE over the " +
              std::to_string(c.outline.nx * c.outline.ny) + "-start grid on the training backend";
  t.columns = {"Backend", "Algorithm", "Seeds", "Final policy ATE [95% CI]", "Selected checkpoint ATE [95% CI]",
               "Difference [95% CI]", "Selected at (per seed)", "Validation ATE of the selected (per seed)"};
  auto cell = [](const Interval& i) {
    return FormatFixed(i.estimate, 3) + " [" + FormatFixed(i.low, 3) + ", " + FormatFixed(i.high, 3) + "]";
  };
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) {
      std::vector<std::vector<double>> final_ate, selected_ate;
      std::string steps, validation;
      for (const RunRecord* r : runs) {
        auto f = r->evaluations.find(backend);
        auto s = r->selected_evaluations.find(backend);
        if (f == r->evaluations.end() || s == r->selected_evaluations.end() || !r->selected_step) continue;
        final_ate.push_back(CountedExposures(f->second));
        selected_ate.push_back(CountedExposures(s->second));
        steps += (steps.empty() ? "" : ", ") + StepsCell(static_cast<double>(*r->selected_step), r->steps);
        validation += (validation.empty() ? "" : ", ") + FormatFixed(r->selected_validation_ate, 3);
      }
      if (final_ate.empty()) continue;
      const BootstrapOptions& b = c.options.bootstrap;
      t.rows.push_back({backend, algo, std::to_string(final_ate.size()), cell(BootstrapMean(final_ate, b)),
                        cell(BootstrapMean(selected_ate, b)),
                        cell(BootstrapDifference(selected_ate, final_ate, b)), steps, validation});
    }
  }
  t.notes = "A declared protocol beside the paper's final policy (docs/suite.md, \"Checkpoint "
            "selection\"): the first checkpoint of each checkpoint_every-step interval and the final "
            "one were evaluated on the validation starts, and the one with the highest "
            "validation ATE (ties: the later) on the evaluation grid, with the final policy's "
            "sampling seeds. ATE and intervals as in the ATE table; the difference is selected "
            "minus final, the two resampled independently.";
  return t;
}

Table SampleEfficiencyTable(const Context& c,
                            const Curves& curves) {
  Table t;
  t.name = "sample_efficiency";
  t.caption = "Sample efficiency: steps at which the mean learning curve first reaches a level";
  t.columns = {"Backend", "Algorithm", "Seeds"};
  for (double level : c.options.reward_levels) t.columns.push_back("Steps to " + FormatNumber(level));
  t.columns.push_back("Final reward");
  t.columns.push_back("Separates from " + c.options.baseline_algo + " at");
  for (const auto& [backend, by_algo] : curves) {
    auto base = by_algo.find(c.options.baseline_algo);
    for (const auto& [algo, curve] : by_algo) {
      std::vector<std::string> row = {backend, algo, std::to_string(curve.seeds)};
      for (double level : c.options.reward_levels) row.push_back(Steps(FirstReach(curve, level), c.total_steps));
      row.push_back(curve.mean.empty() ? "" : FormatFixed(curve.mean.back(), 3));
      if (algo == c.options.baseline_algo || base == by_algo.end()) {
        row.push_back("");
      } else {
        const auto s = SeparationStep(curve, base->second, c.options.separation_margin);
        row.push_back(s ? Steps(s, c.total_steps) : "never");
      }
      t.rows.push_back(row);
    }
  }
  t.notes = "Normalised reward = raw extrinsic episode return / the task's maximum episode length "
            "(the paper's cumulative reward normalised to [-1, 0]: an episode that never grasps "
            "scores below -0.5, one that ends at p_T early scores near 0); curves are means over seeds in " +
            std::to_string(c.options.curves.bins) +
            " equal step bins, steps given at bin centres (M: millions, k: thousands). A level is reached at the "
            "first bin whose mean is at or above it. An algorithm separates from " +
            c.options.baseline_algo + " at the first bin from which, to the end of training, its "
            "mean stays above " + c.options.baseline_algo + "'s maximum over seeds by more than " +
            FormatNumber(c.options.separation_margin) + ". "
            "Final reward: the last bin's mean.";
  return t;
}

Table TransferTable(const Context& c) {
  Table t;
  t.name = "transfer";
  t.caption = "Transfer matrix: ATE by training backend (rows) and evaluation backend (columns)";
  t.columns = {"Algorithm", "Trained on"};
  for (const std::string& e : c.eval_backends) t.columns.push_back("ATE on " + e);
  std::set<std::string, AlgoOrder> algos;
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) algos.insert(algo);
  }
  for (const std::string& algo : algos) {
    for (const auto& [backend, by_algo] : c.groups) {
      auto it = by_algo.find(algo);
      if (it == by_algo.end()) continue;
      std::vector<std::string> row = {algo, backend};
      for (const std::string& eval : c.eval_backends) {
        std::vector<std::vector<double>> groups;
        for (const RunRecord* r : it->second) {
          auto e = r->evaluations.find(eval);
          if (e != r->evaluations.end()) groups.push_back(CountedExposures(e->second));
        }
        if (groups.empty()) {
          row.push_back("");
          continue;
        }
        const Interval ci = BootstrapMean(groups, c.options.bootstrap);
        row.push_back(FormatFixed(ci.estimate, 3) + " [" + FormatFixed(ci.low, 3) + ", " +
                      FormatFixed(ci.high, 3) + "]");
      }
      t.rows.push_back(row);
    }
  }
  t.notes = "Each cell: ATE over seeds and starts [95% bootstrap interval, as in the ATE table]. "
            "The diagonal is the ATE table; off-diagonal cells are policies evaluated on a "
            "backend they were not trained on. Empty: no such evaluation.";
  return t;
}

namespace {
std::optional<double> StepsPerSecond(const RunRecord& r) {
  const auto wall = r.WallSeconds();
  if (!wall || *wall <= 0) return std::nullopt;
  return static_cast<double>(r.steps) / *wall;
}
}  // namespace

Table SpeedTable(const Context& c) {
  Table t;
  t.name = "speed";
  t.caption = "Training speed per backend and algorithm";
  t.columns = {"Backend", "Algorithm", "Runs", "Steps per run", "Mean wall time (h)",
               "Mean steps/s", "Mean training time (h)", "Mean training steps/s"};
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) {
      std::vector<double> rate, hours, active_rate, active_hours;
      std::int64_t steps = 0;
      // External policies trained elsewhere: their wall time is the evaluation's, not training.
      if (std::all_of(runs.begin(), runs.end(), [](const RunRecord* r) { return r->external; })) continue;
      for (const RunRecord* r : runs) {
        if (r->external) continue;
        steps = std::max(steps, r->steps);
        if (auto s = StepsPerSecond(*r)) {
          rate.push_back(*s);
          hours.push_back(*r->WallSeconds() / 3600);
        }
        if (r->active_seconds && *r->active_seconds > 0) {
          // A partial timing.csv still gives a rate; only a complete one gives the time.
          if (r->timing_complete) active_hours.push_back(*r->active_seconds / 3600);
          active_rate.push_back(r->active_steps / *r->active_seconds);
        }
      }
      t.rows.push_back({backend, algo, std::to_string(runs.size()), std::to_string(steps),
                        FormatFixed(Mean(hours), 2), FormatFixed(Mean(rate), 0),
                        FormatFixed(Mean(active_hours), 2), FormatFixed(Mean(active_rate), 0)});
    }
  }
  t.notes = "Steps/s = the manifest's steps / (end_time - start_time): wall time of the whole "
            "job including evaluation, and, for a job that was killed and resumed, the time it "
            "was not running; one-second resolution; empty without end_time. Training time and "
            "training steps/s come from timing.csv: each session's span from its start to its "
            "last checkpoint, summed (updates and checkpoints included, evaluation and the gaps "
            "between sessions not); the time only from runs whose timing.csv covers all of "
            "training (from step 0 to its end), the rate from every run that has one; empty "
            "without.";
  return t;
}

Table SuiteTimeTable(const Context& c) {
  Table t;
  t.name = "suite_time";
  t.caption = "The whole suite on its machine: from the first job's start to the last job's end";
  t.columns = {"Runs", "Finished", "Total steps", "Machine", "First start (UTC)", "Last end (UTC)",
               "Span (h)", "Steps/s over the span", "Job wall time, summed (h)"};
  std::int64_t steps = 0, finished = 0, suite_runs = 0;
  std::set<std::string> machines;
  const RunRecord *first = nullptr, *last = nullptr;
  bool all_ended = true;
  double job_seconds = 0;
  // LoadRun has checked every time, so no message here can name a bad one.
  auto utc = [](const std::string& time) { return ParseUtcTime(time, "manifest"); };
  for (const RunRecord& r : c.runs) {
    if (r.external) continue;  // evaluated outside the suite's run, at any time
    ++suite_runs;
    steps += r.steps;
    finished += r.finished;
    machines.insert(r.machine.empty() ? "unknown" : r.machine);
    if (!first || utc(r.start_time) < utc(first->start_time)) first = &r;
    if (const auto wall = r.WallSeconds()) {
      job_seconds += *wall;
      if (!last || utc(r.end_time) > utc(last->end_time)) last = &r;
    } else {
      all_ended = false;
    }
  }
  std::string end, span, rate, summed;
  if (first && last && all_ended) {
    const double s = utc(last->end_time) - utc(first->start_time);
    end = last->end_time;
    span = FormatFixed(s / 3600, 2);
    if (s > 0) rate = FormatFixed(static_cast<double>(steps) / s, 0);
    summed = FormatFixed(job_seconds / 3600, 2);
  }
  t.rows.push_back({std::to_string(suite_runs), std::to_string(finished), std::to_string(steps),
                    machines.size() == 1 ? *machines.begin()
                                         : "mixed (" + std::to_string(machines.size()) + " machines)",
                    first ? first->start_time : "", end, span, rate, summed});
  t.notes = "From the manifests of the suite's runs (external policies left out): total steps is the sum of their steps (planned steps, for an "
            "unfinished run); the times are start_time and end_time. The span counts everything "
            "between the first start and the last end: evaluations, the time workers waited for a "
            "job, and "
            "any time the suite was not running (a kill before a resume). Steps/s over the span "
            "is the suite's throughput with all its workers; the summed job wall time over the "
            "span is how many jobs ran at once on average. Empty while a run has no end_time.";
  return t;
}

// Wall-clock time is left to the speed and suite_time tables: everything else in the report is a
// function of the run files, so a killed-and-resumed suite reports the same as an uninterrupted one.
Table RunsTable(const Context& c) {
  Table t;
  t.name = "runs";
  t.caption = "Run folders in this report";
  t.columns = {"Run", "Backend", "Algorithm", "Seed", "Steps", "Episodes", "Extrinsic strength",
               "Finished", "Evaluated on"};
  for (const RunRecord& r : c.runs) {
    std::string evals;
    for (const auto& [b, e] : r.evaluations) evals += (evals.empty() ? "" : " ") + b;
    t.rows.push_back({r.name, r.backend, r.algo, std::to_string(r.seed), std::to_string(r.steps),
                      std::to_string(r.episodes.size()), FormatNumber(r.extrinsic_strength),
                      r.finished ? "yes" : "no", evals});
  }
  return t;
}

Table TrainingTable(const Context& c) {
  Table t;
  t.name = "training";
  t.caption = "What each run met in training: successful episodes, and for GAIL the discriminator";
  t.notes = "A training episode succeeds when it ends before the task's longest episode (reaching "
            "p_T with the fat grasped is the task's only terminal state). Last quarter: episodes "
            "and updates after 3/4 of the run's steps. Discriminator accuracy: the share of the "
            "update's policy samples it scores below 0.5 / expert samples it scores above 0.5 "
            "(updates.csv), meaned over the last quarter's updates (0.5 / 0.5: it cannot tell "
            "them apart).";
  t.columns = {"Run", "Successful episodes", "First success at", "Success share, last quarter",
               "Discriminator accuracy, last quarter (policy / expert)"};
  for (const RunRecord& r : c.runs) {
    int successes = 0, late = 0, late_successes = 0;
    std::optional<double> first;
    const double quarter = 0.75 * static_cast<double>(r.steps);
    for (const EpisodeRecord& e : r.episodes) {
      const bool ok = r.Succeeded(e);
      successes += ok;
      if (ok && !first) first = static_cast<double>(e.step);
      if (static_cast<double>(e.step) > quarter) {
        ++late;
        late_successes += ok;
      }
    }
    std::vector<double> policy, expert;
    for (const UpdateRecord& u : r.updates) {
      if (static_cast<double>(u.step) <= quarter) continue;
      if (u.d_accuracy_policy) policy.push_back(*u.d_accuracy_policy);
      if (u.d_accuracy_expert) expert.push_back(*u.d_accuracy_expert);
    }
    const std::string discriminator =
        policy.empty() || expert.empty() ? "" : FormatFixed(Mean(policy), 2) + " / " + FormatFixed(Mean(expert), 2);
    t.rows.push_back({r.name, std::to_string(successes), first ? Steps(first, r.steps) : "never",
                      late > 0 ? FormatFixed(static_cast<double>(late_successes) / late, 3) : "",
                      discriminator});
  }
  return t;
}

namespace {
// Is grid start (ix, iy) over the third of the fat nearest its attached edge?
bool NearAttachment(const SceneOutline& o, int ix, int iy) {
  const auto p = o.GridPoint(ix, iy);
  const double wx = o.fat_x_mm[1] - o.fat_x_mm[0], wy = o.fat_y_mm[1] - o.fat_y_mm[0];
  const double tol = 1e-9;
  if (o.attachment == "x_min") return p[0] - o.fat_x_mm[0] <= wx / 3 + tol;
  if (o.attachment == "x_max") return o.fat_x_mm[1] - p[0] <= wx / 3 + tol;
  if (o.attachment == "y_min") return p[1] - o.fat_y_mm[0] <= wy / 3 + tol;
  return o.fat_y_mm[1] - p[1] <= wy / 3 + tol;
}
}  // namespace

Table GraspTable(const Context& c) {
  Table t;
  t.name = "grasp";
  t.caption = "Where the policies grasp: horizontal distance from the first grasp to the tumour "
              "centre (mm), evaluated on the training backend";
  t.notes = "Means over seeds and grid starts of the episodes that grasped. 'Near the attachment': "
            "the starts over the third of the fat nearest its attached edge; 'elsewhere': the "
            "rest. The paper (Sec. V-A): started above the attachment, PPO grasps near it and "
            "exposes little; GAIL grasps near the tumour from every start.";
  t.columns = {"Backend", "Algorithm", "Seeds", "Grasp rate", "All starts", "Near the attachment",
               "Elsewhere"};
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) {
      std::vector<double> all, near, rest;
      int starts = 0, seeds = 0;
      for (const RunRecord* r : runs) {
        auto it = r->evaluations.find(backend);
        if (it == r->evaluations.end()) continue;
        ++seeds;
        const auto& per = it->second.per_start;
        for (size_t i = 0; i < per.size(); ++i) {
          ++starts;
          if (!per[i].grasp_to_tumour_mm) continue;
          const double g = *per[i].grasp_to_tumour_mm;
          all.push_back(g);
          const int ix = static_cast<int>(i % c.outline.nx), iy = static_cast<int>(i / c.outline.nx);
          (NearAttachment(c.outline, ix, iy) ? near : rest).push_back(g);
        }
      }
      if (seeds == 0) continue;
      t.rows.push_back({backend, algo, std::to_string(seeds),
                        FormatFixed(static_cast<double>(all.size()) / starts, 3),
                        FormatFixed(Mean(all), 1), FormatFixed(Mean(near), 1),
                        FormatFixed(Mean(rest), 1)});
    }
  }
  return t;
}

Table EvaluationsTable(const Context& c) {
  Table t;
  t.name = "evaluations";
  t.caption = "Every evaluation of every run: the seeds behind the ATE and transfer tables";
  t.notes = "One row per run and evaluation backend (evaluation-BACKEND.json). ATE: mean TE over "
            "the grid, an unsuccessful start counting 0. TE of successes: their mean TE. Grasp "
            "to tumour: mean horizontal distance from the first grasp to the tumour centre over "
            "the starts that grasped.";
  t.columns = {"Run", "Evaluated on", "Starts", "ATE", "Successes", "TE of successes", "Tear rate",
               "Grasp rate", "Grasp to tumour (mm)"};
  for (const RunRecord& r : c.runs) {
    for (const auto& [backend, e] : r.evaluations) {
      std::vector<double> counted, success_te, grasp;
      int successes = 0, tears = 0;
      for (const StartRecord& s : e.per_start) {
        counted.push_back(s.CountedExposure());
        if (s.success) {
          ++successes;
          if (s.exposure) success_te.push_back(*s.exposure);
        }
        tears += s.tear;
        if (s.grasp_to_tumour_mm) grasp.push_back(*s.grasp_to_tumour_mm);
      }
      const double n = static_cast<double>(e.per_start.size());
      t.rows.push_back({r.name, backend, std::to_string(e.per_start.size()), FormatFixed(Mean(counted), 3),
                        std::to_string(successes), FormatFixed(Mean(success_te), 3),
                        FormatFixed(tears / n, 3), FormatFixed(grasp.size() / n, 3),
                        FormatFixed(Mean(grasp), 1)});
    }
  }
  return t;
}

Table PolicyFieldTable(const Context& c) {
  Table t;
  t.name = "policy_fields";
  t.caption = "Where the trained policies move the tip on the y = 0 slice (policy_field.csv of each run)";
  t.notes = "Share of the slice's grid points at which the policy's expected motion heads for the "
            "reward's goal (cosine > 0.5): the tumour centre q with the gripper open, the target p_T "
            "with it closed. Mean over seeds, each seed's value in brackets.";
  t.columns = {"Backend", "Algorithm", "Seeds", "Open: towards q", "Closed: towards p_T"};
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) {
      std::vector<double> open, closed;
      for (const RunRecord* r : runs) {
        if (!r->policy_field) continue;
        open.push_back(r->policy_field->open_toward_goal);
        closed.push_back(r->policy_field->grasped_toward_goal);
      }
      if (open.empty()) continue;
      auto cell = [](const std::vector<double>& v) {
        std::string each;
        for (double x : v) each += (each.empty() ? "" : ", ") + FormatFixed(x, 2);
        return FormatFixed(Mean(v), 2) + " (" + each + ")";
      };
      t.rows.push_back({backend, algo, std::to_string(open.size()), cell(open), cell(closed)});
    }
  }
  return t;
}

}  // namespace rb
