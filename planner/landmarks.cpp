#include "planner/landmarks.h"

#include <algorithm>
#include <deque>

namespace mars::planner {

namespace {

constexpr long long kMaxLabelBits = 400LL * 1000 * 1000;  // facts^2 cap: ~50 MB of labels

struct Unary {
  std::vector<int> pre;
  int effect;
};

}  // namespace

LandmarkGraph find_landmarks(const sas::Task& task) {
  std::vector<int> offsets;
  int num_facts = 0;
  for (const sas::Variable& v : task.variables) {
    offsets.push_back(num_facts);
    num_facts += v.domain_size();
  }
  LandmarkGraph graph;
  if (static_cast<long long>(num_facts) * num_facts > kMaxLabelBits) return graph;
  const int words = (num_facts + 63) / 64;
  std::vector<Unary> unary;
  for (const sas::Operator& op : task.operators)
    for (const sas::Effect& e : op.effects) {
      Unary u;
      for (const sas::Fact& f : op.preconditions) u.pre.push_back(offsets[f.var] + f.value);
      for (const sas::Fact& f : e.conditions) u.pre.push_back(offsets[f.var] + f.value);
      u.effect = offsets[e.var] + e.value;
      unary.push_back(std::move(u));
    }
  std::vector<std::vector<int>> pre_of(num_facts);
  std::vector<int> no_pre;
  for (int i = 0; i < static_cast<int>(unary.size()); ++i) {
    for (int p : unary[i].pre) pre_of[p].push_back(i);
    if (unary[i].pre.empty()) no_pre.push_back(i);
  }
  // label[p]: facts on every relaxed path to p (p included); empty vector = unreached.
  std::vector<std::vector<std::uint64_t>> label(num_facts);
  auto set_bit = [](std::vector<std::uint64_t>& bits, int i) { bits[i >> 6] |= 1ULL << (i & 63); };
  std::deque<int> queue;
  std::vector<char> queued(unary.size(), 0);
  auto schedule_from = [&](int p) {
    for (int u : pre_of[p])
      if (!queued[u]) {
        queued[u] = 1;
        queue.push_back(u);
      }
  };
  for (int var = 0; var < task.num_variables(); ++var) {
    const int p = offsets[var] + task.initial_state[var];
    label[p].assign(words, 0);
    set_bit(label[p], p);
  }
  for (int var = 0; var < task.num_variables(); ++var)
    schedule_from(offsets[var] + task.initial_state[var]);
  for (int u : no_pre) {
    queued[u] = 1;
    queue.push_back(u);
  }
  std::vector<std::uint64_t> through(words);
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    queued[u] = 0;
    bool ready = true;
    for (int p : unary[u].pre)
      if (label[p].empty()) ready = false;
    if (!ready) continue;
    std::fill(through.begin(), through.end(), 0);
    for (int p : unary[u].pre)
      for (int w = 0; w < words; ++w) through[w] |= label[p][w];
    const int e = unary[u].effect;
    set_bit(through, e);
    bool changed = false;
    if (label[e].empty()) {
      label[e] = through;
      changed = true;
    } else {
      for (int w = 0; w < words; ++w) {
        const std::uint64_t next = label[e][w] & through[w];
        if (next != label[e][w]) changed = true;
        label[e][w] = next;
      }
    }
    if (changed) schedule_from(e);
  }
  // Landmarks: the union of the goals' labels; orderings from each landmark's own label.
  std::vector<int> index(num_facts, -1);
  std::vector<int> facts;
  for (const sas::Fact& g : task.goal) {
    const int p = offsets[g.var] + g.value;
    if (label[p].empty()) return LandmarkGraph{};  // unreachable goal: leave it to FF
    for (int q = 0; q < num_facts; ++q)
      if ((label[p][q >> 6] >> (q & 63)) & 1u)
        if (index[q] < 0) {
          index[q] = static_cast<int>(facts.size());
          facts.push_back(q);
        }
  }
  std::vector<sas::Fact> fact_of(num_facts);
  for (int var = 0; var < task.num_variables(); ++var)
    for (int value = 0; value < task.variables[var].domain_size(); ++value)
      fact_of[offsets[var] + value] = {var, value};
  graph.landmarks.reserve(facts.size());
  graph.before.resize(facts.size());
  graph.is_goal.assign(facts.size(), 0);
  for (int j = 0; j < static_cast<int>(facts.size()); ++j) {
    const int p = facts[j];
    graph.landmarks.push_back(fact_of[p]);
    for (int q : facts)
      if (q != p && ((label[p][q >> 6] >> (q & 63)) & 1u)) graph.before[j].push_back(index[q]);
  }
  for (const sas::Fact& g : task.goal) graph.is_goal[index[offsets[g.var] + g.value]] = 1;
  return graph;
}

LandmarkCount::LandmarkCount(const sas::Task& task, LandmarkGraph graph)
    : task_(task), graph_(std::move(graph)),
      words_(std::max(1, (num_landmarks() + 63) / 64)) {}

void LandmarkCount::initial(const std::vector<int>& state, std::uint64_t* accepted) const {
  std::fill(accepted, accepted + words_, 0);
  for (int i = 0; i < num_landmarks(); ++i) {
    const sas::Fact& f = graph_.landmarks[i];
    if (state[f.var] == f.value) accepted[i >> 6] |= 1ULL << (i & 63);
  }
}

void LandmarkCount::successor(const std::uint64_t* parent, const std::vector<int>& state,
                              std::uint64_t* accepted) const {
  std::copy(parent, parent + words_, accepted);
  for (int i = 0; i < num_landmarks(); ++i) {
    if (has(parent, i)) continue;
    const sas::Fact& f = graph_.landmarks[i];
    if (state[f.var] != f.value) continue;
    bool ready = true;
    for (int j : graph_.before[i])
      if (!has(parent, j)) {
        ready = false;
        break;
      }
    if (ready) accepted[i >> 6] |= 1ULL << (i & 63);
  }
}

int LandmarkCount::evaluate(const std::vector<int>& state, const std::uint64_t* accepted) const {
  int h = 0;
  for (int i = 0; i < num_landmarks(); ++i) {
    const sas::Fact& f = graph_.landmarks[i];
    if (!has(accepted, i))
      ++h;
    else if (graph_.is_goal[i] && state[f.var] != f.value)
      ++h;  // a goal landmark that was accepted, then undone: needed again
  }
  return h;
}

}  // namespace mars::planner
