#include "retractbench/common/dir_lock.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {
namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rb_common_" + name);
  fs::remove_all(p);
  return p;
}

std::string Host() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return host;
}

// The pid of a process that has exited (and been reaped): not alive on this host.
long DeadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

TEST(DirLock, SecondHolderIsToldWhoHoldsIt) {
  const fs::path dir = Fresh("lock_busy");
  {
    const DirLock first(dir);
    EXPECT_TRUE(fs::exists(dir / ".lock"));
    try {
      const DirLock second(dir);
      FAIL() << "locked twice";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("in use by process " + std::to_string(getpid()) + " on host " + Host()),
                std::string::npos) << what;
    }
  }
  EXPECT_FALSE(fs::exists(dir / ".lock"));  // released
  const DirLock again(dir);
  fs::remove_all(dir);
}

TEST(DirLock, StaleLockOfADeadProcessIsTakenOver) {
  const fs::path dir = Fresh("lock_stale");
  fs::create_directories(dir);
  WriteFileAtomic(dir / ".lock", std::to_string(DeadPid()) + " " + Host() + " 2026-01-01T00:00:00Z\n");
  const DirLock lock(dir);
  EXPECT_TRUE(lock.took_over_stale());
  EXPECT_NE(ReadFile(dir / ".lock").find(std::to_string(getpid()) + " "), std::string::npos);
  fs::remove_all(dir);
}

TEST(DirLock, LockOfAnotherHostIsRespected) {
  const fs::path dir = Fresh("lock_other_host");
  fs::create_directories(dir);
  WriteFileAtomic(dir / ".lock", std::to_string(DeadPid()) + " some-other-host 2026-01-01T00:00:00Z\n");
  EXPECT_THROW(DirLock{dir}, Error);
  WriteFileAtomic(dir / ".lock", "garbage\n");
  EXPECT_THROW(DirLock{dir}, Error);
  fs::remove_all(dir);
}

TEST(Writable, UnwritableOutputsAreErrorsNamingThePath) {
  const fs::path dir = Fresh("writable");
  fs::create_directories(dir);
  WriteFileAtomic(dir / "file", "x");
  for (const fs::path& bad : {fs::path("/proc/x"), dir / "file" / "sub", dir / "file"}) {
    try {
      CheckWritableDirectory(bad, "--out");
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--out " + bad.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(CheckWritableFile(dir, "--out"), Error);  // a folder where a file is expected
  EXPECT_THROW(CheckWritableFile(dir / "file" / "x.yaml", "--out"), Error);
  EXPECT_NO_THROW(CheckWritableFile(dir / "new" / "x.yaml", "--out"));
  EXPECT_THROW(WriteFileAtomic(dir / "file" / "x", "y"), Error);  // rb::Error, not filesystem_error
  try {
    ReadFile(dir);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory, expected a file"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Writable, StaleTemporariesOfDeadProcessesAreRemoved) {
  const fs::path dir = Fresh("stale_tmp");
  fs::create_directories(dir);
  const std::string dead = std::to_string(DeadPid()), alive = std::to_string(getpid());
  for (const std::string& f : {".tmp-" + dead + "-fig.png", "table.md.tmp." + dead, ".tmp-" + alive + "-fig.png",
                               "table.md.tmp." + alive, std::string("keep.csv")}) {
    WriteFileAtomic(dir / f, "x");
  }
  RemoveStaleTemporaries(dir);
  EXPECT_FALSE(fs::exists(dir / (".tmp-" + dead + "-fig.png")));
  EXPECT_FALSE(fs::exists(dir / ("table.md.tmp." + dead)));
  EXPECT_TRUE(fs::exists(dir / (".tmp-" + alive + "-fig.png")));
  EXPECT_TRUE(fs::exists(dir / ("table.md.tmp." + alive)));
  EXPECT_TRUE(fs::exists(dir / "keep.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rb
