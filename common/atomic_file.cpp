#include "retractbench/common/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "retractbench/common/error.h"

namespace rb {

void WriteFileAtomic(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  if (path.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw Error(path.string() + ": cannot create its folder: " + ec.message());
  }
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path.string() + ": cannot write: " + std::strerror(errno));
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw Error(path.string() + ": write failed: " + why);
    }
    done += static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw Error(path.string() + ": cannot replace: " + ec.message());
  }
}

namespace {

bool ProcessAlive(const std::string& digits) {
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) {
    return true;  // not one of ours: leave it
  }
  const long pid = std::stol(digits);
  return pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

void RemoveStaleTemporaries(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::string pid;
    if (name.starts_with(".tmp-")) {
      pid = name.substr(5, name.find('-', 5) == std::string::npos ? 0 : name.find('-', 5) - 5);
    } else if (const size_t at = name.rfind(".tmp."); at != std::string::npos) {
      pid = name.substr(at + 5);
    } else {
      continue;
    }
    if (!ProcessAlive(pid) && it->is_regular_file()) fs::remove(it->path(), ec);
  }
}

void CheckWritableDirectory(const std::filesystem::path& dir, const std::string& what) {
  namespace fs = std::filesystem;
  const std::string where = what + " " + dir.string();
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw Error(where + ": exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw Error(where + ": cannot create the folder: " + ec.message());
  const fs::path probe = dir / (".rb-write-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(where + ": cannot write there: " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

void CheckWritableFile(const std::filesystem::path& file, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw Error(what + " " + file.string() + ": is a folder, expected a file name");
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  CheckWritableDirectory(dir, what + " " + file.string() + ": its folder");
}

std::string ReadFile(const std::filesystem::path& path) {
  std::error_code ec;
  // A directory opens as an empty stream on Linux; say what it is rather than "empty file".
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(path.string() + ": is a directory, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open file (does it exist?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path.string() + ": read failed");
  return ss.str();
}

}  // namespace rb
