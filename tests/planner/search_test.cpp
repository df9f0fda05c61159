// Engines and heuristics on the toy tasks: plans are executable and reach the goal, A*
// agrees on the optimum across admissible heuristics, h^max <= LM-cut <= h* on sampled
// states, unsolvable tasks are proven so, limits stop cleanly.
#include "planner/search.h"

#include <catch2/catch.hpp>
#include <random>

#include "core/error.h"
#include "landmark_checks.h"
#include "planner/heuristic.h"
#include "planner/int_packer.h"
#include "planner/landmarks.h"
#include "planner/open_list.h"
#include "planner/plan.h"
#include "planner/relaxation.h"
#include "planner/state_registry.h"
#include "planner/successor_generator.h"
#include "sas/task.h"
#include "toy_tasks.h"

using namespace mars;
using namespace mars::planner;

namespace {

SearchResult run(const sas::Task& task, const std::string& search, const std::string& heuristic,
                 int weight = 1) {
  SearchConfig config;
  config.search = search;
  config.heuristic = heuristic;
  config.weight = weight;
  ResourceLimits limits(60.0, std::nullopt);
  return solve(task, config, limits);
}

void require_valid(const sas::Task& task, const SearchResult& result) {
  REQUIRE(result.status == SearchStatus::Solved);
  REQUIRE(result.plan);
  const auto states = execute(task, task.initial_state, result.plan->operators);
  REQUIRE(satisfies_goal(task, states.back()));
  long long cost = 0;
  for (int op : result.plan->operators) cost += task.operators[op].cost;
  REQUIRE(cost == result.plan->cost);
}

std::vector<sas::Task> toy_tasks() {
  return {test::grid_task(4), test::grid_task(6), test::logistics_task(2, 2),
          test::logistics_task(3, 2), test::conditional_task(3)};
}

// States reached by random walks from the initial state.
std::vector<std::vector<int>> sample_states(const sas::Task& task, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<int>> out;
  for (int i = 0; i < count; ++i) {
    std::vector<int> state = task.initial_state;
    const int steps = static_cast<int>(rng() % 12);
    for (int s = 0; s < steps; ++s) {
      std::vector<int> applicable;
      for (int op = 0; op < task.num_operators(); ++op)
        if (is_applicable(task, state, op)) applicable.push_back(op);
      if (applicable.empty()) break;
      state = successor(task, state, applicable[rng() % applicable.size()]);
    }
    out.push_back(state);
  }
  return out;
}

}  // namespace

TEST_CASE("int packer round-trips values of mixed domain sizes", "[planner][packer]") {
  const std::vector<int> domains{2, 3, 17, 1, 256, 5, 1000, 2, 2, 70000};
  IntPacker packer(domains);
  std::vector<PackedWord> buffer(packer.num_words());
  std::mt19937 rng(7);
  for (int round = 0; round < 200; ++round) {
    std::vector<int> values;
    for (int d : domains) values.push_back(static_cast<int>(rng() % d));
    packer.pack(values, buffer.data());
    std::vector<int> back;
    packer.unpack(buffer.data(), back);
    REQUIRE(back == values);
  }
  // 1+2+5+0+8+3+10+1+1+17 = 48 bits: two words, never straddling.
  CHECK(packer.num_words() == 2);
}

TEST_CASE("state registry stores each state once and finds it again", "[planner][registry]") {
  IntPacker packer({4, 4, 4});
  StateRegistry registry(packer);
  std::vector<PackedWord> buffer(packer.num_words());
  for (int round = 0; round < 2; ++round)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) {
          packer.pack({a, b, c}, buffer.data());
          const auto [id, is_new] = registry.insert(buffer.data());
          CHECK(is_new == (round == 0));
          CHECK(id == a * 16 + b * 4 + c);
          std::vector<int> values;
          registry.unpack(id, values);
          CHECK(values == std::vector<int>{a, b, c});
        }
  CHECK(registry.size() == 64);
}

TEST_CASE("successor generator returns exactly the applicable operators", "[planner][succgen]") {
  for (const sas::Task& task : toy_tasks()) {
    SuccessorGenerator generator(task);
    for (const auto& state : sample_states(task, 50, 3)) {
      std::vector<int> expected, got;
      for (int op = 0; op < task.num_operators(); ++op)
        if (is_applicable(task, state, op)) expected.push_back(op);
      generator.applicable_operators(state, got);
      std::sort(got.begin(), got.end());
      REQUIRE(got == expected);
    }
  }
}

TEST_CASE("every search and heuristic finds valid plans on the toy tasks", "[planner][search]") {
  const std::vector<std::pair<std::string, std::string>> configs{
      {"default", "default"},     {"lazy-gbfs", "ff"},    {"lazy-gbfs", "hadd"},
      {"lazy-gbfs", "goalcount"}, {"gbfs", "ff"},         {"gbfs", "hadd"},
      {"astar", "blind"},         {"astar", "hmax"},      {"astar", "lmcut"},
      {"wastar", "ff"},           {"astar", "goalcount"}, {"lama", "default"}};
  for (const sas::Task& task : toy_tasks()) {
    sas::validate(task);
    for (const auto& [search, heuristic] : configs) {
      INFO(search << " " << heuristic);
      require_valid(task, run(task, search, heuristic, 3));
    }
  }
}

TEST_CASE("A* with blind, h^max and LM-cut agree on the optimal cost", "[planner][optimal]") {
  for (const sas::Task& task : toy_tasks()) {
    const SearchResult blind = run(task, "astar", "blind");
    const SearchResult hmax = run(task, "astar", "hmax");
    const SearchResult lmcut = run(task, "astar", "lmcut");
    require_valid(task, blind);
    require_valid(task, hmax);
    require_valid(task, lmcut);
    CHECK(blind.plan->cost == hmax.plan->cost);
    CHECK(blind.plan->cost == lmcut.plan->cost);
    // Better heuristics expand no more states than blind search.
    CHECK(lmcut.statistics.expanded <= blind.statistics.expanded);
  }
  // Worked out by hand: 3 moves to the key, pick it up, 1 move, open the door, 2 moves.
  CHECK(run(test::grid_task(4), "astar", "lmcut").plan->cost == 8);
}

namespace {

bool has_conditional_effects(const sas::Task& task) {
  for (const sas::Operator& op : task.operators)
    for (const sas::Effect& e : op.effects)
      if (!e.conditions.empty()) return true;
  return false;
}

}  // namespace

TEST_CASE("h^max <= LM-cut <= h* on sampled states", "[planner][admissible]") {
  for (const sas::Task& task : toy_tasks()) {
    // LM-cut drops effect conditions (h^max keeps them), so with conditional effects
    // both are only bounded by h*, not ordered.
    const bool ordered = !has_conditional_effects(task);
    auto hmax = make_heuristic("hmax", task, CostType::Normal);
    auto lmcut = make_heuristic("lmcut", task, CostType::Normal);
    auto hadd = make_heuristic("hadd", task, CostType::Normal);
    auto ff = make_heuristic("ff", task, CostType::Normal);
    for (const auto& state : sample_states(task, 30, 11)) {
      sas::Task from = task;
      from.initial_state = state;
      const SearchResult exact = run(from, "astar", "blind");
      const int a = hmax->evaluate(state);
      const int b = lmcut->evaluate(state);
      if (exact.status == SearchStatus::Unsolvable) continue;
      REQUIRE(exact.status == SearchStatus::Solved);
      const long long h_star = exact.plan->cost;
      if (ordered) CHECK(a <= b);
      CHECK(a <= h_star);
      CHECK(b <= h_star);
      CHECK(a <= hadd->evaluate(state));
      CHECK(ff->evaluate(state) <= hadd->evaluate(state));
      if (h_star == 0) CHECK(b == 0);
    }
  }
}

TEST_CASE("FF's preferred operators exist off the goal and are applicable",
          "[planner][preferred]") {
  for (const sas::Task& task : toy_tasks()) {
    auto ff = make_heuristic("ff", task, CostType::One);
    REQUIRE(ff->computes_preferred());
    for (const auto& state : sample_states(task, 20, 5)) {
      const int h = ff->evaluate(state);
      if (h == 0 || h == Heuristic::kDeadEnd) continue;
      CHECK_FALSE(ff->preferred_operators().empty());
      for (int op : ff->preferred_operators()) CHECK(is_applicable(task, state, op));
    }
  }
}

TEST_CASE("an unsolvable task is proven unsolvable by every search", "[planner][unsolvable]") {
  const sas::Task task = test::unsolvable_task();
  for (const char* search : {"default", "astar", "gbfs"}) {
    for (const char* heuristic : {"blind", "ff", "lmcut"}) {
      INFO(search << " " << heuristic);
      CHECK(run(task, search, heuristic).status == SearchStatus::Unsolvable);
    }
  }
  // Dead end found by the heuristic at the root, and by exhausting the space.
  auto lmcut = make_heuristic("lmcut", task, CostType::Normal);
  CHECK(lmcut->evaluate(task.initial_state) == Heuristic::kDeadEnd);
}

TEST_CASE("conditional effects are applied and used by the heuristics", "[planner][conditional]") {
  const sas::Task task = test::conditional_task(3);
  // Light 0 is on at the start and stays disarmed; the optimum: arm l1, arm l2, flip.
  const SearchResult result = run(task, "astar", "lmcut");
  require_valid(task, result);
  CHECK(result.plan->cost == 3);
  CHECK(run(task, "astar", "blind").plan->cost == 3);
}

TEST_CASE("a time limit stops the search cleanly", "[planner][limits]") {
  const sas::Task task = test::logistics_task(6, 8);
  SearchConfig config;
  config.search = "astar";
  config.heuristic = "blind";
  ResourceLimits limits(0.3, std::nullopt);
  const SearchResult result = solve(task, config, limits);
  CHECK(result.status == SearchStatus::OutOfTime);
  CHECK_FALSE(result.plan);
  CHECK(result.statistics.expanded > 0);
}

TEST_CASE("unknown search or heuristic names are usage errors", "[planner][config]") {
  const sas::Task task = test::grid_task(3);
  CHECK_THROWS_AS(run(task, "dfs", "ff"), UsageError);
  CHECK_THROWS_AS(run(task, "astar", "hm2"), UsageError);
  SearchConfig optimal;
  optimal.optimal = true;
  CHECK(resolve_config(optimal).heuristic == "lmcut");
  CHECK(resolve_config(optimal).search == "astar");
  optimal.heuristic = "ff";
  CHECK_THROWS_AS(resolve_config(optimal), UsageError);
}

TEST_CASE("open lists pop the lowest key first, FIFO among equal keys", "[planner][open]") {
  BucketOpenList<int> buckets;
  HeapOpenList<int> heap;
  const std::vector<std::pair<int, int>> pushes{{3, 0}, {1, 1}, {3, 2},      {100000, 3},
                                                {1, 4}, {0, 5}, {100000, 6}, {70000, 7}};
  for (auto [key, value] : pushes) {
    buckets.push(key, value);
    heap.push(key, 0, value);
  }
  const std::vector<int> expected{5, 1, 4, 0, 2, 7, 3, 6};
  std::vector<int> from_buckets, from_heap;
  while (!buckets.empty()) from_buckets.push_back(buckets.pop());
  while (!heap.empty()) from_heap.push_back(heap.pop());
  CHECK(from_buckets == expected);
  CHECK(from_heap == expected);
}

TEST_CASE("landmarks hold on every plan, in their order", "[planner][landmarks]") {
  for (const sas::Task& task : toy_tasks()) {
    const LandmarkCount count(task, find_landmarks(task), CostType::One);
    const LandmarkGraph& graph = count.graph();
    // The goals are landmarks, and the back-chaining finds more before them.
    REQUIRE(graph.num_landmarks() > static_cast<int>(task.goal.size()));
    for (const sas::Fact& g : task.goal) {
      bool found = false;
      for (const Landmark& lm : graph.landmarks)
        found = found || (lm.is_goal && lm.facts == std::vector<sas::Fact>{g});
      CHECK(found);
    }
    for (const char* search : {"astar", "lama", "gbfs"}) {
      const SearchResult result = run(task, search, "default");
      require_valid(task, result);
      test::check_landmarks_on_plan(task, count, result.plan->operators);
    }
    std::vector<std::uint64_t> data(2 * count.words());
    count.initial(task.initial_state, data.data());
    int goals_left = 0;
    for (const sas::Fact& g : task.goal) goals_left += task.initial_state[g.var] != g.value;
    CHECK(count.evaluate(task.initial_state, data.data()) > goals_left);
  }
}

TEST_CASE("the landmark sum recognises a state that cannot reach a goal landmark",
          "[planner][landmarks]") {
  // In the grid task the key is picked up, never dropped: picked up and used for
  // nothing is fine, but a grid without the key-pickup operator cannot reach the goal.
  sas::Task task = test::grid_task(4);
  std::vector<sas::Operator> kept;
  for (const sas::Operator& op : task.operators)
    if (op.name.find("pick") == std::string::npos) kept.push_back(op);
  REQUIRE(kept.size() < task.operators.size());
  task.operators = kept;
  const LandmarkCount count(task, find_landmarks(task), CostType::One);
  std::vector<std::uint64_t> data(2 * count.words());
  count.initial(task.initial_state, data.data());
  CHECK(count.evaluate(task.initial_state, data.data()) == Heuristic::kDeadEnd);
}

TEST_CASE("one relaxed exploration gives the h^max and h^add cost of any set of facts",
          "[planner][relaxation]") {
  for (const sas::Task& task : toy_tasks()) {
    for (const RelaxedCombine combine : {RelaxedCombine::Max, RelaxedCombine::Add}) {
      RelaxationHeuristic h(task, CostType::Normal, combine);
      for (const auto& state : sample_states(task, 15, 17)) {
        const int value = h.evaluate(state);
        h.explore(state);
        // The goal is one set of facts among others: its cost is h.
        CHECK(h.facts_cost(task.goal) == (value == Heuristic::kDeadEnd ? -1 : value));
        for (int var = 0; var < task.num_variables(); ++var) {
          CHECK(h.fact_cost(var, state[var]) == 0);
          CHECK(h.facts_cost({{var, state[var]}}) == 0);
        }
      }
    }
  }
  // The unreachable goal room has no cost.
  const sas::Task task = test::unsolvable_task();
  RelaxationHeuristic h(task, CostType::Normal, RelaxedCombine::Max);
  h.explore(task.initial_state);
  CHECK(h.facts_cost(task.goal) == -1);
}

TEST_CASE("lama without the fallback and with landmark preferred operators finds valid plans",
          "[planner][search]") {
  for (const sas::Task& task : toy_tasks()) {
    for (const bool fallback : {false, true})
      for (const bool landmark_preferred : {false, true}) {
        SearchConfig config;
        config.fallback = fallback;
        config.landmark_preferred = landmark_preferred;
        ResourceLimits limits(60.0, std::nullopt);
        const SearchResult result = solve(task, config, limits);
        INFO("fallback " << fallback << " landmark_preferred " << landmark_preferred);
        require_valid(task, result);
        CHECK(resolve_config(config).to_json()["fallback"] == fallback);
      }
  }
}
