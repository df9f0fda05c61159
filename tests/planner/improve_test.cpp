// Plan improvement and LAMA's restarts on the toy tasks: action elimination removes a
// detour and leaves no redundant step, a neighbourhood that holds the whole state space
// gives the optimal plan, a bounded weighted A* finds only cheaper plans and proves the
// optimum when there is none, and the anytime search ends proven optimal on small tasks.
#include <catch2/catch.hpp>
#include <random>

#include "core/error.h"
#include "core/limits.h"
#include "planner/action_elimination.h"
#include "planner/anytime_search.h"
#include "planner/heuristic.h"
#include "planner/lazy_search.h"
#include "planner/plan.h"
#include "planner/plan_history.h"
#include "planner/plan_improvement.h"
#include "planner/plan_kernels.h"
#include "planner/plan_neighbourhood.h"
#include "planner/search.h"
#include "planner/sub_limits.h"
#include "toy_tasks.h"

using namespace mars;
using namespace mars::planner;

namespace {

ResourceLimits minute() { return ResourceLimits(60.0, std::nullopt); }

void require_plan(const sas::Task& task, const Plan& plan) {
  const auto states = execute(task, task.initial_state, plan.operators);
  REQUIRE(satisfies_goal(task, states.back()));
  long long cost = 0;
  for (int op : plan.operators) cost += task.operators[op].cost;
  REQUIRE(cost == plan.cost);
}

long long optimal_cost(const sas::Task& task) {
  SearchConfig config;
  config.optimal = true;
  ResourceLimits limits = minute();
  const SearchResult result = solve(task, config, limits);
  REQUIRE(result.status == SearchStatus::Solved);
  return result.plan->cost;
}

Plan first_plan(const sas::Task& task, const std::string& search = "gbfs") {
  SearchConfig config;
  config.search = search;
  ResourceLimits limits = minute();
  const SearchResult result = solve(task, config, limits);
  REQUIRE(result.status == SearchStatus::Solved);
  return *result.plan;
}

// An operator applicable in the initial state and one that undoes it: a detour of two
// steps that leads back where it started.
std::pair<int, int> there_and_back(const sas::Task& task) {
  for (int a = 0; a < task.num_operators(); ++a) {
    if (!is_applicable(task, task.initial_state, a)) continue;
    const auto there = successor(task, task.initial_state, a);
    for (int b = 0; b < task.num_operators(); ++b)
      if (is_applicable(task, there, b) && successor(task, there, b) == task.initial_state)
        return {a, b};
  }
  FAIL("no operator with an inverse in the initial state");
  return {-1, -1};
}

Plan with_cost(const sas::Task& task, std::vector<int> ops) {
  Plan plan{std::move(ops), 0};
  for (int op : plan.operators) plan.cost += task.operators[op].cost;
  return plan;
}

}  // namespace

TEST_CASE("action elimination removes a detour and leaves no redundant step",
          "[planner][improve]") {
  for (const sas::Task& task : {test::grid_task(5), test::logistics_task(3, 2)}) {
    const Plan optimal = first_plan(task, "astar");
    const auto [there, back] = there_and_back(task);
    std::vector<int> detour{there, back};
    detour.insert(detour.end(), optimal.operators.begin(), optimal.operators.end());
    const Plan long_way = with_cost(task, detour);
    require_plan(task, long_way);
    ResourceLimits limits = minute();
    const Plan short_way = eliminate_actions(task, long_way, limits);
    require_plan(task, short_way);
    CHECK(short_way.cost == optimal.cost);
    CHECK(short_way.operators.size() == optimal.operators.size());
    // A fixpoint: what is left cannot lose another step.
    const Plan again = eliminate_actions(task, short_way, limits);
    CHECK(again.operators == short_way.operators);
  }
}

TEST_CASE("a neighbourhood holding every reachable state gives the optimal plan",
          "[planner][improve]") {
  for (const sas::Task& task : {test::grid_task(6), test::logistics_task(2, 2)}) {
    const Plan greedy = first_plan(task);
    PlanNeighbourhoodSearch search(task);
    search.centre(greedy, 1'000'000);
    ResourceLimits limits = minute();
    const SearchResult result = search.run(limits);
    REQUIRE(result.status == SearchStatus::Solved);
    require_plan(task, *result.plan);
    CHECK(search.exhausted());
    CHECK(result.plan->cost == optimal_cost(task));
  }
}

TEST_CASE("a small neighbourhood never makes the plan worse", "[planner][improve]") {
  const sas::Task task = test::logistics_task(4, 4);
  const Plan greedy = first_plan(task);
  PlanNeighbourhoodSearch search(task);
  long long expanded = 0, previous_size = 0;
  for (long long size : {1LL, 50LL, 400LL, 400LL}) {
    search.centre(greedy, size);
    ResourceLimits limits = minute();
    const SearchResult result = search.run(limits);
    REQUIRE(result.status == SearchStatus::Solved);
    require_plan(task, *result.plan);
    CHECK(result.plan->cost <= greedy.cost);
    CHECK_FALSE(search.exhausted());
    // Every state of the plan is expanded, whatever the size; a round of the size before
    // expands nothing new (the graph is kept).
    CHECK(search.expanded() >= static_cast<long long>(greedy.operators.size()));
    if (size == previous_size) CHECK(search.expanded() == expanded);
    expanded = search.expanded();
    previous_size = size;
  }
}

TEST_CASE("improvement records its phases and ends optimal on a small task", "[planner][improve]") {
  const sas::Task task = test::logistics_task(3, 2);
  std::vector<long long> heard;
  PlanHistory history([&](const Plan& best, const PlanHistory&) { heard.push_back(best.cost); });
  const Plan greedy = first_plan(task);
  history.record(PlanPhase("search"), greedy);
  ResourceLimits limits = minute();
  const ImproveOutcome outcome = improve_plan(task, ImproveOptions{}, limits, history);
  REQUIRE(history.best);
  require_plan(task, *history.best);
  CHECK(outcome.optimal);
  CHECK(history.best->cost == optimal_cost(task));
  const std::vector<PlanPhase>& phases = history.phases;
  REQUIRE(phases.size() >= 3);
  CHECK(phases[0].phase == "search");
  CHECK(phases[1].phase == "action-elimination");
  // The improvement's first phase says its budget (the default's minimum, this early in
  // the run); no later phase repeats it.
  CHECK(phases[1].budget_s == ImproveOptions{}.min_time_s);
  for (std::size_t i = 2; i < phases.size(); ++i) CHECK(!phases[i].budget_s);
  CHECK(phases.back().phase == "plan-neighbourhood");
  CHECK(phases.back().best_cost == history.best->cost);
  // The listener heard every better plan, in order, and nothing else.
  REQUIRE(!heard.empty());
  CHECK(heard.front() == greedy.cost);
  CHECK(heard.back() == history.best->cost);
  CHECK(std::is_sorted(heard.rbegin(), heard.rend()));
  if (greedy.cost > history.best->cost) CHECK(history.found_by != "search");
}

TEST_CASE("a bounded weighted A* finds only cheaper plans and proves there is none",
          "[planner][anytime]") {
  for (const sas::Task& task : {test::logistics_task(3, 2), test::grid_task(5)}) {
    const long long optimum = optimal_cost(task);
    auto run = [&](long long bound) {
      LazyOptions options;
      options.weight = 1;
      options.reopen_closed = true;
      options.bound = bound;
      LazySearch search(task, make_heuristic("ff", task, CostType::PlusOne), nullptr,
                        CostType::Normal, options);
      ResourceLimits limits = minute();
      return search.run(limits);
    };
    const SearchResult at_optimum = run(optimum);
    CHECK(at_optimum.status == SearchStatus::Unsolvable);
    const SearchResult above = run(optimum + 1);
    REQUIRE(above.status == SearchStatus::Solved);
    require_plan(task, *above.plan);
    CHECK(above.plan->cost == optimum);
  }
}

TEST_CASE("the anytime search improves on the first plan until it is proven optimal",
          "[planner][anytime]") {
  for (const sas::Task& task : {test::logistics_task(3, 3), test::grid_task(6)}) {
    SearchConfig config;
    config.anytime = true;
    long long last_heard = -1;
    int heard = 0;
    ResourceLimits limits = minute();
    const SearchResult result = solve(task, config, limits, [&](const Plan& best, const auto&) {
      if (last_heard >= 0) CHECK(best.cost <= last_heard);
      last_heard = best.cost;
      ++heard;
    });
    REQUIRE(result.status == SearchStatus::Solved);
    require_plan(task, *result.plan);
    CHECK(result.proven_optimal);
    CHECK(result.plan->cost == optimal_cost(task));
    CHECK(last_heard == result.plan->cost);
    CHECK(heard >= 1);
    REQUIRE(result.phases.size() >= 2);
    CHECK(result.phases[0].phase == "search");
    CHECK(result.phases.back().phase == "lazy-wastar");
    CHECK_FALSE(result.phases.back().cost);  // the last restart found nothing cheaper
    CHECK(result.phases.back().weight.value_or(0) >= 1);
  }
}

TEST_CASE("a part's limits keep the whole run's CPU budget", "[planner][improve]") {
  ResourceLimits outer = minute();
  outer.limit_thread_cpu(0.2);
  const ResourceLimits more = limits_within(outer, std::nullopt, 5.0);
  REQUIRE(more.thread_cpu_left());
  CHECK(*more.thread_cpu_left() <= 0.2);
  const ResourceLimits less = limits_within(outer, std::nullopt, 0.05);
  CHECK(*less.thread_cpu_left() <= 0.05);
  REQUIRE(less.time_limit_seconds());
  CHECK(*less.time_limit_seconds() <= 60.0);
  CHECK_FALSE(limits_within(minute(), std::nullopt).thread_cpu_left());
}

// The default's improvement, with neighbourhoods so small and patience so short that they
// stall at once: LAMA's restarts run inside the same budget and end with the plan proven
// optimal; the budget is recorded once, every restart says it ran within it.
TEST_CASE("the default's restarts run within the improvement's budget", "[planner][improve]") {
  for (const sas::Task& task : {test::logistics_task(3, 3), test::grid_task(6)}) {
    SearchConfig config;
    config.improve = true;
    config.improve_options.first_expansions = 1;
    config.improve_options.patience = 1;
    config.improve_options.time_s = 30.0;  // CPU seconds: far more than these tasks need
    ResourceLimits limits = minute();
    const SearchResult result = solve(task, config, limits);
    REQUIRE(result.status == SearchStatus::Solved);
    require_plan(task, *result.plan);
    CHECK(result.proven_optimal);
    CHECK(result.plan->cost == optimal_cost(task));
    const std::vector<PlanPhase>& phases = result.phases;
    REQUIRE(phases.size() >= 3);
    CHECK(phases[0].phase == "search");
    REQUIRE(phases[0].cost);
    CHECK(*phases[0].cost >= result.plan->cost);
    int budgets = 0, restarts = 0;
    for (const PlanPhase& phase : phases) {
      budgets += phase.budget_s.has_value();
      if (phase.phase == "lazy-wastar" || phase.phase == "lazy-greedy") {
        ++restarts;
        CHECK(phase.in_budget);
        REQUIRE(phase.bound);
        CHECK(*phase.bound >= result.plan->cost);
      }
      CHECK(phase.cpu_s >= 0.0);
    }
    CHECK(budgets == 1);
    REQUIRE(phases[1].budget_s);
    CHECK(*phases[1].budget_s <= 30.0);
    CHECK(restarts >= 1);
    CHECK_FALSE(phases.back().cost);  // the last restart found nothing cheaper

    config.improve_options.restarts = false;
    ResourceLimits again = minute();
    const SearchResult alone = solve(task, config, again);
    REQUIRE(alone.status == SearchStatus::Solved);
    for (const PlanPhase& phase : alone.phases) {
      const std::string& name = phase.phase;
      CHECK((name == "search" || name == "action-elimination" || name == "plan-neighbourhood"));
    }
    CHECK(alone.plan->cost >= result.plan->cost);
  }
}

TEST_CASE("a spent CPU budget stops the default's improvement at once", "[planner][improve]") {
  const sas::Task task = test::logistics_task(3, 3);
  SearchConfig config;
  config.improve = true;
  config.improve_options.first_expansions = 1;
  config.improve_options.patience = 1;
  config.improve_options.time_s = 0.0;
  ResourceLimits limits = minute();
  const SearchResult result = solve(task, config, limits);
  REQUIRE(result.status == SearchStatus::Solved);
  require_plan(task, *result.plan);
  // The first elimination runs (it is what records the budget), then nothing more.
  REQUIRE(result.phases.size() == 2);
  CHECK(result.phases[1].phase == "action-elimination");
  CHECK(result.phases[1].budget_s == 0.0);
  REQUIRE(result.phases[0].cost);
  CHECK(result.plan->cost <= *result.phases[0].cost);
}

TEST_CASE("an anytime search is only for the default search (--anytime)", "[planner][anytime]") {
  SearchConfig config;
  config.anytime = true;
  config.optimal = true;
  CHECK_THROWS_AS(resolve_config(config), UsageError);
  config.optimal = false;
  config.search = "gbfs";
  CHECK_THROWS_AS(resolve_config(config), UsageError);
}

TEST_CASE("every state that satisfies a kernel finishes with the rest of the plan",
          "[planner][improve][kernels]") {
  // Conditional effects too: each light flips only when its switch is on.
  for (const sas::Task& task :
       {test::conditional_task(4), test::logistics_task(3, 3), test::grid_task(5)}) {
    const Plan plan = first_plan(task);
    const PlanKernels k = plan_kernels(task, plan);
    const auto states = execute(task, task.initial_state, plan.operators);
    REQUIRE(k.kernels.size() == plan.operators.size() + 1);
    CHECK(k.kernels.back() == task.goal);
    CHECK(k.suffix_cost.front() == plan.cost);
    std::mt19937 rng(17);
    int changed = 0;
    for (std::size_t i = 0; i <= plan.operators.size(); ++i) {
      REQUIRE(satisfies(states[i], k.kernels[i]));
      for (int round = 0; round < 20; ++round) {
        // s_i with every variable the kernel leaves free set at random.
        std::vector<int> state = states[i];
        std::vector<bool> fixed(task.variables.size(), false);
        for (const sas::Fact& f : k.kernels[i]) fixed[f.var] = true;
        for (std::size_t v = 0; v < state.size(); ++v)
          if (!fixed[v]) state[v] = static_cast<int>(rng() % task.variables[v].domain_size());
        changed += state != states[i];
        const std::vector<int> rest(plan.operators.begin() + static_cast<std::ptrdiff_t>(i),
                                    plan.operators.end());
        const auto after = execute(task, state, rest);  // throws if a step is not applicable
        REQUIRE(satisfies_goal(task, after.back()));
      }
    }
    CHECK(changed > 0);  // the kernels did leave something free
  }
}

TEST_CASE("on the same graph, paths to kernels are never worse than paths to goal states",
          "[planner][improve][kernels]") {
  // The exploration does not depend on the kernels; the goal is the last kernel, so the
  // kernels' answer is the cheapest over more ends.
  const sas::Task task = test::logistics_task(4, 4);
  const Plan greedy = first_plan(task);
  for (long long size : {1LL, 200LL, 2000LL}) {
    PlanNeighbourhoodSearch with_kernels(task, true), exact(task, false);
    with_kernels.centre(greedy, size);
    exact.centre(greedy, size);
    ResourceLimits a = minute(), b = minute();
    const SearchResult r1 = with_kernels.run(a), r2 = exact.run(b);
    REQUIRE(r1.status == SearchStatus::Solved);
    REQUIRE(r2.status == SearchStatus::Solved);
    require_plan(task, *r1.plan);
    require_plan(task, *r2.plan);
    CHECK(r1.plan->cost <= r2.plan->cost);
    CHECK(r2.plan->cost <= greedy.cost);
  }
}
