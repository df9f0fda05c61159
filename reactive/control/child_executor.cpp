#include "reactive/control/child_executor.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "core/error.h"

namespace mars::reactive {

namespace {

using Clock = std::chrono::steady_clock;

// An executor that prints a line this long without its newline is not speaking the
// protocol; mars stops reading it rather than grow without bound.
constexpr std::size_t kMaxLine = 16 << 20;

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string ending_of(int status) {
  if (WIFEXITED(status)) return fmt::format("exited with code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {}", WTERMSIG(status));
  return "ended";
}

}  // namespace

std::string command_for_agent(const std::string& command, const std::string& agent) {
  std::string out;
  const std::string mark = "{agent}";
  std::size_t from = 0;
  for (std::size_t at; (at = command.find(mark, from)) != std::string::npos;
       from = at + mark.size())
    out += command.substr(from, at - from) + shell_quote(agent);
  return out + command.substr(from);
}

ChildExecutor::ChildExecutor(std::string command) : command_(std::move(command)) {
  // A write to an executor that died must be an error to handle, not a signal that ends
  // mars.
  signal(SIGPIPE, SIG_IGN);
  int in[2], out[2];
  if (pipe2(in, O_CLOEXEC) != 0)
    throw Error(ExitCode::InternalError, "pipe: " + std::string(std::strerror(errno)));
  if (pipe2(out, O_CLOEXEC) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    throw Error(ExitCode::InternalError, "pipe: " + std::string(std::strerror(errno)));
  }
  pid_ = fork();
  if (pid_ < 0) {
    for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
    throw Error(ExitCode::InternalError, "fork: " + std::string(std::strerror(errno)));
  }
  if (pid_ == 0) {
    setpgid(0, 0);
    dup2(in[0], STDIN_FILENO);
    dup2(out[1], STDOUT_FILENO);
    signal(SIGPIPE, SIG_DFL);
    execl("/bin/sh", "sh", "-c", command_.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid_, pid_);  // also here: the group exists before mars may signal it
  ::close(in[0]);
  ::close(out[1]);
  to_child_ = in[1];
  from_child_ = out[0];
}

ChildExecutor::~ChildExecutor() { close(std::chrono::milliseconds(0)); }

std::string ChildExecutor::describe() const { return fmt::format("`{}`, pid {}", command_, pid_); }

bool ChildExecutor::wait_connected(std::chrono::milliseconds) { return pid_ > 0 && !ended_; }

void ChildExecutor::send(const std::string& line) {
  if (to_child_ < 0) return;
  const std::string text = line + "\n";
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(to_child_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // EPIPE: it is gone; receive() will say how it ended
      ::close(to_child_);
      to_child_ = -1;
      return;
    }
    done += static_cast<std::size_t>(n);
  }
}

std::optional<std::string> ChildExecutor::reap(std::chrono::milliseconds timeout) {
  if (ended_) return ended_;
  if (pid_ <= 0) return std::nullopt;
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      ended_ = ending_of(status);
      kill(-pid_, SIGKILL);  // what it started does not outlive it
      return ended_;
    }
    if (r < 0) {
      ended_ = "ended (not a child of mars any more)";
      return ended_;
    }
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

ExecutorLink::Received ChildExecutor::gone() {
  Received r;
  r.status = Received::Status::Gone;
  const auto ending = reap(std::chrono::milliseconds(500));
  r.why = ending ? "it " + *ending : "it closed its standard output";
  return r;
}

ExecutorLink::Received ChildExecutor::receive(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
      Received r;
      r.status = Received::Status::Line;
      r.line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      if (!r.line.empty() && r.line.back() == '\r') r.line.pop_back();
      if (r.line.find_first_not_of(" \t") == std::string::npos) continue;  // blank line
      return r;
    }
    if (eof_ || from_child_ < 0) return gone();
    if (buffer_.size() > kMaxLine) {
      eof_ = true;
      Received r;
      r.status = Received::Status::Gone;
      r.why = fmt::format("it wrote more than {} MB without a newline", kMaxLine >> 20);
      return r;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    pollfd p{from_child_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::max<long long>(0, left)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return Received{};  // timeout
    char chunk[65536];
    const ssize_t n = ::read(from_child_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      eof_ = true;
      continue;  // a last line without its newline is not a line
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

void ChildExecutor::close(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return;
  if (to_child_ >= 0) {
    ::close(to_child_);  // end of its input: a well-behaved executor exits now
    to_child_ = -1;
  }
  if (!reap(grace)) {
    kill(-pid_, SIGTERM);
    if (!reap(std::chrono::milliseconds(1000))) {
      kill(-pid_, SIGKILL);
      reap(std::chrono::milliseconds(5000));
    }
  }
  if (from_child_ >= 0) {
    ::close(from_child_);
    from_child_ = -1;
  }
}

}  // namespace mars::reactive
