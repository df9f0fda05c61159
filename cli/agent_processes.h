// `mars simulate --broker URL --spawn`: the team's parties as `mars agent` child processes
// of this one, stopped when the run is over (they stop by themselves at Control's stop;
// SIGTERM, then SIGKILL, for one that does not).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace mars::cli {

class AgentProcesses {
 public:
  AgentProcesses() = default;
  AgentProcesses(const AgentProcesses&) = delete;
  AgentProcesses& operator=(const AgentProcesses&) = delete;
  ~AgentProcesses();  // stops whatever still runs

  // Starts this program with `args` (args[0] is the subcommand word); throws Error when it
  // cannot.
  void start(const std::string& name, const std::vector<std::string>& args);
  // The name of a child that has exited already, if any.
  std::optional<std::string> exited();
  // Waits up to `grace` for every child to exit, then terminates the rest. The names of
  // those that did not exit cleanly (exit 0).
  std::vector<std::string> stop(std::chrono::milliseconds grace);

 private:
  struct Child {
    std::string name;
    pid_t pid;
  };
  std::vector<Child> children_;
};

}  // namespace mars::cli
