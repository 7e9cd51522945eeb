// Hostile run folders: names read from manifests and evaluations must never reach a path
// outside --out or a gnuplot command (docs/formats.md "Names").
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/testing/fake_runs.h"
#include "retractbench/reports/gnuplot.h"
#include "retractbench/reports/report.h"
#include "have_gnuplot.h"
#include "test_dir.h"

namespace rb {
namespace {
namespace fs = std::filesystem;

// Every file under `root`, relative to it.
std::vector<std::string> FilesUnder(const fs::path& root) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_directory()) files.push_back(fs::relative(e.path(), root).string());
  }
  return files;
}

void SetManifestKey(const fs::path& run, const std::string& key, const std::string& value) {
  nlohmann::json m = nlohmann::json::parse(ReadFile(run / "manifest.json"));
  m[key] = value;
  WriteFileAtomic(run / "manifest.json", m.dump(2));
}

class HostileReport : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(HostileReport, NameIsRefusedAndNothingIsWrittenOutsideOut) {
  TestDir d;
  // runs/ and out/ two levels down, so '../../x' would still land inside the test folder.
  const fs::path base = d.path() / "a" / "b";
  FakeRunsOptions o;
  o.seeds = 1;
  o.steps = 20000;
  o.backends = {"xpbd"};
  o.algos = {"ppo"};
  WriteFakeRuns(base / "runs", o);
  const auto& [key, value] = GetParam();
  SetManifestKey(base / "runs" / "xpbd-ppo-seed1", key, value);
  ReportOptions r;
  r.gnuplot.render = HaveGnuplot();
  r.bootstrap.resamples = 100;
  try {
    WriteReport(base / "runs", base / "out", r);
    FAIL() << "accepted " << key << " = " << value;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("manifest.json: key '" + key + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("expected a name"), std::string::npos) << what;
  }
  for (const std::string& f : FilesUnder(d.path())) {
    EXPECT_TRUE(f.starts_with("a/b/runs/") || f.starts_with("a/b/out/")) << f;
    EXPECT_EQ(f.find("PWNED"), std::string::npos) << f;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Names, HostileReport,
    ::testing::Values(std::pair<std::string, std::string>{"backend", "../../../../x"},
                      std::pair<std::string, std::string>{"backend", "\"; system(\"touch PWNED\"); y=\""},
                      std::pair<std::string, std::string>{"backend", "x`touch PWNED`"},
                      std::pair<std::string, std::string>{"backend", ""},
                      std::pair<std::string, std::string>{"algo", "../../../x"},
                      std::pair<std::string, std::string>{"algo", "ppo\nsystem('touch PWNED')"},
                      std::pair<std::string, std::string>{"algo", "PPO"}));

TEST(HostileReport, EvaluationBackendIsChecked) {
  TestDir d;
  FakeRunsOptions o;
  o.seeds = 1;
  o.steps = 20000;
  o.backends = {"xpbd"};
  o.algos = {"ppo"};
  WriteFakeRuns(d.path() / "runs", o);
  const fs::path eval = d.path() / "runs" / "xpbd-ppo-seed1" / "evaluation-xpbd.json";
  nlohmann::json e = nlohmann::json::parse(ReadFile(eval));
  e["backend"] = "b`touch PWNED`";
  WriteFileAtomic(eval, e.dump());
  ReportOptions r;
  r.gnuplot.render = false;
  try {
    WriteReport(d.path() / "runs", d.path() / "out", r);
    FAIL() << "accepted";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("evaluation-xpbd.json: key 'backend': expected a name"),
              std::string::npos) << err.what();
  }
}

TEST(HostileReport, DuplicateManifestKeyIsRefused) {
  TestDir d;
  FakeRunsOptions o;
  o.seeds = 1;
  o.steps = 20000;
  o.backends = {"xpbd"};
  o.algos = {"ppo"};
  WriteFakeRuns(d.path() / "runs", o);
  const fs::path m = d.path() / "runs" / "xpbd-ppo-seed1" / "manifest.json";
  std::string text = ReadFile(m);
  text.insert(text.find('{') + 1, "\"backend\": \"simbody\",");
  WriteFileAtomic(m, text);
  ReportOptions r;
  r.gnuplot.render = false;
  EXPECT_THROW(
      {
        try {
          WriteReport(d.path() / "runs", d.path() / "out", r);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("key 'backend' appears twice"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
}

// Second line of defence: whatever text a caller puts in a figure's strings, gnuplot runs no
// command. Double-quoted gnuplot strings run `...` through the shell; GnuplotQuote must not
// produce them.
TEST(HostileGnuplot, QuotedTextRunsNoCommand) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TestDir d;
  Figure f;
  f.name = "hostile";
  f.title = "title\nsystem('touch PWNED0')";
  const std::string texts[] = {"`touch PWNED1`", "\"; system(\"touch PWNED2\"); y=\"",
                               "'; system('touch PWNED3'); y='", "a\nsystem(\"touch PWNED4\")",
                               "\\\"`touch PWNED5`"};
  std::string body = "set xrange [0:1]\n";
  for (const std::string& t : texts) body += "set title " + GnuplotQuote(t) + "\n";
  f.body = body + "plot x notitle\n";
  GnuplotOptions o;
  RenderFigure(f, d.path(), o);
  for (const std::string& file : FilesUnder(d.path())) EXPECT_EQ(file.find("PWNED"), std::string::npos) << file;
  EXPECT_TRUE(fs::is_regular_file(d.path() / "hostile.svg"));
}

TEST(HostileGnuplot, UnsafeFigureNamesAreRefused) {
  TestDir d;
  GnuplotOptions o;
  o.render = false;
  for (const char* name : {"../x", ".hidden", "a/b", "a\"b", "a`b`", "", "a b"}) {
    Figure f;
    f.name = name;
    EXPECT_THROW(RenderFigure(f, d.path(), o), Error) << name;
  }
  Figure f;
  f.name = "ok";
  f.data["../escape.csv"] = "x\n";
  EXPECT_THROW(RenderFigure(f, d.path(), o), Error);
  EXPECT_TRUE(FilesUnder(d.path()).empty());
}

// A gnuplot that exits 0 but leaves empty or truncated files (a full disk): no figure may keep
// its final name, and no temporary may stay behind.
TEST(HostileGnuplot, EmptyOrTruncatedOutputIsAnErrorAndLeavesNothing) {
  TestDir d;
  for (const std::string mode : {"empty", "truncated"}) {
    const fs::path fake = d.path() / ("gnuplot-" + mode);
    WriteFileAtomic(fake, "#!/bin/sh\n"
                          "prefix=$(echo \"$2\" | sed \"s/out_prefix='\\(.*\\)'/\\1/\"); name=$(basename \"$3\" .gp)\n"
                          "for e in svg png pdf; do : > \"$prefix$name.$e\"; done\n" +
                              std::string(mode == "truncated" ? "printf '\\211PNG\\r\\n\\032\\n0123456789abcdef' > \"$prefix$name.png\"\n"
                                                                "printf '%%PDF-1.5 x' > \"$prefix$name.pdf\"\n"
                                                                "printf '<svg>' > \"$prefix$name.svg\"\n"
                                                              : ""));
    fs::permissions(fake, fs::perms::owner_all);
    const fs::path out = d.path() / mode;
    fs::create_directories(out);
    Figure f;
    f.name = "fig";
    f.body = "plot x\n";
    GnuplotOptions o;
    o.executable = fake.string();
    try {
      RenderFigure(f, out, o);
      FAIL() << mode << " output accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("empty or truncated"), std::string::npos) << e.what();
    }
    for (const std::string& file : FilesUnder(out)) {
      EXPECT_TRUE(file == "fig.gp") << mode << ": " << file;
    }
  }
}

}  // namespace
}  // namespace rb
