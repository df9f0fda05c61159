// RHW landmark generation (Richter, Helmert & Westphal 2008): back-chaining from the goal
// facts. For a landmark L not true initially, the operators that can achieve L first are
// those applicable in the relaxation that never makes L true; the preconditions they all
// share are landmarks greedy-necessarily ordered before L, and so are disjunctions of
// their preconditions over one predicate. The domain transition graph of L's variable
// adds values every path to L passes through (natural orderings), and facts unreachable
// without L are naturally ordered after it.
#include <algorithm>
#include <deque>
#include <map>
#include <set>

#include "planner/landmark_task.h"
#include "planner/landmarks.h"

namespace mars::planner {

void add_reasonable_orderings(LandmarkTask& lt, LandmarkGraph& graph);  // reasonable_orders.cpp

namespace {

// Back-chaining stops once the explorations (and fact scans) have touched this many
// entries (about a second); the landmarks and orderings found until then are kept.
constexpr long long kWorkBudget = 400LL * 1000 * 1000;
constexpr std::size_t kMaxDisjunctionSize = 4;

using Conditions = std::map<int, int>;  // var -> value

Conditions intersect(const Conditions& a, const Conditions& b) {
  Conditions out;
  for (const auto& [var, value] : a) {
    const auto it = b.find(var);
    if (it != b.end() && it->second == value) out.emplace(var, value);
  }
  return out;
}

class RhwBuilder {
 public:
  explicit RhwBuilder(LandmarkTask& lt) : lt_(lt), task_(lt.task()) {
    simple_of_.assign(lt.num_facts(), -1);
    disjunctive_of_.assign(lt.num_facts(), -1);
    build_dtg();
    build_disjunction_classes();
  }
  LandmarkGraph run();

 private:
  struct Node {
    std::vector<int> facts;  // fact ids, ascending
    bool disjunctive = false;
    bool is_goal = false;
    bool alive = true;
    std::map<int, LandmarkOrdering> parents, children;
    std::vector<int> forward;  // facts reachable only after this landmark
    bool first_known = false;  // first_achievers computed (when the node was processed)
    std::vector<int> first_achievers;
  };

  void build_dtg();
  void build_disjunction_classes();
  int add_node(std::vector<int> facts, bool disjunctive);
  void remove_node(int n);
  void add_edge(int from, int to, LandmarkOrdering type);
  bool holds_initially(const Node& node) const;
  Conditions approximate_preconditions(int op, const Node& node) const;
  void process(int n);
  void found_simple(int fact, int node, LandmarkOrdering type);
  void found_disjunctive(const std::set<int>& facts, int node, LandmarkOrdering type);
  void lookahead_orders(int n, const std::vector<char>& reached);
  bool dtg_connected(int var, int target, const std::vector<char>& excluded_values) const;

  LandmarkTask& lt_;
  const sas::Task& task_;
  std::vector<Node> nodes_;
  std::vector<int> simple_of_;       // fact -> simple landmark node, -1: none
  std::vector<int> disjunctive_of_;  // fact -> disjunctive landmark node, -1: none
  std::deque<int> open_;
  std::vector<std::vector<std::vector<int>>> dtg_;  // var -> value -> successor values
  std::vector<int> class_of_;                       // fact -> predicate index, -1: none
  std::vector<char> marked_op_;
};

void RhwBuilder::build_dtg() {
  dtg_.resize(task_.num_variables());
  for (int var = 0; var < task_.num_variables(); ++var)
    dtg_[var].resize(task_.variables[var].domain_size());
  auto add = [&](int var, int from, int to) {
    if (from == to) return;
    auto& list = dtg_[var][from];
    if (std::find(list.begin(), list.end(), to) == list.end()) list.push_back(to);
  };
  for (const sas::Operator& op : task_.operators)
    for (const sas::Effect& e : op.effects) {
      int pre = -1, cond = -1;
      for (const sas::Fact& f : op.preconditions)
        if (f.var == e.var) pre = f.value;
      for (const sas::Fact& f : e.conditions)
        if (f.var == e.var) cond = f.value;
      if (pre >= 0) {
        if (cond < 0 || cond == pre) add(e.var, pre, e.value);
      } else if (cond >= 0) {
        add(e.var, cond, e.value);
      } else {
        for (int from = 0; from < task_.variables[e.var].domain_size(); ++from)
          add(e.var, from, e.value);
      }
    }
}

// Disjunctive landmarks may only mix facts of one PDDL predicate ("Atom at(a, b)" and
// "NegatedAtom at(c, d)" share "at"); "<none of those>" values take part in none.
void RhwBuilder::build_disjunction_classes() {
  std::map<std::string, int> index;
  class_of_.assign(lt_.num_facts(), -1);
  for (int p = 0; p < lt_.num_facts(); ++p) {
    const sas::Fact& f = lt_.fact_of(p);
    const std::string& name = task_.variables[f.var].values[f.value];
    std::size_t start = 0;
    if (name.rfind("Atom ", 0) == 0)
      start = 5;
    else if (name.rfind("NegatedAtom ", 0) == 0)
      start = 12;
    else
      continue;
    const std::size_t paren = name.find('(', start);
    if (paren == std::string::npos) continue;
    const auto [it, inserted] =
        index.emplace(name.substr(start, paren - start), static_cast<int>(index.size()));
    class_of_[p] = it->second;
  }
}

int RhwBuilder::add_node(std::vector<int> facts, bool disjunctive) {
  const int n = static_cast<int>(nodes_.size());
  Node node;
  node.facts = std::move(facts);
  node.disjunctive = disjunctive;
  for (int p : node.facts) (disjunctive ? disjunctive_of_ : simple_of_)[p] = n;
  nodes_.push_back(std::move(node));
  open_.push_back(n);
  return n;
}

void RhwBuilder::remove_node(int n) {
  Node& node = nodes_[n];
  for (const auto& [parent, type] : node.parents) nodes_[parent].children.erase(n);
  for (const auto& [child, type] : node.children) nodes_[child].parents.erase(n);
  node.parents.clear();
  node.children.clear();
  node.forward.clear();
  for (int p : node.facts) (node.disjunctive ? disjunctive_of_ : simple_of_)[p] = -1;
  node.alive = false;  // also takes it off the open queue
}

void RhwBuilder::add_edge(int from, int to, LandmarkOrdering type) {
  if (from == to) return;
  auto it = nodes_[from].children.find(to);
  if (it != nodes_[from].children.end() && it->second >= type) return;
  nodes_[from].children[to] = type;
  nodes_[to].parents[from] = type;
}

bool RhwBuilder::holds_initially(const Node& node) const {
  for (int p : node.facts)
    if (lt_.initially(p)) return true;
  return false;
}

// What must hold whenever `op` makes the landmark true the first time: its
// preconditions; for a two-valued variable it sets without a precondition, the initial
// value when the landmark wants the other (that value cannot have changed yet); and the
// conditions shared by all its effects that achieve the landmark.
Conditions RhwBuilder::approximate_preconditions(int op, const Node& node) const {
  const sas::Operator& o = task_.operators[op];
  Conditions result;
  for (const sas::Fact& f : o.preconditions) result.emplace(f.var, f.value);
  for (const sas::Effect& e : o.effects) {
    if (result.count(e.var) || task_.variables[e.var].domain_size() != 2) continue;
    for (int p : node.facts) {
      const sas::Fact& f = lt_.fact_of(p);
      if (f.var == e.var && task_.initial_state[e.var] != f.value) {
        result.emplace(e.var, task_.initial_state[e.var]);
        break;
      }
    }
  }
  Conditions shared;
  bool first = true;
  for (const sas::Effect& e : o.effects) {
    if (std::find(node.facts.begin(), node.facts.end(), lt_.fact(e.var, e.value)) ==
        node.facts.end())
      continue;
    if (e.conditions.empty()) return result;  // achieved unconditionally
    Conditions conditions;
    for (const sas::Fact& c : e.conditions) conditions.emplace(c.var, c.value);
    shared = first ? conditions : intersect(shared, conditions);
    first = false;
    if (shared.empty()) break;
  }
  for (const auto& [var, value] : shared) result.emplace(var, value);
  return result;
}

void RhwBuilder::found_simple(int fact, int node, LandmarkOrdering type) {
  if (simple_of_[fact] >= 0) {
    add_edge(simple_of_[fact], node, type);
    return;
  }
  // A simple landmark is more informative than a disjunctive one containing it: the
  // disjunctive one goes, its predecessors are naturally ordered before the new one.
  std::vector<int> predecessors;
  if (disjunctive_of_[fact] >= 0) {
    const int old = disjunctive_of_[fact];
    for (const auto& [parent, t] : nodes_[old].parents) predecessors.push_back(parent);
    remove_node(old);
  }
  const int n = add_node({fact}, false);
  add_edge(n, node, type);
  for (int p : predecessors) add_edge(p, n, LandmarkOrdering::Natural);
}

void RhwBuilder::found_disjunctive(const std::set<int>& facts, int node, LandmarkOrdering type) {
  int existing = -1;
  for (int p : facts) {
    if (lt_.initially(p) || simple_of_[p] >= 0) return;
    if (disjunctive_of_[p] >= 0) existing = disjunctive_of_[p];
  }
  if (existing >= 0) {
    // Only an identical disjunction gets the ordering; an overlapping one is not added.
    if (std::vector<int>(facts.begin(), facts.end()) == nodes_[existing].facts)
      add_edge(existing, node, type);
    return;
  }
  const int n = add_node(std::vector<int>(facts.begin(), facts.end()), true);
  add_edge(n, node, type);
}

bool RhwBuilder::dtg_connected(int var, int target, const std::vector<char>& excluded) const {
  const int start = task_.initial_state[var];
  if (excluded[start]) return false;
  std::vector<char> seen = excluded;
  std::vector<int> queue{start};
  seen[start] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int value = queue[head];
    if (value == target) return true;
    for (int next : dtg_[var][value])
      if (!seen[next]) {
        seen[next] = 1;
        queue.push_back(next);
      }
  }
  return false;
}

void RhwBuilder::lookahead_orders(int n, const std::vector<char>& reached) {
  // Facts the relaxation cannot reach without this landmark, and that no operator
  // achieves together with it, come after it (ordered once the landmarks are known).
  if (marked_op_.empty()) marked_op_.assign(task_.operators.size(), 0);
  const std::vector<int> facts = nodes_[n].facts;
  for (int p : facts)
    for (int op : lt_.achievers(p)) marked_op_[op] = 1;
  lt_.add_work(lt_.num_facts());
  for (int q = 0; q < lt_.num_facts(); ++q) {
    if (reached[q] || std::find(facts.begin(), facts.end(), q) != facts.end()) continue;
    bool shared = false;
    for (int op : lt_.achievers(q))
      if (marked_op_[op]) {
        shared = true;
        break;
      }
    if (!shared) nodes_[n].forward.push_back(q);
  }
  for (int p : facts)
    for (int op : lt_.achievers(p)) marked_op_[op] = 0;
  if (nodes_[n].disjunctive) return;
  // Values of the landmark's variable that every path to it in the domain transition
  // graph passes through, given the values unreachable before it.
  const sas::Fact target = lt_.fact_of(facts[0]);
  const int size = task_.variables[target.var].domain_size();
  std::vector<char> unreached(size, 0);
  for (int value = 0; value < size; ++value)
    unreached[value] = value != target.value && !reached[lt_.fact(target.var, value)];
  for (int value = 0; value < size; ++value) {
    if (value == target.value || unreached[value]) continue;
    std::vector<char> excluded = unreached;
    excluded[value] = 1;
    if (!dtg_connected(target.var, target.value, excluded))
      found_simple(lt_.fact(target.var, value), n, LandmarkOrdering::Natural);
  }
}

void RhwBuilder::process(int n) {
  const std::vector<int> facts = nodes_[n].facts;
  const std::vector<char> reached = lt_.reachable_without(facts);
  // The possible first achievers, once per (fact, operator) as they are listed.
  std::vector<int> achievers;
  for (int p : facts)
    for (int op : lt_.achievers(p))
      if (lt_.possibly_reaches(op, reached, facts)) achievers.push_back(op);
  nodes_[n].first_achievers = achievers;  // the same relaxation decides the first achievers
  std::sort(nodes_[n].first_achievers.begin(), nodes_[n].first_achievers.end());
  nodes_[n].first_achievers.erase(
      std::unique(nodes_[n].first_achievers.begin(), nodes_[n].first_achievers.end()),
      nodes_[n].first_achievers.end());
  nodes_[n].first_known = true;
  std::vector<Conditions> pre;
  for (int op : achievers) pre.push_back(approximate_preconditions(op, nodes_[n]));
  if (!pre.empty()) {
    Conditions shared = pre[0];
    for (std::size_t i = 1; i < pre.size() && !shared.empty(); ++i)
      shared = intersect(shared, pre[i]);
    for (const auto& [var, value] : shared)
      found_simple(lt_.fact(var, value), n, LandmarkOrdering::GreedyNecessary);
  }
  if (!nodes_[n].alive) return;
  lookahead_orders(n, reached);
  if (!nodes_[n].alive) return;
  // Disjunctive landmarks: per predicate, one precondition from every achiever.
  std::map<int, std::set<int>> by_class;
  std::map<int, std::set<int>> users;  // predicate -> achievers (by position) using it
  for (std::size_t i = 0; i < pre.size(); ++i)
    for (const auto& [var, value] : pre[i]) {
      const int p = lt_.fact(var, value);
      if (class_of_[p] < 0 || simple_of_[p] >= 0) continue;
      by_class[class_of_[p]].insert(p);
      users[class_of_[p]].insert(static_cast<int>(i));
    }
  for (const auto& [cls, set] : by_class)
    if (users[cls].size() == pre.size() && set.size() > 1 && set.size() <= kMaxDisjunctionSize)
      found_disjunctive(set, n, LandmarkOrdering::GreedyNecessary);
}

LandmarkGraph RhwBuilder::run() {
  for (const sas::Fact& g : task_.goal) {
    const int p = lt_.fact(g);
    if (simple_of_[p] >= 0) continue;
    nodes_[add_node({p}, false)].is_goal = true;
  }
  while (!open_.empty() && lt_.work() < kWorkBudget) {
    const int n = open_.front();
    open_.pop_front();
    if (!nodes_[n].alive || holds_initially(nodes_[n])) continue;
    process(n);
  }
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    if (!nodes_[n].alive) continue;
    for (int q : nodes_[n].forward)
      if (simple_of_[q] >= 0) add_edge(n, simple_of_[q], LandmarkOrdering::Natural);
  }
  // Compact the live nodes into the graph.
  LandmarkGraph graph;
  std::vector<int> index(nodes_.size(), -1);
  std::vector<int> node_of;
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    if (!nodes_[n].alive) continue;
    index[n] = graph.num_landmarks();
    node_of.push_back(n);
    Landmark lm;
    for (int p : nodes_[n].facts) lm.facts.push_back(lt_.fact_of(p));
    lm.disjunctive = nodes_[n].disjunctive;
    lm.is_goal = nodes_[n].is_goal;
    graph.landmarks.push_back(std::move(lm));
  }
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n)
    for (const auto& [child, type] : nodes_[n].children)
      graph.orderings.push_back({index[n], index[child], type});
  // Achievers: possible ones by effect, first ones by the relaxation without the landmark.
  for (int i = 0; i < graph.num_landmarks(); ++i) {
    Landmark& lm = graph.landmarks[i];
    std::vector<int> facts;
    for (const sas::Fact& f : lm.facts) facts.push_back(lt_.fact(f));
    for (int p : facts)
      lm.possible_achievers.insert(lm.possible_achievers.end(), lt_.achievers(p).begin(),
                                   lt_.achievers(p).end());
    std::sort(lm.possible_achievers.begin(), lm.possible_achievers.end());
    lm.possible_achievers.erase(
        std::unique(lm.possible_achievers.begin(), lm.possible_achievers.end()),
        lm.possible_achievers.end());
    const Node& node = nodes_[node_of[i]];
    if (node.first_known) {
      lm.first_achievers = node.first_achievers;
      continue;
    }
    const std::vector<char> reached = lt_.reachable_without(facts);
    for (int op : lm.possible_achievers)
      if (lt_.possibly_reaches(op, reached, facts)) lm.first_achievers.push_back(op);
  }
  return graph;
}

}  // namespace

LandmarkGraph find_landmarks(const sas::Task& task) {
  LandmarkTask lt(task);
  LandmarkGraph graph = RhwBuilder(lt).run();
  add_reasonable_orderings(lt, graph);
  return graph;
}

}  // namespace mars::planner
