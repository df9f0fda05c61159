// Fact landmarks and the landmark-sum heuristic of LAMA's first iteration. Landmarks are
// found as Richter, Helmert & Westphal (2008) do (back-chaining from the goals over the
// shared preconditions of all possible first achievers, disjunctive landmarks over one
// predicate, domain-transition-graph lookahead), with natural and greedy-necessary
// orderings, then reasonable orderings as Hoffmann, Porteous & Sebastia (2004) approximate
// them. The heuristic is path-dependent: per state it keeps which landmarks were reached
// on the way (past) and which still have to be reached (future, including past ones
// needed again).
#pragma once

#include <cstdint>
#include <vector>

#include "planner/heuristic.h"
#include "sas/task.h"

namespace mars::planner {

// Weakest first: a stronger ordering between the same two landmarks replaces a weaker.
// greedy-necessary A -> B: A holds right before B first holds, on every plan;
// natural: A holds some time before B first holds; reasonable: reaching B before A
// means B has to be undone and reached again.
enum class LandmarkOrdering : std::uint8_t { Reasonable, Natural, GreedyNecessary };

struct Landmark {
  std::vector<sas::Fact> facts;  // one fact, or 2-4 for a disjunctive landmark
  bool disjunctive = false;
  bool is_goal = false;                 // a goal fact (simple landmarks only)
  std::vector<int> possible_achievers;  // operators with an effect on one of the facts
  std::vector<int> first_achievers;     // those that can make it true the first time
  bool holds(const std::vector<int>& state) const {
    for (const sas::Fact& f : facts)
      if (state[f.var] == f.value) return true;
    return false;
  }
};

struct LandmarkEdge {
  int from = 0;
  int to = 0;
  LandmarkOrdering type = LandmarkOrdering::Natural;
};

struct LandmarkGraph {
  std::vector<Landmark> landmarks;
  std::vector<LandmarkEdge> orderings;  // at most one per (from, to)
  int num_landmarks() const { return static_cast<int>(landmarks.size()); }
};

// RHW landmarks with reasonable orderings. The goal facts are always among them; on very
// large tasks the back-chaining stops after a work budget (what was found stays valid).
LandmarkGraph find_landmarks(const sas::Task& task);

// The landmark-sum heuristic (Fast Downward's landmark_sum, LAMA's count under unit
// costs): the sum over future landmarks of their cheapest (first) achiever's cost.
// Per state it needs 2 * words() 64-bit words: past landmarks, then future ones.
class LandmarkCount {
 public:
  LandmarkCount(const sas::Task& task, LandmarkGraph graph, CostType cost_type);
  int num_landmarks() const { return graph_.num_landmarks(); }
  int words() const { return words_; }
  const LandmarkGraph& graph() const { return graph_; }
  // Landmarks of the initial state: those true in it are past (and future too when
  // something is ordered before them), the others future.
  void initial(const std::vector<int>& state, std::uint64_t* data) const;
  // Progresses `parent`'s data over a transition into `state`.
  void successor(const std::uint64_t* parent, const std::vector<int>& state,
                 std::uint64_t* data) const;
  // The sum, or Heuristic::kDeadEnd when a landmark that must still be reached has no
  // achiever left.
  int evaluate(const std::vector<int>& state, const std::uint64_t* data) const;
  // Whether `op`, applied in `state`, makes a fact of a future landmark true.
  bool achieves_future(const sas::Operator& op, const std::vector<int>& state,
                       const std::uint64_t* data) const;

 private:
  static bool has(const std::uint64_t* bits, int i) { return (bits[i >> 6] >> (i & 63)) & 1u; }
  static void set(std::uint64_t* bits, int i) { bits[i >> 6] |= 1ULL << (i & 63); }
  static void reset(std::uint64_t* bits, int i) { bits[i >> 6] &= ~(1ULL << (i & 63)); }

  LandmarkGraph graph_;
  int words_ = 1;
  std::vector<int> goal_landmarks_;
  std::vector<std::pair<int, int>> greedy_necessary_;  // (tail, head)
  std::vector<std::pair<int, int>> reasonable_;        // (tail, head)
  std::vector<char> has_parents_;
  std::vector<int> offsets_;                         // var -> first fact id
  std::vector<std::vector<int>> landmarks_of_fact_;  // fact id -> landmarks with it
  std::vector<int> first_cost_;                      // cheapest first achiever; kNoAchiever if none
  std::vector<int> possible_cost_;  // cheapest possible achiever; kNoAchiever if none
  static constexpr int kNoAchiever = -1;
};

}  // namespace mars::planner
