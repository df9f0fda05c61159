#include "reactive/tprime/match_tree.h"

namespace mars::reactive {

MatchTree::MatchTree(planner::SuccessorGenerator::Arrays arrays)
    : nodes_(std::move(arrays.nodes)),
      children_(std::move(arrays.children)),
      items_(std::move(arrays.operators)) {}

MatchTree::MatchTree(Column<std::int32_t> nodes, Column<std::int32_t> children,
                     Column<std::int32_t> items)
    : nodes_(std::move(nodes)), children_(std::move(children)), items_(std::move(items)) {}

void MatchTree::collect_from(int node, std::span<const int> state, std::vector<int>& out) const {
  // Down the don't-care chain, into the child of the state's value first (the order of
  // planner::SuccessorGenerator); a node's children come after it, so the walk ends.
  while (node >= 0) {
    const std::size_t at = static_cast<std::size_t>(node) * kNodeInts;
    const int var = nodes_[at];
    const int begin = nodes_[at + 1], end = nodes_[at + 2];
    if (end > begin) {
      const std::span<const std::int32_t> items = items_.range(begin, end);
      out.insert(out.end(), items.begin(), items.end());
    }
    if (var < 0) return;
    const int child = children_[static_cast<std::size_t>(nodes_[at + 3] + state[var])];
    if (child >= 0) collect_from(child, state, out);
    node = nodes_[at + 4];
  }
}

void MatchTree::collect(std::span<const int> state, std::vector<int>& out) const {
  if (!nodes_.empty()) collect_from(0, state, out);
}

void MatchTree::check_all() const {
  nodes_.span();
  children_.span();
  items_.span();
}

}  // namespace mars::reactive
