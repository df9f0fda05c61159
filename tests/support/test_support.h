// What tests share: where the sources, the benchmark PDDL and the mars binary are, and a
// way to run `mars` as a user would (exit code, stdout and stderr apart).
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mars::test {

std::filesystem::path source_dir();

// $MARS_BENCHMARKS_DIR, else the configured default (../shared/benchmarks). Empty when the
// folder is absent: callers then skip with `WARN` saying so, never pass silently.
std::optional<std::filesystem::path> benchmarks_dir();

// A benchmark instance: its domain (domain-pNN.pddl beside pNN.pddl wins) and problem.
struct BenchmarkInstance {
  std::string domain_name;   // folder name, "rovers"
  std::string problem_name;  // "p01"
  std::filesystem::path domain;
  std::filesystem::path problem;
};
// All instances under the benchmark folder, sorted by domain and problem.
std::vector<BenchmarkInstance> benchmark_instances();

// The temporal benchmarks (PDDL 2.1 durative actions): benchmarks-temporal beside the
// benchmark folder (../shared/benchmarks-temporal by default). Empty when absent: callers
// skip with `WARN` saying so.
std::optional<std::filesystem::path> temporal_benchmarks_dir();
std::vector<BenchmarkInstance> temporal_benchmark_instances();

struct CommandOutput {
  int exit_code = -1;
  std::string out;
  std::string err;
  bool timed_out = false;  // run_mars_within: killed at its limit
  double seconds = 0;      // run_mars_within: how long it ran
};
// Runs the built mars binary with `args` (no shell; arguments passed as they are).
// `stdin_text` is fed to its standard input when given.
CommandOutput run_mars(const std::vector<std::string>& args,
                       const std::optional<std::string>& stdin_text = std::nullopt);
// The same, in a process group of its own that is killed (with whatever it started) when it
// runs longer than `limit`: for runs that must not hang.
CommandOutput run_mars_within(const std::vector<std::string>& args, std::chrono::seconds limit);

// A fresh empty directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

std::string read_text(const std::filesystem::path& path);
// An events file of `mars simulate --events` with each message's body "time" (timings)
// taken out: what must be equal byte for byte between two runs of the same scenario.
std::string events_without_timings(const std::filesystem::path& path);
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace mars::test
