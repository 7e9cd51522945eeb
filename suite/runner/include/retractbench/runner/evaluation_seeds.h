#pragma once
// The suite's one rule for the sampling seeds of a trained policy's evaluation
// (docs/experiments.md, "Seeds"), and who wrote an evaluation file.
//
// Training seed s owns the block starting at B(s) = 1'000'003 (s + 1); grid episode i of an
// evaluation starting at seed S uses S + i (EvaluateGrid), so with at most 1000 starts per grid
// and 100 repetitions no two evaluations of a suite share a seed:
//   test grid, repetition r:        B(s) + 1000 r
//   validation grid, repetition r:  B(s) + 500'000 + 1000 r   (half-way between two blocks)
//   the Fig. 3 frames episode:      B(s) - 1
#include <cstdint>
#include <filesystem>

namespace rb {

enum class EvaluationGrid { kTest, kValidation, kFrames };

// The first sampling seed of repetition `repetition` of the evaluation of training seed
// `train_seed` on `grid` (kFrames: one episode, repetition 0).
std::uint64_t EvaluationSeed(std::uint64_t train_seed, EvaluationGrid grid, int repetition = 0);

// True if `evaluation_file` (an evaluation-BACKEND.json or validation-BACKEND.json) in a run
// folder is the suite's: its "written_by" is "suite", or -- files written before that key
// existed -- it has none and the folder's manifest says the suite ran it ("command": "suite").
// A missing file is nobody's (false).
bool WrittenBySuite(const std::filesystem::path& evaluation_file);

}  // namespace rb
