#pragma once
// Display order of algorithms: "ppo" (the paper's baseline) first, the rest alphabetically, so
// every figure, key and table lists PPO before GAIL as the paper does. Suite variants named
// "ppo-..." follow ppo before the rest (a prefix sorts first, so "gail" precedes "gail-...").
#include <string>

namespace rb {

struct AlgoOrder {
  bool operator()(const std::string& a, const std::string& b) const {
    if (a == b) return false;
    const bool pa = a == "ppo" || a.starts_with("ppo-"), pb = b == "ppo" || b.starts_with("ppo-");
    if (pa != pb) return pa;
    return a < b;
  }
};

}  // namespace rb
