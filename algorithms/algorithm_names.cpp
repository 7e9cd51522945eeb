#include "retractbench/algorithms/algorithm_names.h"

#include <algorithm>

#include "retractbench/common/error.h"

namespace rb {

bool IsAlgorithmName(std::string_view name) {
  return std::find(kAlgorithmNames.begin(), kAlgorithmNames.end(), name) != kAlgorithmNames.end();
}

std::string AlgorithmNamesText() {
  std::string text;
  for (size_t i = 0; i < kAlgorithmNames.size(); ++i) {
    if (i > 0) text += i + 1 == kAlgorithmNames.size() ? " or " : ", ";
    text += kAlgorithmNames[i];
  }
  return text;
}

void CheckAlgorithmName(const std::string& name, const std::string& where) {
  if (!IsAlgorithmName(name)) {
    throw Error(where + ": expected " + AlgorithmNamesText() + ", got '" + name + "'");
  }
}

}  // namespace rb
