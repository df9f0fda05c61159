// End to end: what `mars plan` writes (plan.json and the IPC file) is checked by
// `mars validate` against the PDDL, on the shipped Mars problems and small benchmarks.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/validate/helpers.h"

namespace fs = std::filesystem;
using mars::test::run_mars;

namespace {

void plan_and_validate(const fs::path& domain, const fs::path& problem) {
  mars::test::TempDir dir;
  const std::string json = (dir / "plan.json").string(), ipc = (dir / "plan.ipc").string();
  const auto plan = run_mars({"-q", "plan", domain.string(), problem.string(), "-o", json, "--ipc",
                              ipc, "--time-limit", "60"});
  INFO(problem.string() << "\n" << plan.err);
  REQUIRE(plan.exit_code == 0);
  const auto summary = nlohmann::json::parse(plan.out);
  const std::string expected =
      fmt::format("valid, {} step{}, cost {}\n", summary["length"].get<int>(),
                  summary["length"].get<int>() == 1 ? "" : "s", summary["cost"].get<long long>());
  for (const auto& file : {json, ipc}) {
    const auto check = run_mars({"-q", "validate", domain.string(), problem.string(), file});
    INFO(file << "\n" << check.out << check.err);
    CHECK(check.exit_code == 0);
    CHECK(check.out == expected);
  }
}

}  // namespace

TEST_CASE("plans of the shipped Mars problems are valid", "[validate][planner]") {
  const fs::path root = mars::test::source_dir();
  for (const char* problem : {"paper", "p01", "p02", "p03"}) {
    DYNAMIC_SECTION(problem) {
      plan_and_validate(root / "domains" / "mars" / "domain.pddl",
                        root / "problems" / "mars" / (std::string(problem) + ".pddl"));
    }
  }
}

TEST_CASE("plans of small benchmark problems are valid", "[validate][planner][benchmarks]") {
  const auto instances = mars::test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmarks folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  for (const auto& instance : instances) {
    if (instance.problem_name != "p01") continue;
    DYNAMIC_SECTION(instance.domain_name) { plan_and_validate(instance.domain, instance.problem); }
  }
}
