// A decision tree over facts, as planner/successor_generator.h builds it for operators'
// preconditions: the items whose partial states a state satisfies, found by testing only
// the variables on the way down. Kept as its flat arrays (SuccessorGenerator::Arrays),
// owned or read in place from a binary T', where each node is checked on its first read,
// so that walking it costs a few probes however many items it holds. T' keeps two: the
// task's successor generator and the recoveries by kernel (reactive/tprime/recovery_index.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "planner/successor_generator.h"
#include "reactive/tprime/column.h"

namespace mars::reactive {

class MatchTree {
 public:
  static constexpr int kNodeInts = planner::SuccessorGenerator::kNodeInts;

  MatchTree() = default;
  explicit MatchTree(planner::SuccessorGenerator::Arrays arrays);
  // Views (with their checks): `nodes` kNodeInts per node (var, first and end of its items,
  // first child, don't-care child), `children` one per value of the node's variable (-1:
  // none), `items`. The checks must make sure that every node read is sound (variables and
  // ranges, children after their parents).
  MatchTree(Column<std::int32_t> nodes, Column<std::int32_t> children, Column<std::int32_t> items);

  // Appends the items whose partial states `state` satisfies.
  void collect(std::span<const int> state, std::vector<int>& out) const;
  // For a tree of operators: the applicable ones (planner::SuccessorGenerator's name).
  void applicable_operators(const std::vector<int>& state, std::vector<int>& out) const {
    collect(state, out);
  }
  bool empty() const { return nodes_.empty(); }
  // Its arrays (a writer), the children one by one (a reader's node check).
  const Column<std::int32_t>& nodes() const { return nodes_; }
  const Column<std::int32_t>& children() const { return children_; }
  const Column<std::int32_t>& items() const { return items_; }
  std::size_t children_size() const { return children_.size(); }
  int child(std::size_t at) const { return children_[at]; }
  // Every block now.
  void check_all() const;

 private:
  void collect_from(int node, std::span<const int> state, std::vector<int>& out) const;

  Column<std::int32_t> nodes_, children_, items_;
};

}  // namespace mars::reactive
