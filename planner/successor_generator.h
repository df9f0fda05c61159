// The successor generator: a decision tree over precondition variables (as Fast
// Downward's), so finding the applicable operators of a state tests only the variables
// that matter instead of every operator.
#pragma once

#include <span>
#include <vector>

#include "sas/task.h"

namespace mars::planner {

class SuccessorGenerator {
 public:
  explicit SuccessorGenerator(const sas::Task& task);

  // The tree as flat arrays, so that it can be stored beside its task and read back without
  // building it again (the binary T'): five ints per node (var, first and end of its
  // operators, first child, don't-care child), the children (one per value of the node's
  // variable, -1: none) and the operators.
  struct Arrays {
    std::vector<int> nodes, children, operators;
  };
  static constexpr int kNodeInts = 5;
  Arrays arrays() const;
  // The tree arrays() gave for `task`. Throws std::invalid_argument when they cannot be a
  // tree over `task` (an index out of range, a child not after its parent, which would loop).
  SuccessorGenerator(const sas::Task& task, std::span<const int> nodes,
                     std::span<const int> children, std::span<const int> operators);

  // Appends the operators applicable in `state` (one value per variable) to `out`.
  void applicable_operators(const std::vector<int>& state, std::vector<int>& out) const;

 private:
  struct Node {
    int var = -1;       // -1: a leaf with only immediate operators
    int ops_begin = 0;  // operators applicable once this node is reached
    int ops_end = 0;
    int children_begin = 0;  // one child per value of `var` in children_ (-1: none)
    int dont_care = -1;      // operators with no precondition on `var`
  };
  int build(std::vector<int>& ops, std::vector<int>& cursor);
  void collect(int node, const std::vector<int>& state, std::vector<int>& out) const;

  const sas::Task& task_;
  std::vector<Node> nodes_;
  std::vector<int> children_;
  std::vector<int> operators_;
  int root_ = -1;
};

}  // namespace mars::planner
