// `mars plan` end to end: on .sas files written from the toy tasks, on small benchmark
// problems and on the shipped Mars domain. Every plan is executed on its SAS+ task and
// validated against the PDDL by the independent validator.
#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>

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
                                ipc.string(),
                                "--time-limit",
                                "120"};
  args.insert(args.end(), extra.begin(), extra.end());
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
