#include "cli/agent_processes.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "core/error.h"

namespace mars::cli {

namespace {

std::string self_path() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) return "mars";
  return std::string(buffer, static_cast<std::size_t>(n));
}

// Reaps `pid` if it has exited; true with its status then.
bool reaped(pid_t pid, int& status) { return waitpid(pid, &status, WNOHANG) == pid; }

}  // namespace

void AgentProcesses::start(const std::string& name, const std::vector<std::string>& args) {
  const std::string program = self_path();
  std::vector<std::string> argv_strings = {program};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw Error(ExitCode::InternalError, "cannot start agent " + name + ": fork failed");
  if (pid == 0) {
    execv(program.c_str(), argv.data());
    _exit(127);  // exec failed: the parent sees the agent never come up
  }
  children_.push_back({name, pid});
}

std::optional<std::string> AgentProcesses::exited() {
  for (const Child& c : children_) {
    siginfo_t info{};  // peeks: stop() still reaps it
    if (waitid(P_PID, static_cast<id_t>(c.pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        info.si_pid == c.pid)
      return c.name;
  }
  return std::nullopt;
}

std::vector<std::string> AgentProcesses::stop(std::chrono::milliseconds grace) {
  std::vector<std::string> unclean;
  const auto deadline = std::chrono::steady_clock::now() + grace;
  std::vector<char> done(children_.size(), 0);
  auto reap_all = [&] {
    bool all = true;
    for (std::size_t k = 0; k < children_.size(); ++k) {
      int status = 0;
      if (!done[k] && reaped(children_[k].pid, status)) {
        done[k] = 1;
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) unclean.push_back(children_[k].name);
      }
      all = all && done[k];
    }
    return all;
  };
  while (!reap_all() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (int signal : {SIGTERM, SIGKILL}) {
    if (reap_all()) break;
    for (std::size_t k = 0; k < children_.size(); ++k)
      if (!done[k]) kill(children_[k].pid, signal);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2000);
    while (!reap_all() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (std::size_t k = 0; k < children_.size(); ++k)
    if (!done[k]) unclean.push_back(children_[k].name);
  children_.clear();
  return unclean;
}

AgentProcesses::~AgentProcesses() {
  if (!children_.empty()) stop(std::chrono::milliseconds(0));
}

}  // namespace mars::cli
