// `mars plan` end to end: on .sas files written from the toy tasks, on small benchmark
// problems and on the shipped Mars domain. Every plan is executed on its SAS+ task and
// validated against the PDDL by the independent validator.
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/limits.h"
#include "parser/parser.h"
#include "planner/plan_file.h"
#include "sas/output_sas.h"
#include "tests/support/test_support.h"
#include "toy_tasks.h"
#include "validate/validator.h"

using namespace mars;
namespace fs = std::filesystem;

namespace {

// The stdout summary: exactly one line of JSON.
nlohmann::json summary_of(const test::CommandOutput& out) {
  INFO("stdout: " << out.out << "\nstderr: " << out.err);
  REQUIRE(!out.out.empty());
  REQUIRE(out.out.find('\n') == out.out.size() - 1);
  return nlohmann::json::parse(out.out);
}

// Checks plan.json: executable on its task, reaching the goal, cost as claimed.
planner::PlanFile check_plan_file(const fs::path& path) {
  const planner::PlanFile file = planner::read_plan_file(path.string());  // executes it
  const auto states = planner::execute(file.task, file.task.initial_state, file.plan.operators);
  REQUIRE(planner::satisfies_goal(file.task, states.back()));
  return file;
}

void validate_against_pddl(const fs::path& domain, const fs::path& problem,
                           const fs::path& ipc_file, long long cost) {
  const pddl::ParsedTask task = pddl::load_task(domain.string(), problem.string());
  const validate::ValidationReport report = validate::validate_plan_text(
      task.domain, task.problem, test::read_text(ipc_file), ipc_file.string());
  INFO(report.to_text());
  REQUIRE(report.valid);
  CHECK(report.cost == static_cast<double>(cost));
}

struct Solved {
  long long cost = 0;
  nlohmann::json summary;
};

Solved plan_and_validate(const test::BenchmarkInstance& instance,
                         const std::vector<std::string>& extra, const test::TempDir& dir) {
  const fs::path json = dir / "plan.json", ipc = dir / "plan.ipc";
  std::vector<std::string> args{"-q",
                                "plan",
                                instance.domain.string(),
                                instance.problem.string(),
                                "-o",
                                json.string(),
                                "--ipc",
                                ipc.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  if (std::find(extra.begin(), extra.end(), "--time-limit") == extra.end())
    args.insert(args.end(), {"--time-limit", "120"});
  const auto out = test::run_mars(args);
  INFO(instance.domain_name << " " << instance.problem_name << "\n" << out.err);
  REQUIRE(out.exit_code == 0);
  const nlohmann::json summary = summary_of(out);
  CHECK(summary["status"] == "solved");
  const planner::PlanFile file = check_plan_file(json);
  CHECK(summary["cost"] == file.plan.cost);
  validate_against_pddl(instance.domain, instance.problem, ipc, file.plan.cost);
  return {file.plan.cost, summary};
}

std::vector<test::BenchmarkInstance> small_instances(int per_domain) {
  std::vector<test::BenchmarkInstance> out;
  std::map<std::string, int> taken;
  for (const auto& instance : test::benchmark_instances())
    if (taken[instance.domain_name]++ < per_domain) out.push_back(instance);
  return out;
}

}  // namespace

TEST_CASE("mars plan solves a .sas task and writes plan.json and the IPC plan", "[planner][cli]") {
  test::TempDir dir;
  const sas::Task task = planner::test::logistics_task(2, 2);
  test::write_text(dir / "task.sas", sas::write_output_sas(task));
  const auto out = test::run_mars({"plan", (dir / "task.sas").string(), "-o",
                                   (dir / "p.json").string(), "--ipc", (dir / "p.ipc").string()});
  INFO(out.err);
  REQUIRE(out.exit_code == 0);
  const nlohmann::json summary = summary_of(out);
  CHECK(summary["status"] == "solved");
  CHECK(summary["file"] == (dir / "p.json").string());
  const planner::PlanFile file = check_plan_file(dir / "p.json");
  CHECK(summary["cost"] == file.plan.cost);
  CHECK(summary["length"] == file.plan.operators.size());
  CHECK(file.search["config"]["search"] == "lama");
  CHECK(file.search["config"]["landmarks"] == "rhw-sum");
  CHECK(file.search["expanded"].get<long long>() > 0);
  const std::string ipc = test::read_text(dir / "p.ipc");
  CHECK(ipc.find("(drive t") != std::string::npos);
  CHECK(ipc.find("; cost = " + std::to_string(file.plan.cost) + " (general cost)") !=
        std::string::npos);
  // Progress and the final figures go to stderr.
  CHECK(out.err.find("expanded") != std::string::npos);

  const auto optimal = test::run_mars(
      {"-q", "plan", (dir / "task.sas").string(), "--optimal", "-o", (dir / "o.json").string()});
  REQUIRE(optimal.exit_code == 0);
  const planner::PlanFile best = check_plan_file(dir / "o.json");
  CHECK(best.plan.cost <= file.plan.cost);
  CHECK(best.search["config"]["heuristic"] == "lmcut");
}

TEST_CASE("mars plan exits 11 on a task proven unsolvable by search", "[planner][cli]") {
  test::TempDir dir;
  test::write_text(dir / "task.sas", sas::write_output_sas(planner::test::unsolvable_task()));
  const auto out =
      test::run_mars({"-q", "plan", (dir / "task.sas").string(), "-o", (dir / "p.json").string()});
  CHECK(out.exit_code == 11);
  CHECK(summary_of(out)["status"] == "unsolvable");
  CHECK_FALSE(fs::exists(dir / "p.json"));
}

TEST_CASE("mars plan --time-limit 1s stops a hard search with exit 23", "[planner][cli]") {
  test::TempDir dir;
  test::write_text(dir / "task.sas", sas::write_output_sas(planner::test::logistics_task(6, 8)));
  Timer timer;
  const auto out =
      test::run_mars({"plan", (dir / "task.sas").string(), "--search", "astar", "--heuristic",
                      "blind", "--time-limit", "1s", "-o", (dir / "p.json").string()});
  INFO(out.err);
  CHECK(out.exit_code == 23);
  CHECK(summary_of(out)["status"] == "out-of-time");
  CHECK_FALSE(fs::exists(dir / "p.json"));
  CHECK(timer.seconds() < 10);
}

TEST_CASE("mars plan --memory-limit stops a hard search with exit 22", "[planner][cli]") {
  test::TempDir dir;
  test::write_text(dir / "task.sas", sas::write_output_sas(planner::test::logistics_task(6, 8)));
  const auto out = test::run_mars({"plan", (dir / "task.sas").string(), "--search", "astar",
                                   "--heuristic", "blind", "--memory-limit", "64M", "--time-limit",
                                   "120", "-o", (dir / "p.json").string()});
  INFO(out.err);
  CHECK(out.exit_code == 22);
  CHECK(summary_of(out)["status"] == "out-of-memory");
  CHECK_FALSE(fs::exists(dir / "p.json"));
}

TEST_CASE("mars plan refuses bad options with exit 36", "[planner][cli]") {
  test::TempDir dir;
  test::write_text(dir / "task.sas", sas::write_output_sas(planner::test::grid_task(3)));
  const std::string sas = (dir / "task.sas").string();
  CHECK(test::run_mars({"plan", sas, "--search", "dfs"}).exit_code == 36);
  CHECK(test::run_mars({"plan", sas, "--heuristic", "nope"}).exit_code == 36);
  CHECK(test::run_mars({"plan", sas, "--time-limit", "soon"}).exit_code == 36);
  CHECK(test::run_mars({"plan", sas, "--optimal", "--heuristic", "ff"}).exit_code == 36);
  const auto help = test::run_mars({"plan", "--help"});
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("Example") != std::string::npos);
}

TEST_CASE("default configuration: valid plans on small benchmark problems",
          "[planner][benchmarks]") {
  const auto instances = small_instances(3);
  if (instances.empty()) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  for (const auto& instance : instances) {
    test::TempDir dir;
    plan_and_validate(instance, {}, dir);
  }
}

TEST_CASE("A* with blind, h^max and LM-cut agree on small benchmark problems",
          "[planner][benchmarks][optimal]") {
  const auto instances = small_instances(1);
  if (instances.empty()) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  for (const auto& instance : instances) {
    if (instance.domain_name == "visitall" || instance.domain_name == "snake") continue;
    test::TempDir dir;
    const Solved lmcut = plan_and_validate(instance, {"--optimal"}, dir);
    const Solved hmax =
        plan_and_validate(instance, {"--search", "astar", "--heuristic", "hmax"}, dir);
    const Solved blind =
        plan_and_validate(instance, {"--search", "astar", "--heuristic", "blind"}, dir);
    INFO(instance.domain_name << " " << instance.problem_name);
    CHECK(lmcut.cost == blind.cost);
    CHECK(hmax.cost == blind.cost);
  }
}

TEST_CASE("the shipped Mars domain is solved with valid plans", "[planner][mars]") {
  const fs::path domain = test::source_dir() / "domains/mars/domain.pddl";
  const fs::path problems = test::source_dir() / "problems/mars";
  REQUIRE(fs::exists(domain));
  int count = 0;
  for (const auto& entry : fs::directory_iterator(problems)) {
    if (entry.path().extension() != ".pddl") continue;
    ++count;
    test::BenchmarkInstance instance{"mars", entry.path().stem().string(), domain, entry.path()};
    test::TempDir dir;
    const Solved satisficing = plan_and_validate(instance, {}, dir);
    const Solved ff_only = plan_and_validate(instance, {"--search", "lazy-gbfs"}, dir);
    // The larger generated problems take minutes optimally; the small ones are checked.
    const std::string name = instance.problem_name;
    if (name == "paper" || name == "p01" || name == "p02") {
      const Solved optimal = plan_and_validate(instance, {"--optimal"}, dir);
      CHECK(optimal.cost <= satisficing.cost);
      CHECK(optimal.cost <= ff_only.cost);
    }
  }
  CHECK(count > 0);
}

TEST_CASE("mars plan --keep-static keeps static predicates as variables", "[planner][benchmarks]") {
  const auto dir = test::benchmarks_dir();
  if (!dir) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const fs::path domain = *dir / "logistics00/domain.pddl", problem = *dir / "logistics00/p01.pddl";
  test::TempDir tmp;
  const auto plain = test::run_mars(
      {"-q", "plan", domain.string(), problem.string(), "-o", (tmp / "a.json").string()});
  const auto kept =
      test::run_mars({"-q", "plan", "--keep-static", "in-city,airport", domain.string(),
                      problem.string(), "-o", (tmp / "b.json").string()});
  REQUIRE(plain.exit_code == 0);
  REQUIRE(kept.exit_code == 0);
  CHECK(summary_of(kept)["sas_variables"].get<int>() >
        summary_of(plain)["sas_variables"].get<int>());
  CHECK(summary_of(kept)["cost"] == summary_of(plain)["cost"]);
}

TEST_CASE("mars plan --time-limit 1s stops a hard benchmark problem with exit 23",
          "[planner][benchmarks]") {
  const auto dir = test::benchmarks_dir();
  if (!dir) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  // Fast Downward's A* with LM-cut needs 36 s on blocks p10.
  test::TempDir tmp;
  Timer timer;
  const auto out = test::run_mars({"plan", (*dir / "blocks/domain.pddl").string(),
                                   (*dir / "blocks/p10.pddl").string(), "--optimal", "--time-limit",
                                   "1s", "-o", (tmp / "p.json").string()});
  INFO(out.err);
  CHECK(out.exit_code == 23);
  CHECK(summary_of(out)["status"] == "out-of-time");
  CHECK(timer.seconds() < 5);
  CHECK_FALSE(fs::exists(tmp / "p.json"));
}

TEST_CASE("mars plan improves the search's plan by default and says how in plan.json",
          "[planner][cli][improve]") {
  test::TempDir dir;
  const sas::Task task = planner::test::logistics_task(4, 4);
  test::write_text(dir / "task.sas", sas::write_output_sas(task));
  const std::string sas = (dir / "task.sas").string();
  const auto improved = test::run_mars({"-q", "plan", sas, "-o", (dir / "i.json").string()});
  const auto as_found =
      test::run_mars({"-q", "plan", sas, "--no-improve", "-o", (dir / "n.json").string()});
  REQUIRE(improved.exit_code == 0);
  REQUIRE(as_found.exit_code == 0);
  const planner::PlanFile file = check_plan_file(dir / "i.json");
  const planner::PlanFile first = check_plan_file(dir / "n.json");
  CHECK(file.plan.cost <= first.plan.cost);
  const nlohmann::json& phases = file.search["phases"];
  REQUIRE(phases.size() >= 3);
  CHECK(phases[0]["phase"] == "search");
  CHECK(phases[0]["cost"] == first.plan.cost);  // the same search, before improvement
  CHECK(phases[1]["phase"] == "action-elimination");
  CHECK(phases.back()["best_cost"] == file.plan.cost);
  CHECK(file.search["config"]["improve"] == true);
  const nlohmann::json summary = summary_of(improved);
  CHECK(summary["first_cost"] == first.plan.cost);
  CHECK(summary["found_by"] == file.search["found_by"]);
  // The phase named as the finder is one whose own plan has the final cost.
  bool finder_seen = false;
  for (const auto& phase : phases)
    if (phase["phase"] == file.search["found_by"] && phase["cost"] == file.plan.cost)
      finder_seen = true;
  CHECK(finder_seen);
  // Without improvement the only phase is the search.
  REQUIRE(first.search["phases"].size() == 1);
  CHECK(first.search["found_by"] == "search");
  CHECK(first.search["config"]["improve"] == false);
}

TEST_CASE("mars plan refuses contradicting improvement options with exit 36",
          "[planner][cli][improve]") {
  test::TempDir dir;
  test::write_text(dir / "task.sas", sas::write_output_sas(planner::test::grid_task(3)));
  const std::string sas = (dir / "task.sas").string();
  CHECK(test::run_mars({"plan", sas, "--improve", "--no-improve"}).exit_code == 36);
  CHECK(test::run_mars({"plan", sas, "--improve-time", "0"}).exit_code == 36);
  CHECK(test::run_mars({"plan", sas, "--anytime"}).exit_code == 36);  // needs --time-limit
  CHECK(test::run_mars({"plan", sas, "--anytime", "--time-limit", "5", "--optimal"}).exit_code ==
        36);
  CHECK(test::run_mars({"plan", sas, "--anytime", "--time-limit", "5", "--search", "gbfs"})
            .exit_code == 36);
}

TEST_CASE("improvement shortens lama-first's plans on benchmark problems, all valid",
          "[planner][benchmarks][improve]") {
  const auto dir = test::benchmarks_dir();
  if (!dir) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  // The search alone gives blocks p05 a plan of 42 steps (the optimum is 18) and depot p03
  // one of 32 (optimum 27).
  for (const std::string name : {"blocks/p05", "depot/p03", "elevators/p03"}) {
    const std::string domain = name.substr(0, name.find('/'));
    const test::BenchmarkInstance instance{domain, name.substr(name.find('/') + 1),
                                           *dir / domain / "domain.pddl", *dir / (name + ".pddl")};
    test::TempDir tmp;
    const Solved as_found = plan_and_validate(instance, {"--no-improve"}, tmp);
    const Solved improved = plan_and_validate(instance, {}, tmp);
    INFO(name);
    CHECK(improved.cost < as_found.cost);
    CHECK(improved.summary["first_cost"] == as_found.cost);
  }
}

TEST_CASE("mars plan --anytime keeps the best plan whole in its files at every moment",
          "[planner][benchmarks][anytime]") {
  const auto dir = test::benchmarks_dir();
  if (!dir) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const test::BenchmarkInstance instance{"depot", "p04", *dir / "depot/domain.pddl",
                                         *dir / "depot/p04.pddl"};
  test::TempDir tmp;
  const fs::path json = tmp / "plan.json", ipc = tmp / "plan.ipc";
  std::atomic<bool> done{false};
  auto run = std::async(std::launch::async, [&] {
    auto out = test::run_mars({"-q", "plan", instance.domain.string(), instance.problem.string(),
                               "--anytime", "--time-limit", "8", "-o", json.string(), "--ipc",
                               ipc.string()});
    done = true;
    return out;
  });
  // Whenever the files are there they hold a whole plan, never a worse one than before.
  std::vector<long long> seen;
  while (!done) {
    if (fs::exists(json)) {
      const planner::PlanFile file = planner::read_plan_file(json.string());  // executes it
      if (seen.empty() || file.plan.cost != seen.back()) seen.push_back(file.plan.cost);
      const std::string text = test::read_text(ipc);
      CHECK(text.find("; cost = ") != std::string::npos);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto out = run.get();
  INFO(out.err);
  REQUIRE(out.exit_code == 0);  // the time limit ends an anytime search that has a plan
  const nlohmann::json summary = summary_of(out);
  REQUIRE(!seen.empty());
  CHECK(std::is_sorted(seen.rbegin(), seen.rend()));
  CHECK(seen.back() == summary["cost"]);
  const planner::PlanFile file = check_plan_file(json);
  validate_against_pddl(instance.domain, instance.problem, ipc, file.plan.cost);
  CHECK(file.plan.cost < summary["first_cost"].get<long long>());
  CHECK(file.search["config"]["anytime"] == true);
  bool restarted = false;
  for (const auto& phase : file.search["phases"])
    if (phase["phase"] == "lazy-wastar") restarted = true;
  CHECK(restarted);
}

TEST_CASE("mars plan --anytime on small benchmark problems: valid plans, no worse than the first",
          "[planner][benchmarks][anytime]") {
  for (const auto& instance : small_instances(1)) {
    test::TempDir dir;
    const Solved anytime = plan_and_validate(instance, {"--anytime", "--time-limit", "3"}, dir);
    INFO(instance.domain_name << " " << instance.problem_name);
    CHECK(anytime.cost <= anytime.summary["first_cost"].get<long long>());
    CHECK(anytime.summary["found_by"].is_string());
  }
}
