#include "landmark_checks.h"

#include <catch2/catch.hpp>

#include "planner/plan.h"

namespace mars::planner::test {

namespace {

// First step (state index) at which `lm` holds along `states`, -1 if never.
int first_holds(const Landmark& lm, const std::vector<std::vector<int>>& states) {
  for (std::size_t t = 0; t < states.size(); ++t)
    if (lm.holds(states[t])) return static_cast<int>(t);
  return -1;
}

}  // namespace

void check_landmarks_on_plan(const sas::Task& task, const LandmarkCount& count,
                             const std::vector<int>& plan) {
  const LandmarkGraph& graph = count.graph();
  const auto states = execute(task, task.initial_state, plan);
  std::vector<int> first;
  for (const Landmark& lm : graph.landmarks) {
    first.push_back(first_holds(lm, states));
    REQUIRE(first.back() >= 0);
  }
  for (const LandmarkEdge& e : graph.orderings) {
    if (e.type == LandmarkOrdering::Reasonable || first[e.to] == 0) continue;
    INFO("ordering " << e.from << " -> " << e.to << " type " << static_cast<int>(e.type));
    CHECK(first[e.from] < first[e.to]);
    if (e.type == LandmarkOrdering::GreedyNecessary)
      CHECK(graph.landmarks[e.from].holds(states[first[e.to] - 1]));
  }
  std::vector<std::uint64_t> data(2 * count.words()), next(2 * count.words());
  count.initial(states[0], data.data());
  CHECK(count.evaluate(states[0], data.data()) != Heuristic::kDeadEnd);
  for (std::size_t t = 1; t < states.size(); ++t) {
    count.successor(data.data(), states[t], next.data());
    data.swap(next);
    CHECK(count.evaluate(states[t], data.data()) != Heuristic::kDeadEnd);
  }
}

}  // namespace mars::planner::test
