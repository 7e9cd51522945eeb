#include "retractbench/testing/fake_runs.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/random.h"
#include "retractbench/reports/csv.h"
#include "retractbench/reports/runs.h"
#include "retractbench/common/validate.h"
#include "retractbench/common/names.h"

namespace rb {

bool FakeRunsOptions::IsValid(std::string* why) const {
  using valid::That;
  for (const std::string& b : backends)
    if (!That(why, IsValidName(b), "backends", "names of [a-z0-9_-], got \"" + ShownText(b) + "\"")) return false;
  for (const std::string& a : algos)
    if (!That(why, IsValidName(a), "algos", "names of [a-z0-9_-], got \"" + ShownText(a) + "\"")) return false;
  return That(why, !backends.empty(), "backends", "at least one") &&
         That(why, !algos.empty(), "algos", "at least one") &&
         valid::InRange(why, "seeds", seeds, 1, 1000) &&
         valid::InRange<std::int64_t>(why, "episode_length", episode_length, 1, 1'000'000) &&
         valid::InRange<std::int64_t>(why, "steps", steps, episode_length, 1'000'000'000'000) &&
         valid::InRange(why, "gail_extrinsic_strength", gail_extrinsic_strength, 1e-9, 1e9);
}
namespace fs = std::filesystem;
using nlohmann::json;
namespace {

double Sigmoid(double x) { return 1 / (1 + std::exp(-x)); }

double Gaussian(SplitMix64& rng) {  // Box-Muller; std::normal_distribution differs by library
  const double u = std::max(rng.Uniform(), 1e-300), v = rng.Uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

// Mean normalised reward at `m` million steps (of a 4M-step run): the paper's story, PPO
// grasping by ~2.5M and retracting ~1M later, GAIL separating near 1M.
double TrueCurve(const std::string& algo, double m) {
  if (algo == "ppo") return -0.85 + 0.35 * Sigmoid((m - 2.3) / 0.2) + 0.3 * Sigmoid((m - 3.4) / 0.2);
  return -0.85 + 0.35 * Sigmoid((m - 0.9) / 0.15) + 0.35 * Sigmoid((m - 1.6) / 0.3);
}

std::string Iso(std::int64_t t) {
  const std::time_t tt = static_cast<std::time_t>(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// --- a minimal PNG writer (stored deflate blocks), enough for a test montage ---
std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}
void Be32(std::string& s, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void Chunk(std::string& png, const std::string& type, const std::string& data) {
  Be32(png, static_cast<std::uint32_t>(data.size()));
  png += type + data;
  Be32(png, Crc32(type + data));
}
std::string Png(int w, int h, const std::string& rgb_rows) {  // rows with filter byte 0
  std::string png = "\x89PNG\r\n\x1a\n", ihdr, z = "\x78\x01";
  Be32(ihdr, w);
  Be32(ihdr, h);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);
  Chunk(png, "IHDR", ihdr);
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : rgb_rows) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  for (size_t pos = 0; pos < rgb_rows.size() || pos == 0; pos += 65535) {
    const size_t n = std::min<size_t>(65535, rgb_rows.size() - pos);
    z += static_cast<char>(pos + n >= rgb_rows.size() ? 1 : 0);
    z += static_cast<char>(n & 0xFF);
    z += static_cast<char>(n >> 8);
    z += static_cast<char>(~n & 0xFF);
    z += static_cast<char>((~n >> 8) & 0xFF);
    z += rgb_rows.substr(pos, n);
    if (rgb_rows.empty()) break;
  }
  Be32(z, (b << 16) | a);
  Chunk(png, "IDAT", z);
  Chunk(png, "IEND", "");
  return png;
}

// Four "frames": the green tumour disc uncovered more in each, under pink fat.
std::string Montage() {
  const int fw = 96, w = 4 * fw, h = 96;
  std::string rows;
  for (int y = 0; y < h; ++y) {
    rows += '\0';
    for (int x = 0; x < w; ++x) {
      const int f = x / fw, lx = x % fw;
      const double dx = lx - 48, dy = y - 52;
      const bool tumour = dx * dx + dy * dy < 18 * 18;
      const bool fat = y > 20 + 18 * f && !(lx < 2 || lx > fw - 3);
      unsigned char r = 40, g = 40, b = 48;
      if (tumour) r = 40, g = 190, b = 60;
      if (fat) r = 235, g = 190, b = 160;
      if (lx >= fw - 2) r = g = b = 255;
      rows += static_cast<char>(r);
      rows += static_cast<char>(g);
      rows += static_cast<char>(b);
    }
  }
  return Png(w, h, rows);
}

// A coarse field on the y = 0 slice: with the gripper open every policy heads for q; closed,
// GAIL heads for p_T everywhere and PPO only below z = 40 mm, above which it heads back down
// (the pattern `policy-field` shows for the paper run's PPO on Bullet).
std::string FakePolicyField(bool gail) {
  const double q[2] = {15, 26}, target[2] = {-20, 65};
  std::ostringstream csv;
  csv << "x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,dz_mm,entropy,cos_to_goal\n";
  for (int grasped = 0; grasped < 2; ++grasped) {
    for (int z = 20; z <= 70; z += 10) {
      for (int x = -30; x <= 50; x += 10) {
        const double* goal = grasped ? target : q;
        double gx = goal[0] - x, gz = goal[1] - z;
        const double n = std::hypot(gx, gz);
        gx /= n;
        gz /= n;
        const double sign = grasped && !gail && z > 40 ? -1 : 1;
        csv << x << ",0," << z << "," << grasped << "," << FormatNumber(0.4 * sign * gx) << ",0,"
            << FormatNumber(0.4 * sign * gz) << ",1.5," << FormatNumber(sign) << "\n";
      }
    }
  }
  return csv.str();
}

void WriteRun(const fs::path& dir, const std::string& backend, size_t backend_index,
              const std::string& algo, int seed, const FakeRunsOptions& o) {
  SplitMix64 rng(o.seed * 1000003 + backend_index * 7919 + (algo == "ppo" ? 1 : 2) * 131 + seed);
  const bool gail = algo != "ppo";
  const double strength = gail ? o.gail_extrinsic_strength : 1.0;
  const double shift = 0.15 * Gaussian(rng) + 0.1 * backend_index;  // M steps
  const double scale = 4e6 / static_cast<double>(o.steps);          // curve shape per 4M steps

  std::ostringstream episodes;
  episodes << "step,episode,return,length,reward_extrinsic" << (gail ? ",reward_gail" : "") << "\n";
  std::int64_t step = 0, episode = 0;
  while (true) {
    const double level = TrueCurve(algo, step * scale / 1e6 - shift);
    const double r = std::clamp(level + 0.04 * Gaussian(rng), -0.999, -0.001);
    std::int64_t length = o.episode_length;
    if (r > -0.4) length = static_cast<std::int64_t>(o.episode_length * (0.35 + 0.65 * rng.Uniform()));
    if (step + length > o.steps) break;
    step += length;
    ++episode;
    const double extrinsic = r * length * strength;
    const double discriminator = gail ? length * 0.8 * (0.3 + 0.2 * rng.Uniform()) : 0.0;
    episodes << step << "," << episode << "," << FormatNumber(extrinsic + discriminator, 8) << ","
             << length << "," << FormatNumber(extrinsic, 8);
    if (gail) episodes << "," << FormatNumber(discriminator, 8);
    episodes << "\n";
  }
  WriteFileAtomic(dir / "episodes.csv", episodes.str());

  std::ostringstream updates;
  updates << "step,update,buffer,policy_loss,value_loss,entropy,approx_kl,clip_fraction,"
             "learning_rate,epsilon,beta,d_loss,d_gradient_penalty,d_accuracy_policy,"
             "d_accuracy_expert,d_mean_policy,d_mean_expert,bc_loss\n";
  for (int u = 1; u * 20480 <= o.steps && u <= 200; ++u) {
    updates << u * 20480 << "," << u << ",20480,0.01,0.5,1.5,0.01,0.1,0.0003,0.2,0.005,"
            << (gail ? "1.2,0.1,0.6,0.6,0.4,0.6" : ",,,,,") << ",\n";
  }
  WriteFileAtomic(dir / "updates.csv", updates.str());

  std::ostringstream config;
  config << "# resolved hyperparameters (fake)\ntrainer_type: ppo\nmax_steps: " << o.steps
         << "\nseed: " << seed << "\nreward_signals:\n  extrinsic:\n    strength: " << strength
         << "\n    gamma: 0.99\n";
  if (gail) config << "  gail:\n    strength: 0.8\n    gamma: 0.99\n    demo_path: demos/phantom-v1\n";
  WriteFileAtomic(dir / "config.yaml", config.str());

  const double rate = (backend_index == 0 ? 1400.0 : 800.0) * (1 + 0.03 * Gaussian(rng));
  const std::int64_t start = 1767225600 + 86400 * (seed + 3 * static_cast<int>(backend_index));
  const json manifest = {
      {"command", "train"}, {"task", "retraction"}, {"algo", algo}, {"backend", backend},
      {"seed", seed}, {"steps", o.steps}, {"git_commit", "0000000fake"},
      {"libraries", {{"fake", "1"}}}, {"machine", {{"cpu", "Fake CPU"}, {"cores", 2}}},
      {"start_time", Iso(start)},
      // An hour longer than training: the gap between the two sessions of timing.csv below.
      {"end_time", Iso(start + static_cast<std::int64_t>(o.steps / rate) + 3600)}, {"finished", true}};
  WriteFileAtomic(dir / "manifest.json", manifest.dump(2) + "\n");
  // Two training sessions with an hour's gap (a kill and a resume) at half the steps.
  const std::int64_t half = o.steps / 2, train_s = static_cast<std::int64_t>(o.steps / rate);
  std::ostringstream timing;
  timing << "unix_time_s,step,event\n"
         << start << ",0,start\n"
         << start + train_s / 2 << "," << half << ",checkpoint\n"
         << start + train_s / 2 + 3600 << "," << half << ",start\n"
         << start + train_s + 3600 << "," << o.steps << ",end\n";
  WriteFileAtomic(dir / "timing.csv", timing.str());

  const SceneOutline outline;  // the phantom's defaults
  for (size_t eb = 0; eb < o.backends.size(); ++eb) {
    const double transfer = eb == backend_index ? 1.0 : 0.9;
    json per = json::array();
    double sum = 0;
    int successes = 0, tears = 0;
    for (int iy = 0; iy < outline.ny; ++iy) {
      for (int ix = 0; ix < outline.nx; ++ix) {
        const auto p = outline.GridPoint(ix, iy);
        // PPO grasps near the attachment when it starts above it (paper Fig. 5a).
        const bool near_attachment = p[0] < -10;
        double te = gail ? 0.9 + 0.05 * Gaussian(rng)
                         : (near_attachment ? 0.05 : 0.47) + 0.08 * Gaussian(rng);
        te = std::clamp(te * transfer, 0.0, 1.0);
        const bool success = rng.Uniform() < (gail ? 0.96 : 0.9);
        const bool tear = !gail && near_attachment && rng.Uniform() < 0.3;
        successes += success;
        tears += tear;
        if (success) sum += te;
        per.push_back({{"start_mm", {p[0], p[1], 50.0}},
                       {"success", success},
                       {"exposure", success ? json(te) : json(nullptr)},
                       {"grasp_point_mm", success ? json({near_attachment && !gail ? -20.0 : 12.0, p[1] * 0.2, 28.0}) : json(nullptr)},
                       {"grasp_to_tumour_mm", near_attachment && !gail ? 35.0 : 4.0},
                       {"grasp_to_attachment_mm", near_attachment && !gail ? 5.0 : 37.0},
                       {"steps", success ? 400 : 2500},
                       {"tear", tear},
                       {"max_strain", tear ? 1.3 : 0.4},
                       {"return", -400.0}});
      }
    }
    const double n = static_cast<double>(per.size());
    const json eval = {{"backend", o.backends[eb]}, {"policy", "network"}, {"starts", per.size()},
                       {"success_rate", successes / n}, {"ate", sum / n}, {"tear_rate", tears / n},
                       {"per_start", per}};
    WriteFileAtomic(dir / ("evaluation-" + o.backends[eb] + ".json"), eval.dump(1) + "\n");
  }
  if (o.frames) WriteFileAtomic(dir / "frames" / "montage.png", Montage());
  if (o.policy_fields) WriteFileAtomic(dir / "policy_field.csv", FakePolicyField(gail));
}

}  // namespace

void WriteFakeRuns(const fs::path& runs_dir, const FakeRunsOptions& o) {
  CheckValid(o, "fake runs");
  for (size_t b = 0; b < o.backends.size(); ++b) {
    for (const std::string& algo : o.algos) {
      for (int s = 1; s <= o.seeds; ++s) {
        WriteRun(runs_dir / (o.backends[b] + "-" + algo + "-seed" + std::to_string(s)), o.backends[b],
                 b, algo, s, o);
      }
    }
  }
}

}  // namespace rb
