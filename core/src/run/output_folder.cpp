#include "output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <utility>

#include "cloudfall/errors.hpp"

namespace fs = std::filesystem;

namespace cloudfall::core {

namespace {

constexpr const char* kLockName = ".cloudfall.lock";

std::string errno_text(int err) { return std::strerror(err); }

// Files a run writes into its folder (what an earlier run leaves there).
bool is_run_file(const std::string& f) {
  static const std::regex run_file(
      R"((stats\.csv|sinks\.csv|timebins\.csv|run\.log|config\.resolved\.yaml|snapshots\.xmf|xdmf_vertices\.h5|(snapshot|checkpoint)_\d+\.(h5|xmf)|diagnostic_step_\d+\.h5))");
  return std::regex_match(f, run_file);
}

// Writes all of `data` to fd; false (errno set) on failure.
bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

OutputLock::OutputLock(const fs::path& dir) {
  const fs::path file = dir / kLockName;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("cannot create the lock file '" + file.string() + "': " + errno_text(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[64] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw Error("output folder '" + dir.string() + "' is in use by another cloudfall run" +
                  (holder.empty() ? std::string() : " (process " + holder + ")") +
                  "; wait for it to end or choose another folder with --output DIR");
    throw Error("cannot lock the output folder '" + dir.string() + "': " + errno_text(err));
  }
  const std::string pid = std::to_string(static_cast<long long>(::getpid())) + "\n";
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

OutputLock::OutputLock(OutputLock&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}

OutputLock& OutputLock::operator=(OutputLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
  }
  return *this;
}

void check_output_dir(const fs::path& dir, bool overwrite, const Params& out) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    out.error("dir", "'" + dir.string() + "' exists and is not a folder");
  if (!fs::is_directory(dir, ec)) return;
  std::vector<std::string> old;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (is_run_file(f)) old.push_back(f);
  }
  std::sort(old.begin(), old.end());
  const bool has_results = std::any_of(old.begin(), old.end(), [](const std::string& f) {
    return f == "stats.csv" || f.rfind("snapshot_", 0) == 0 || f.rfind("checkpoint_", 0) == 0;
  });
  if (!has_results) return;
  if (!overwrite) {
    const bool resumable =
        std::any_of(old.begin(), old.end(), [](const std::string& f) { return f.rfind("checkpoint_", 0) == 0; });
    throw ConfigError("output folder '" + dir.string() + "' holds an earlier run (" + old.front() +
                      (old.size() > 1 ? " and " + std::to_string(old.size() - 1) + " more" : std::string()) +
                      "); " + (resumable ? "continue it with `cloudfall resume " + dir.string() + "`, " : "") +
                      "choose another folder with --output DIR, or set output.overwrite: true to replace it");
  }
  for (const auto& f : old) fs::remove(dir / f, ec);
}

int remove_stale_temporaries(const fs::path& dir) {
  static const std::regex tmp(R"(.+\.tmp\.(\d+))");
  const std::string mine = std::to_string(static_cast<long long>(::getpid()));
  int removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    std::smatch m;
    if (std::regex_match(f, m, tmp) && m[1].str() != mine && fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const std::string tmp = path.string() + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot write '" + path.string() + "': " + errno_text(errno));
  const bool ok = write_all(fd, text.data(), text.size()) && ::fsync(fd) == 0;
  const int err = errno;
  if (::close(fd) != 0 || !ok) {
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + path.string() + "': " + errno_text(ok ? errno : err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + path.string() + "': cannot rename '" + tmp + "' to it: " + errno_text(e));
  }
}

std::vector<NumberedFile> numbered_files(const fs::path& dir, const std::string& prefix) {
  const std::regex name(prefix + R"(_(\d+)\.h5)");
  std::vector<NumberedFile> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    std::smatch m;
    if (std::regex_match(f, m, name)) out.push_back({std::stoi(m[1].str()), e.path()});
  }
  std::sort(out.begin(), out.end(), [](const NumberedFile& a, const NumberedFile& b) { return a.index < b.index; });
  return out;
}

}  // namespace cloudfall::core
