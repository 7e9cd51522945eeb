#pragma once
// The learning algorithms by name, as the CLI, suite files, hyperparameter presets
// (data/hyperparameters/<task>-<algo>.yaml) and run manifests spell them. The one list: an
// algorithm added to the trainer is added here (docs/ARCHITECTURE.md).
#include <array>
#include <string>
#include <string_view>

namespace rb {

inline constexpr std::array<std::string_view, 2> kAlgorithmNames = {"ppo", "gail"};

bool IsAlgorithmName(std::string_view name);
// The names for messages: "ppo or gail".
std::string AlgorithmNamesText();
// Throws rb::Error "<where>: expected ppo or gail, got '<name>'" unless IsAlgorithmName(name).
void CheckAlgorithmName(const std::string& name, const std::string& where);

}  // namespace rb
