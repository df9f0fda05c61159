#include "tests/support/test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace mars::test {
namespace fs = std::filesystem;

fs::path source_dir() { return MARS_SOURCE_DIR; }

std::optional<fs::path> benchmarks_dir() {
  const char* env = std::getenv("MARS_BENCHMARKS_DIR");
  fs::path dir = env && *env ? fs::path(env) : fs::path(MARS_DEFAULT_BENCHMARKS_DIR);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

namespace {

std::vector<BenchmarkInstance> instances_under(const std::optional<fs::path>& root) {
  std::vector<BenchmarkInstance> out;
  if (!root) return out;
  for (const auto& entry : fs::directory_iterator(*root)) {
    if (!entry.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(entry.path())) {
      const std::string name = file.path().filename().string();
      if (name.size() < 6 || name[0] != 'p' || file.path().extension() != ".pddl") continue;
      const std::string problem = file.path().stem().string();
      fs::path domain = entry.path() / ("domain-" + problem + ".pddl");
      if (!fs::exists(domain)) domain = entry.path() / "domain.pddl";
      out.push_back({entry.path().filename().string(), problem, domain, file.path()});
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::tie(a.domain_name, a.problem_name) < std::tie(b.domain_name, b.problem_name);
  });
  return out;
}

}  // namespace

std::vector<BenchmarkInstance> benchmark_instances() { return instances_under(benchmarks_dir()); }

std::optional<fs::path> temporal_benchmarks_dir() {
  const char* env = std::getenv("MARS_BENCHMARKS_DIR");
  fs::path dir = env && *env ? fs::path(env) : fs::path(MARS_DEFAULT_BENCHMARKS_DIR);
  dir = dir.lexically_normal();
  if (!dir.has_filename()) dir = dir.parent_path();  // a trailing '/'
  dir = dir.parent_path() / "benchmarks-temporal";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

std::vector<BenchmarkInstance> temporal_benchmark_instances() {
  return instances_under(temporal_benchmarks_dir());
}

CommandOutput run_mars(const std::vector<std::string>& args,
                       const std::optional<std::string>& stdin_text) {
  // stdout/stderr go to temp files, so a large output cannot dead-lock the pipes.
  TempDir dir;
  const fs::path out_path = dir / "stdout", err_path = dir / "stderr", in_path = dir / "stdin";
  write_text(in_path, stdin_text.value_or(""));
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    int in = open(in_path.c_str(), O_RDONLY);
    int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    std::string binary = MARS_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CommandOutput result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_text(out_path);
  result.err = read_text(err_path);
  return result;
}

CommandOutput run_mars_within(const std::vector<std::string>& args, std::chrono::seconds limit) {
  TempDir dir;
  const fs::path out_path = dir / "stdout", err_path = dir / "stderr";
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    int in = open("/dev/null", O_RDONLY);
    int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    std::string binary = MARS_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  CommandOutput result;
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    if (std::chrono::steady_clock::now() - start > limit) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      result.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(-pid, SIGKILL);  // what it started must not outlive it
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_text(out_path);
  result.err = read_text(err_path);
  return result;
}

TempDir::TempDir() {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  path_ = fs::temp_directory_path() / ("mars-test-" + std::to_string(getpid()) + "-" +
                                       std::to_string(counter++) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::string events_without_timings(const std::filesystem::path& path) {
  std::istringstream in(read_text(path));
  std::string line, out;
  while (std::getline(in, line)) {
    nlohmann::json message = nlohmann::json::parse(line);
    if (message.contains("body")) message["body"].erase("time");
    out += message.dump() + "\n";
  }
  return out;
}

}  // namespace mars::test
