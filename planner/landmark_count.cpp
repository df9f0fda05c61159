// The landmark-sum heuristic over the per-state past/future bitsets (as Fast Downward's
// landmark status manager progresses them).
#include <algorithm>

#include "planner/landmarks.h"

namespace mars::planner {

namespace {

int cheapest(const std::vector<int>& ops, const sas::Task& task, CostType cost_type, int none) {
  int best = none;
  for (int op : ops) {
    const int c = adapted_cost(task.operators[op], cost_type);
    if (best == none || c < best) best = c;
  }
  return best;
}

}  // namespace

LandmarkCount::LandmarkCount(const sas::Task& task, LandmarkGraph graph, CostType cost_type)
    : graph_(std::move(graph)), words_(std::max(1, (graph_.num_landmarks() + 63) / 64)) {
  const int n = graph_.num_landmarks();
  int facts = 0;
  for (const sas::Variable& v : task.variables) {
    offsets_.push_back(facts);
    facts += v.domain_size();
  }
  landmarks_of_fact_.resize(facts);
  for (int i = 0; i < n; ++i)
    for (const sas::Fact& f : graph_.landmarks[i].facts)
      landmarks_of_fact_[offsets_[f.var] + f.value].push_back(i);
  has_parents_.assign(n, 0);
  for (const LandmarkEdge& e : graph_.orderings) {
    has_parents_[e.to] = 1;
    if (e.type == LandmarkOrdering::GreedyNecessary) greedy_necessary_.emplace_back(e.from, e.to);
    if (e.type == LandmarkOrdering::Reasonable) reasonable_.emplace_back(e.from, e.to);
  }
  for (int i = 0; i < n; ++i) {
    const Landmark& lm = graph_.landmarks[i];
    if (lm.is_goal) goal_landmarks_.push_back(i);
    first_cost_.push_back(cheapest(lm.first_achievers, task, cost_type, kNoAchiever));
    possible_cost_.push_back(cheapest(lm.possible_achievers, task, cost_type, kNoAchiever));
  }
}

void LandmarkCount::initial(const std::vector<int>& state, std::uint64_t* data) const {
  std::uint64_t* past = data;
  std::uint64_t* future = data + words_;
  std::fill(data, data + 2 * words_, 0);
  for (int i = 0; i < num_landmarks(); ++i) {
    if (graph_.landmarks[i].holds(state)) {
      set(past, i);
      if (has_parents_[i]) set(future, i);  // something should have come first
    } else {
      set(future, i);
    }
  }
}

void LandmarkCount::successor(const std::uint64_t* parent, const std::vector<int>& state,
                              std::uint64_t* data) const {
  const std::uint64_t* parent_past = parent;
  const std::uint64_t* parent_future = parent + words_;
  std::uint64_t* past = data;
  std::uint64_t* future = data + words_;
  std::fill(past, past + words_, ~0ULL);
  std::fill(future, future + words_, 0);
  for (int i = 0; i < num_landmarks(); ++i)
    if (has(parent_future, i) && !graph_.landmarks[i].holds(state)) {
      set(future, i);
      if (!has(parent_past, i)) reset(past, i);
    }
  // Needed again: goals that do not hold, and greedy-necessary predecessors that do not
  // hold while the landmark after them is still to be reached.
  for (int i : goal_landmarks_)
    if (!has(future, i) && !graph_.landmarks[i].holds(state)) set(future, i);
  for (const auto& [tail, head] : greedy_necessary_)
    if (!has(past, head) && !has(future, tail) && !graph_.landmarks[tail].holds(state))
      set(future, tail);
  // Reached too early: a landmark whose reasonable predecessor is not past yet.
  for (const auto& [tail, head] : reasonable_)
    if (!has(past, tail)) set(future, head);
}

bool LandmarkCount::achieves_future(const sas::Operator& op, const std::vector<int>& state,
                                    const std::uint64_t* data) const {
  const std::uint64_t* future = data + words_;
  for (const sas::Effect& e : op.effects) {
    bool fires = true;
    for (const sas::Fact& c : e.conditions)
      if (state[c.var] != c.value) fires = false;
    if (!fires) continue;
    for (int i : landmarks_of_fact_[offsets_[e.var] + e.value])
      if (has(future, i)) return true;
  }
  return false;
}

int LandmarkCount::evaluate(const std::vector<int>& state, const std::uint64_t* data) const {
  const std::uint64_t* past = data;
  const std::uint64_t* future = data + words_;
  long long h = 0;
  for (int i = 0; i < num_landmarks(); ++i) {
    if (!has(future, i)) continue;
    const bool was_reached = has(past, i);
    const int cost = was_reached ? possible_cost_[i] : first_cost_[i];
    if (cost == kNoAchiever) {
      // Never reached and nothing can reach it first, or a goal undone for good: the
      // goal is out of reach. (A landmark future only by a reasonable ordering is not
      // needed for sure, so it does not make a dead end.)
      const Landmark& lm = graph_.landmarks[i];
      if (!was_reached || (lm.is_goal && !lm.holds(state))) return Heuristic::kDeadEnd;
      continue;
    }
    h += cost;
  }
  return static_cast<int>(std::min<long long>(h, Heuristic::kDeadEnd - 1));
}

}  // namespace mars::planner
