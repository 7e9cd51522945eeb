#include "retractbench/common/dir_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/cpu_time.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

std::string HostName() {
  std::array<char, 256> host{};
  if (::gethostname(host.data(), host.size() - 1) != 0) return "unknown";
  return host.data();
}

// Reads "pid host start" from a lock file; false if it is not in that form.
bool ParseLock(const std::string& text, long* pid, std::string* host, std::string* start) {
  std::istringstream in(text);
  return static_cast<bool>(in >> *pid >> *host >> *start) && *pid > 0;
}

// Whether process `pid` of this host still runs. A killed process stays a zombie until its parent
// (after a SIGKILL of a whole run, often init) reaps it, and kill(pid, 0) succeeds on a zombie:
// read its state from /proc so that a killed run's lock counts as stale at once.
bool ProcessRuns(long pid) {
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t paren = text.rfind(')');
  if (paren == std::string::npos || paren + 2 >= text.size()) return true;  // no /proc: trust kill()
  const char state = text[paren + 2];
  return state != 'Z' && state != 'X';
}

}  // namespace

DirLock::DirLock(const std::filesystem::path& dir) : file_(dir / ".lock") {
  CheckWritableDirectory(dir, "folder");
  const std::string host = HostName();
  content_ = std::to_string(::getpid()) + " " + host + " " + UtcNow() + "\n";
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const ssize_t n = ::write(fd, content_.data(), content_.size());
      ::close(fd);
      if (n != static_cast<ssize_t>(content_.size())) {
        ::unlink(file_.c_str());
        throw Error(file_.string() + ": cannot write the lock file");
      }
      return;
    }
    if (errno != EEXIST) throw Error(file_.string() + ": cannot create the lock file: " + std::strerror(errno));
    std::string text;
    try {
      text = ReadFile(file_);
    } catch (const Error&) {
      continue;  // released between our open and read: try again
    }
    long pid = 0;
    std::string holder_host, start;
    if (!ParseLock(text, &pid, &holder_host, &start)) {
      // A lock being written has no content yet for a moment; a damaged one stays.
      if (attempt < 2) {
        ::usleep(100000);
        continue;
      }
      throw Error(dir.string() + ": locked by " + file_.string() +
                  ", which is not in the form 'pid host start'; remove it if no run uses the folder");
    }
    const bool alive = holder_host != host || ProcessRuns(pid);
    if (alive) {
      throw Error(dir.string() + ": in use by process " + std::to_string(pid) + " on host " + holder_host +
                  " since " + start + " (" + file_.string() + "); wait for it, or remove the lock file if "
                  "that process is gone");
    }
    // Stale: its process is gone. Rename-then-remove so two processes taking over at once do not
    // both remove a fresh lock: only one rename of this file succeeds.
    const std::filesystem::path stale = file_.string() + ".stale." + std::to_string(::getpid());
    if (::rename(file_.c_str(), stale.c_str()) == 0) {
      ::unlink(stale.c_str());
      took_over_stale_ = true;
    }
  }
  throw Error(dir.string() + ": could not take the lock " + file_.string() + " (another process keeps taking it)");
}

DirLock::~DirLock() {
  try {
    if (ReadFile(file_) == content_) ::unlink(file_.c_str());
  } catch (...) {
    // Gone already: nothing to release.
  }
}

}  // namespace rb
