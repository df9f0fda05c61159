#include "planner/successor_generator.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace mars::planner {

SuccessorGenerator::SuccessorGenerator(const sas::Task& task) : task_(task) {
  std::vector<int> ops(task.num_operators());
  for (int i = 0; i < task.num_operators(); ++i) ops[i] = i;
  std::vector<int> cursor(task.num_operators(), 0);  // next precondition index per operator
  root_ = build(ops, cursor);
}

// `cursor[op]` is the index of the next precondition of `op` not yet tested on the way
// down. Groups `ops` by their next precondition variable, smallest first.
int SuccessorGenerator::build(std::vector<int>& ops, std::vector<int>& cursor) {
  std::vector<int> immediate;
  int var = std::numeric_limits<int>::max();
  for (int op : ops) {
    const auto& pre = task_.operators[op].preconditions;
    if (cursor[op] >= static_cast<int>(pre.size()))
      immediate.push_back(op);
    else
      var = std::min(var, pre[cursor[op]].var);
  }
  const int node_index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{});
  nodes_[node_index].ops_begin = static_cast<int>(operators_.size());
  operators_.insert(operators_.end(), immediate.begin(), immediate.end());
  nodes_[node_index].ops_end = static_cast<int>(operators_.size());
  if (immediate.size() == ops.size()) return node_index;

  const int domain = task_.variables[var].domain_size();
  std::vector<std::vector<int>> by_value(domain);
  std::vector<int> rest;
  for (int op : ops) {
    const auto& pre = task_.operators[op].preconditions;
    if (cursor[op] >= static_cast<int>(pre.size())) continue;
    if (pre[cursor[op]].var == var) {
      by_value[pre[cursor[op]].value].push_back(op);
      ++cursor[op];
    } else {
      rest.push_back(op);
    }
  }
  ops.clear();
  ops.shrink_to_fit();
  const int children_begin = static_cast<int>(children_.size());
  children_.resize(children_.size() + domain, -1);
  nodes_[node_index].var = var;
  nodes_[node_index].children_begin = children_begin;
  for (int value = 0; value < domain; ++value) {
    if (by_value[value].empty()) continue;
    const int child = build(by_value[value], cursor);
    children_[children_begin + value] = child;
  }
  if (!rest.empty()) {
    const int child = build(rest, cursor);
    nodes_[node_index].dont_care = child;
  }
  return node_index;
}

SuccessorGenerator::Arrays SuccessorGenerator::arrays() const {
  Arrays out;
  for (const Node& n : nodes_)
    out.nodes.insert(out.nodes.end(),
                     {n.var, n.ops_begin, n.ops_end, n.children_begin, n.dont_care});
  out.children = children_;
  out.operators = operators_;
  return out;
}

SuccessorGenerator::SuccessorGenerator(const sas::Task& task, std::span<const int> nodes,
                                       std::span<const int> children,
                                       std::span<const int> operators)
    : task_(task), children_(children.begin(), children.end()) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("successor generator: " + what);
  };
  if (nodes.empty() || nodes.size() % kNodeInts != 0) bad("no nodes");
  const long long count = static_cast<long long>(nodes.size() / kNodeInts);
  for (int op : operators)
    if (op < 0 || op >= task.num_operators()) bad("an operator out of range");
  operators_.assign(operators.begin(), operators.end());
  auto after = [&](long long node, int child) {
    return child == -1 || (child > node && child < count);
  };
  for (long long i = 0; i < count; ++i) {
    const int* v = nodes.data() + i * kNodeInts;
    const Node n{v[0], v[1], v[2], v[3], v[4]};
    if (n.var < -1 || n.var >= task.num_variables()) bad("a variable out of range");
    if (n.ops_begin < 0 || n.ops_begin > n.ops_end ||
        n.ops_end > static_cast<long long>(operators.size()))
      bad("operators out of range");
    if (n.var >= 0) {
      const long long end =
          static_cast<long long>(n.children_begin) + task.variables[n.var].domain_size();
      if (n.children_begin < 0 || end > static_cast<long long>(children.size()))
        bad("children out of range");
      for (long long c = n.children_begin; c < end; ++c)
        if (!after(i, children[c])) bad("a child out of range or before its parent");
      if (!after(i, n.dont_care)) bad("a child out of range or before its parent");
    }
    nodes_.push_back(n);
  }
  root_ = 0;
}

void SuccessorGenerator::collect(int node_index, const std::vector<int>& state,
                                 std::vector<int>& out) const {
  // Iterate down the don't-care chain; recurse only into the matching value child.
  while (node_index >= 0) {
    const Node& node = nodes_[node_index];
    out.insert(out.end(), operators_.begin() + node.ops_begin, operators_.begin() + node.ops_end);
    if (node.var < 0) return;
    const int child = children_[node.children_begin + state[node.var]];
    if (child >= 0) collect(child, state, out);
    node_index = node.dont_care;
  }
}

void SuccessorGenerator::applicable_operators(const std::vector<int>& state,
                                              std::vector<int>& out) const {
  collect(root_, state, out);
}

}  // namespace mars::planner
