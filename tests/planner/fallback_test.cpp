// The fallback of the default search: on depot p05 the first successor order leads
// the search astray (Fast Downward's lama-first needs 30 092 expansions; mars's search
// with the first order alone, 461 690); the second search with the other order that
// joins it when it stalls finds a plan after a few ten thousand.
#include <catch2/catch.hpp>

#include "core/limits.h"
#include "planner/plan.h"
#include "planner/search.h"
#include "sas/load.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::planner;

TEST_CASE("a stalled search is joined by one with the other successor order",
          "[planner][fallback][benchmarks]") {
  const auto dir = mars::test::benchmarks_dir();
  if (!dir) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  ResourceLimits load_limits(60.0, std::nullopt);
  const sas::Task task = sas::load_task_inputs({(*dir / "depot/domain.pddl").string(),
                                                (*dir / "depot/p05.pddl").string()},
                                               {}, load_limits)
                             .task;
  auto run = [&](bool fallback, double seconds) {
    SearchConfig config;
    config.fallback = fallback;
    ResourceLimits limits(seconds, std::nullopt);
    return solve(task, config, limits);
  };
  const SearchResult with = run(true, 120);
  REQUIRE(with.status == SearchStatus::Solved);
  const auto states = execute(task, task.initial_state, with.plan->operators);
  CHECK(satisfies_goal(task, states.back()));
  CHECK(with.statistics.expanded < 100000);
  // Alone, the first order needs far more (or does not finish within 30 s).
  const SearchResult alone = run(false, 30);
  CHECK((alone.status != SearchStatus::Solved ||
         alone.statistics.expanded > 4 * with.statistics.expanded));
}
