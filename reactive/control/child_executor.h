// An executor as a child process of mars (`mars run --executor-cmd "python3 robot.py"`):
// the executor protocol's objects as JSON lines on its stdin (from mars) and its stdout (to
// mars); its stderr is mars's, for its own log. The command runs under /bin/sh -c in a
// process group of its own, so that what it starts ends with it. When its stdout closes
// (it exited, it was killed) it is gone, and says how it ended.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>

#include "reactive/transport/executor_link.h"

namespace mars::reactive {

class ChildExecutor : public ExecutorLink {
 public:
  // Starts `command`; throws Error when it cannot (no fork, no pipe). A command that does
  // not exist starts and is gone at once (sh says why on stderr, exit 127).
  explicit ChildExecutor(std::string command);
  ~ChildExecutor() override;  // close(0) if still running
  ChildExecutor(const ChildExecutor&) = delete;
  ChildExecutor& operator=(const ChildExecutor&) = delete;

  std::string describe() const override;
  bool wait_connected(std::chrono::milliseconds timeout) override;
  void send(const std::string& line) override;
  Received receive(std::chrono::milliseconds timeout) override;
  void close(std::chrono::milliseconds grace) override;

 private:
  // How the child ended ("exited with code 3", "killed by signal 9"), waiting at most
  // `timeout` for it to end; nullopt while it runs.
  std::optional<std::string> reap(std::chrono::milliseconds timeout);
  Received gone();

  std::string command_;
  pid_t pid_ = -1;
  int to_child_ = -1;    // its stdin
  int from_child_ = -1;  // its stdout
  std::string buffer_;   // read from its stdout, not yet a whole line
  bool eof_ = false;
  std::optional<std::string> ended_;  // how it ended, once reaped
};

// The command for one agent: `{agent}` in `command` replaced by the agent's name, quoted
// for the shell.
std::string command_for_agent(const std::string& command, const std::string& agent);

}  // namespace mars::reactive
