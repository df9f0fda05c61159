// Outputs are decided before the work (core/output_set.h), as a user meets them: a path that
// cannot be written stops the command before it parses or searches, with the reason; a
// command killed while it writes leaves the old file or the complete new one, never a part.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <thread>

#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace mars;
using Catch::Matchers::Contains;

namespace {

const std::string kDomain = (test::source_dir() / "domains/mars/domain.pddl").string();
const std::string kProblem = (test::source_dir() / "problems/mars/paper.pddl").string();

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// A corridor of `cells` cells to walk from one end to the other: translates to a task with
// 2 (cells - 1) operators, an output.sas of some megabytes.
void write_corridor(const fs::path& domain, const fs::path& problem, int cells) {
  test::write_text(domain,
                   "(define (domain corridor) (:requirements :strips)\n"
                   "  (:predicates (at ?c) (next ?a ?b) (seen ?c))\n"
                   "  (:action step :parameters (?a ?b)\n"
                   "    :precondition (and (at ?a) (next ?a ?b))\n"
                   "    :effect (and (not (at ?a)) (at ?b) (seen ?b))))\n");
  std::string text = "(define (problem long) (:domain corridor) (:objects";
  for (int i = 0; i < cells; ++i) text += fmt::format(" c{}", i);
  text += ")\n (:init (at c0)";
  for (int i = 0; i + 1 < cells; ++i)
    text += fmt::format(" (next c{} c{}) (next c{} c{})", i, i + 1, i + 1, i);
  text += fmt::format(")\n (:goal (seen c{})))\n", cells - 1);
  test::write_text(problem, text);
}

// Starts mars with `args` (output discarded), sends `signal` after `delay`, and waits.
void run_and_kill(const std::vector<std::string>& args, std::chrono::microseconds delay,
                  int signal) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<std::string> copy = args;
    std::string binary = MARS_BINARY;
    std::vector<char*> argv{binary.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(delay);
  kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace

TEST_CASE("an output that cannot be written stops mars plan before the search", "[cli][outputs]") {
  test::TempDir dir;
  auto r = test::run_mars({"plan", kDomain, kProblem, "-o", dir.path().string()});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err,
             Contains(fmt::format("cannot write '{}': is a directory", dir.path().string())));
  CHECK_THAT(r.err, !Contains("search:"));  // the search never started
  CHECK(r.out.empty());

  r = test::run_mars({"plan", kDomain, kProblem, "--optimal", "-o", "/nonexistent/x.json"});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err,
             Contains("cannot write '/nonexistent/x.json': no such directory '/nonexistent'"));
  CHECK_THAT(r.err, !Contains("search:"));

  // The second output is refused: the first keeps its old content.
  const fs::path ok = dir / "ok.json";
  test::write_text(ok, "old plan");
  r = test::run_mars({"plan", kDomain, kProblem, "-o", ok.string(), "--ipc", "/nonexistent/x.txt"});
  CHECK(r.exit_code == 36);
  CHECK(test::read_text(ok) == "old plan");
  CHECK(names_in(dir.path()) == std::vector<std::string>{"ok.json"});

  r = test::run_mars({"plan", kDomain, kProblem, "-o", ok.string(), "--ipc", ok.string()});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains("is given for two outputs"));

  // Both written when both can be.
  r = test::run_mars(
      {"plan", kDomain, kProblem, "-o", ok.string(), "--ipc", (dir / "p.ipc").string()});
  CHECK(r.exit_code == 0);
  CHECK_THAT(test::read_text(ok), Contains("\"mars-plan\""));
  CHECK_THAT(test::read_text(dir / "p.ipc"), Contains("(navigate rover-a w2 w1)"));
  CHECK(names_in(dir.path()) == std::vector<std::string>{"ok.json", "p.ipc"});
}

TEST_CASE("mars translate refuses an output folder that does not exist, before parsing",
          "[cli][outputs]") {
  test::TempDir dir;
  test::write_text(dir / "bad.pddl", "(define (problem");
  // The output is checked first: the bad problem file is never read.
  const auto r = test::run_mars(
      {"translate", kDomain, (dir / "bad.pddl").string(), "-o", (dir / "no" / "t.sas").string()});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains("no such directory"));
}

TEST_CASE("mars killed while it writes leaves the old output or the whole new one",
          "[cli][outputs]") {
  test::TempDir dir;
  write_corridor(dir / "d.pddl", dir / "p.pddl", 8000);
  const fs::path target = dir / "out" / "task.sas";
  fs::create_directory(dir / "out");
  const std::vector<std::string> args{"translate", (dir / "d.pddl").string(),
                                      (dir / "p.pddl").string(), "-o", target.string()};
  // The whole output, and how long it takes to make.
  const auto start = std::chrono::steady_clock::now();
  REQUIRE(test::run_mars(args).exit_code == 0);
  const auto full_run = std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::steady_clock::now() - start);
  const std::string complete = test::read_text(target);
  REQUIRE(complete.size() > 1'000'000);

  int old_kept = 0, new_written = 0;
  for (int k = 1; k <= 12; ++k) {
    test::write_text(target, "old content\n");
    const int signal = k % 2 ? SIGKILL : SIGTERM;
    run_and_kill(args, full_run * k / 12, signal);
    const std::string now = test::read_text(target);
    INFO("killed after " << k << "/12 of a run with signal " << signal);
    CHECK((now == "old content\n" || now == complete));
    (now == complete ? new_written : old_kept) += 1;
    // SIGTERM removes the staged file; after SIGKILL one may be left, hidden.
    if (signal == SIGTERM) CHECK(names_in(dir / "out") == std::vector<std::string>{"task.sas"});
    for (const std::string& name : names_in(dir / "out"))
      if (name != "task.sas") fs::remove(dir / "out" / name);
  }
  CHECK(old_kept > 0);  // some kills landed before the rename
}
