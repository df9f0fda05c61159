// Reasonable orderings, approximated as Hoffmann, Porteous & Sebastia (2004) do: A is
// reasonably ordered before B when B interferes with A (A cannot be achieved while B
// holds) and B has to hold until A is reached anyway: B is a goal, or A is an ancestor of
// another landmark's parent that B is greedy-necessary for.
#include <algorithm>
#include <map>
#include <set>

#include "planner/landmark_task.h"
#include "planner/landmarks.h"

namespace mars::planner {

namespace {

class ReasonableOrders {
 public:
  ReasonableOrders(LandmarkTask& lt, LandmarkGraph& graph) : lt_(lt), graph_(graph) {
    const int n = graph.num_landmarks();
    parents_.resize(n);
    children_.resize(n);
    for (const LandmarkEdge& e : graph.orderings) {
      parents_[e.to][e.from] = e.type;
      children_[e.from][e.to] = e.type;
    }
    shared_effects_.resize(lt.num_facts());
    shared_done_.assign(lt.num_facts(), 0);
  }
  void run();

 private:
  int fact_of(int landmark) const { return lt_.fact(graph_.landmarks[landmark].facts[0]); }
  const std::vector<int>& shared_effects(int fact);
  bool interferes(int a, int b);
  std::set<int> candidates(int node) const;

  LandmarkTask& lt_;
  LandmarkGraph& graph_;
  std::vector<std::map<int, LandmarkOrdering>> parents_, children_;
  std::vector<std::vector<int>> shared_effects_;
  std::vector<char> shared_done_;
};

// Unconditional effects on other variables that every achiever of `fact` has.
const std::vector<int>& ReasonableOrders::shared_effects(int fact) {
  if (shared_done_[fact]) return shared_effects_[fact];
  shared_done_[fact] = 1;
  std::vector<int>& shared = shared_effects_[fact];
  const int var = lt_.fact_of(fact).var;
  bool first = true;
  for (int op : lt_.achievers(fact)) {
    std::vector<int> effects;
    for (const sas::Effect& e : lt_.task().operators[op].effects)
      if (e.conditions.empty() && e.var != var) effects.push_back(lt_.fact(e.var, e.value));
    std::sort(effects.begin(), effects.end());
    if (first) {
      shared = std::move(effects);
      first = false;
    } else {
      std::vector<int> both;
      std::set_intersection(shared.begin(), shared.end(), effects.begin(), effects.end(),
                            std::back_inserter(both));
      shared = std::move(both);
    }
    if (shared.empty()) break;
  }
  return shared;
}

// Whether achieving simple landmark `a` is impossible while simple landmark `b` holds:
// they are mutex, or every achiever of a also makes true something mutex with b.
bool ReasonableOrders::interferes(int a, int b) {
  const int fa = fact_of(a), fb = fact_of(b);
  if (fa == fb) return false;
  if (lt_.mutex(fa, fb)) return true;
  for (int e : shared_effects(fa))
    if (e != fa && e != fb && lt_.mutex(e, fb)) return true;
  return false;
}

// For a landmark that is greedy-necessary for some child: the child's other natural (or
// stronger) parents and all their natural ancestors.
std::set<int> ReasonableOrders::candidates(int node) const {
  std::set<int> out;
  std::vector<int> queue;
  for (const auto& [child, type] : children_[node]) {
    if (type < LandmarkOrdering::GreedyNecessary) continue;
    for (const auto& [parent, ptype] : parents_[child]) {
      if (graph_.landmarks[parent].disjunctive || ptype < LandmarkOrdering::Natural ||
          parent == node)
        continue;
      if (out.insert(parent).second) queue.push_back(parent);
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head)
    for (const auto& [parent, ptype] : parents_[queue[head]])
      if (ptype >= LandmarkOrdering::Natural && out.insert(parent).second) queue.push_back(parent);
  return out;
}

void ReasonableOrders::run() {
  std::vector<std::pair<int, int>> found;  // (before, after)
  for (int node = 0; node < graph_.num_landmarks(); ++node) {
    const Landmark& lm = graph_.landmarks[node];
    if (lm.disjunctive) continue;
    if (lm.is_goal) {
      for (int other = 0; other < graph_.num_landmarks(); ++other)
        if (other != node && !graph_.landmarks[other].disjunctive && interferes(other, node))
          found.emplace_back(other, node);
    } else {
      for (int other : candidates(node))
        if (other != node && !graph_.landmarks[other].disjunctive && interferes(other, node))
          found.emplace_back(other, node);
    }
  }
  for (const auto& [from, to] : found)
    if (!children_[from].count(to)) {
      children_[from][to] = LandmarkOrdering::Reasonable;
      graph_.orderings.push_back({from, to, LandmarkOrdering::Reasonable});
    }
}

}  // namespace

void add_reasonable_orderings(LandmarkTask& lt, LandmarkGraph& graph) {
  ReasonableOrders(lt, graph).run();
}

}  // namespace mars::planner
