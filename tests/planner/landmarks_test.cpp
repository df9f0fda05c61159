// RHW landmarks on the benchmark problems: what was found holds on the plans of two
// different searches, in its orderings, and the default search uses it.
#include "planner/landmarks.h"

#include <catch2/catch.hpp>
#include <map>

#include "core/limits.h"
#include "landmark_checks.h"
#include "planner/search.h"
#include "sas/load.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::planner;

TEST_CASE("RHW landmarks and their orderings hold on plans of benchmark problems",
          "[planner][landmarks][benchmarks]") {
  std::map<std::string, int> taken;
  int checked = 0, disjunctive = 0, reasonable = 0;
  for (const auto& instance : mars::test::benchmark_instances()) {
    if (taken[instance.domain_name]++ >= 2) continue;
    INFO(instance.domain_name << " " << instance.problem_name);
    ResourceLimits limits(120.0, std::nullopt);
    const sas::LoadedTask loaded =
        sas::load_task_inputs({instance.domain.string(), instance.problem.string()}, {}, limits);
    const sas::Task& task = loaded.task;
    const LandmarkCount count(task, find_landmarks(task), CostType::One);
    for (const Landmark& lm : count.graph().landmarks) disjunctive += lm.disjunctive;
    for (const LandmarkEdge& e : count.graph().orderings)
      reasonable += e.type == LandmarkOrdering::Reasonable;
    CHECK(count.graph().num_landmarks() >= static_cast<int>(task.goal.size()));
    for (const char* search : {"lama", "lazy-gbfs"}) {
      SearchConfig config;
      config.search = search;
      ResourceLimits search_limits(120.0, std::nullopt);
      const SearchResult result = solve(task, config, search_limits);
      REQUIRE(result.status == SearchStatus::Solved);
      planner::test::check_landmarks_on_plan(task, count, result.plan->operators);
    }
    ++checked;
  }
  if (checked == 0) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  // The benchmark set has predicates whose first achievers share no single
  // precondition (disjunctive landmarks), and goals that interfere (reasonable orders).
  CHECK(disjunctive > 0);
  CHECK(reasonable > 0);
}
