#include "core/output_set.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace mars {
namespace {
namespace fs = std::filesystem;

// Staged files to remove when SIGINT, SIGTERM or SIGHUP ends the process before commit:
// fixed slots of plain chars, because a signal handler may only call async-signal-safe
// functions (unlink, raise). mars is single-threaded; a slot is written before it is
// marked used.
constexpr int kSignalSlots = 16;
char g_staged_paths[kSignalSlots][4096];
volatile sig_atomic_t g_staged_used[kSignalSlots];

void remove_staged_and_die(int signal) {
  for (int i = 0; i < kSignalSlots; ++i)
    if (g_staged_used[i]) unlink(g_staged_paths[i]);
  ::signal(signal, SIG_DFL);
  raise(signal);
}

void install_signal_cleanup() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    // Leave a signal alone that the caller chose to ignore (nohup).
    if (sigaction(sig, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = remove_staged_and_die;
    sigemptyset(&action.sa_mask);
    sigaction(sig, &action, nullptr);
  }
}

void watch_staged(const std::string& path) {
  if (path.size() >= sizeof g_staged_paths[0]) return;  // left behind, harmless
  install_signal_cleanup();
  for (int i = 0; i < kSignalSlots; ++i) {
    if (g_staged_used[i]) continue;
    std::memcpy(g_staged_paths[i], path.c_str(), path.size() + 1);
    g_staged_used[i] = 1;
    return;
  }
}

void unwatch_staged(const std::string& path) {
  for (int i = 0; i < kSignalSlots; ++i)
    if (g_staged_used[i] && path == g_staged_paths[i]) g_staged_used[i] = 0;
}

// strerror's text in lower case, as the rest of mars's messages ("permission denied").
std::string reason(int error) {
  std::string text = std::strerror(error);
  if (text.size() > 1 && std::islower(static_cast<unsigned char>(text[1])))
    text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw UsageError(fmt::format("cannot write '{}': {}", path, why));
}

fs::path folder_of(const fs::path& target) {
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

// An existing path with its symbolic links resolved; the path itself otherwise.
fs::path resolve(const std::string& path) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    fs::path real = fs::weakly_canonical(path, ec);
    if (!ec) return real;
  }
  return fs::path(path);
}

bool writes_in_place(const fs::path& target) {
  struct stat st {};
  return stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

// Creates a fresh file in `folder`, named after `target`; returns its path and descriptor.
std::pair<std::string, int> create_temp(const fs::path& target) {
  static unsigned counter = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path temp =
        folder_of(target) /
        fmt::format(".{}.tmp.{}.{}", target.filename().string(), getpid(), counter++);
    const int fd = open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return {temp.string(), fd};
    if (errno != EEXIST) return {std::string(), -errno};
  }
  return {std::string(), -EEXIST};
}

bool write_all(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

void write_in_place(const Error& on_failure, const std::string& path, const std::string& content) {
  if (path == "-") {
    if (std::fwrite(content.data(), 1, content.size(), stdout) != content.size() ||
        std::fflush(stdout) != 0)
      throw on_failure;
    return;
  }
  const int fd = open(path.c_str(), O_WRONLY | O_CLOEXEC);
  const bool ok = fd >= 0 && write_all(fd, content);
  if (fd >= 0 && close(fd) != 0) throw on_failure;
  if (!ok) throw on_failure;
}

}  // namespace

void check_writable(const std::string& path) {
  if (path == "-") return;
  if (path.empty()) throw UsageError("an output file name is empty");
  const fs::path target = resolve(path);
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  if (fs::is_directory(status)) refuse(path, "is a directory");
  if (writes_in_place(target)) {
    if (access(target.c_str(), W_OK) != 0) refuse(path, reason(errno));
    return;
  }
  const fs::path folder = folder_of(target);
  const fs::file_status folder_status = fs::status(folder, ec);
  if (!fs::exists(folder_status))
    refuse(path, fmt::format("no such directory '{}'", folder.string()));
  if (!fs::is_directory(folder_status))
    refuse(path, fmt::format("'{}' is not a directory", folder.string()));
  if (fs::exists(status) && access(target.c_str(), W_OK) != 0) refuse(path, reason(errno));
  // The one sure test that the folder takes a new file (permissions, a read-only mount).
  auto [temp, fd] = create_temp(target);
  if (fd < 0) refuse(path, reason(-fd));
  close(fd);
  unlink(temp.c_str());
}

OutputSet::~OutputSet() {
  if (!committed_) discard_staged();
}

bool OutputSet::contains(const std::string& path) const {
  return std::any_of(outputs_.begin(), outputs_.end(),
                     [&](const Output& o) { return o.path == path; });
}

void OutputSet::add(const std::string& path) {
  check_writable(path);
  Output output;
  output.path = path;
  output.target = path == "-" ? path : resolve(path).string();
  output.in_place = path == "-" || writes_in_place(output.target);
  std::error_code ec;
  for (const Output& other : outputs_) {
    const bool same =
        other.target == output.target ||
        (path != "-" && other.path != "-" &&
         fs::weakly_canonical(other.target, ec) == fs::weakly_canonical(output.target, ec));
    if (same) {
      throw UsageError(path == other.path
                           ? fmt::format("'{}' is given for two outputs", path)
                           : fmt::format("'{}' and '{}' are the same file, given for two outputs",
                                         other.path, path));
    }
  }
  outputs_.push_back(std::move(output));
}

OutputSet::Output& OutputSet::find(const std::string& path) {
  for (Output& o : outputs_)
    if (o.path == path) return o;
  throw InternalError(fmt::format("output '{}' was not declared before the work", path));
}

void OutputSet::stage(const std::string& path, std::string_view content) {
  Output& output = find(path);
  if (output.in_place) {
    output.content.assign(content);
    output.staged = true;
    return;
  }
  if (!output.temp.empty()) {
    unlink(output.temp.c_str());
    unwatch_staged(output.temp);
    output.temp.clear();
  }
  auto [temp, fd] = create_temp(output.target);
  if (fd < 0)
    throw Error(ExitCode::InternalError, fmt::format("cannot write '{}': {}", path, reason(-fd)));
  output.temp = temp;
  watch_staged(temp);
  const bool written = write_all(fd, content);
  const int write_error = errno;
  if (close(fd) != 0 || !written) {
    unlink(output.temp.c_str());
    unwatch_staged(output.temp);
    output.temp.clear();
    throw Error(ExitCode::InternalError,
                fmt::format("cannot write '{}': {}", path, reason(written ? errno : write_error)));
  }
  output.staged = true;
}

void OutputSet::append(const std::string& path, std::string_view content) {
  Output& output = find(path);
  if (!output.staged) stage(path, "");
  if (output.in_place) {
    output.content.append(content);
    return;
  }
  const int fd = open(output.temp.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  const bool written = fd >= 0 && write_all(fd, content);
  const int write_error = errno;
  if (fd < 0 || close(fd) != 0 || !written)
    throw Error(ExitCode::InternalError,
                fmt::format("cannot write '{}': {}", path,
                            reason(fd < 0 || !written ? write_error : errno)));
}

void OutputSet::commit() {
  // Each target about to be replaced keeps a hard link to its old content until all renames
  // are done, so a failure half-way can put the old files back.
  struct Done {
    const Output* output;
    std::string backup;  // empty: the target did not exist before
  };
  std::vector<Done> done;
  auto roll_back = [&] {
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      if (it->backup.empty())
        unlink(it->output->target.c_str());
      else
        rename(it->backup.c_str(), it->output->target.c_str());
    }
  };
  for (Output& output : outputs_) {
    if (!output.staged || output.in_place) continue;
    std::string backup;
    if (access(output.target.c_str(), F_OK) == 0) {
      backup = output.temp + ".old";
      if (link(output.target.c_str(), backup.c_str()) != 0) backup.clear();
    }
    if (rename(output.temp.c_str(), output.target.c_str()) != 0) {
      const int error = errno;
      if (!backup.empty()) unlink(backup.c_str());
      roll_back();
      throw Error(
          ExitCode::InternalError,
          fmt::format("cannot write '{}': {}; no output was written", output.path, reason(error)));
    }
    unwatch_staged(output.temp);
    output.temp.clear();
    done.push_back({&output, backup});
  }
  for (const Done& d : done)
    if (!d.backup.empty()) unlink(d.backup.c_str());
  committed_ = true;
  discard_staged();  // nothing left but in-place outputs
  for (Output& output : outputs_) {
    if (!output.staged || !output.in_place) continue;
    write_in_place(Error(ExitCode::InternalError,
                         output.path == "-" ? std::string("cannot write to standard output")
                                            : fmt::format("cannot write '{}'", output.path)),
                   output.target, output.content);
  }
}

void OutputSet::discard_staged() {
  for (Output& output : outputs_) {
    if (!output.temp.empty()) {
      unlink(output.temp.c_str());
      unwatch_staged(output.temp);
    }
    output.temp.clear();
  }
}

}  // namespace mars
