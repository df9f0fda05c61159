// Fact landmarks and the landmark-count heuristic of LAMA's first iteration, kept simple:
// landmarks by label propagation over the relaxed planning graph (Zhu & Givan: a fact is a
// landmark of g when every relaxed path to g passes it), natural orderings from the labels,
// and h = landmarks not yet accepted + accepted goal landmarks false again. Path-dependent:
// the search keeps a bitset of accepted landmarks per state.
#pragma once

#include <cstdint>
#include <vector>

#include "sas/task.h"

namespace mars::planner {

struct LandmarkGraph {
  std::vector<sas::Fact> landmarks;
  std::vector<std::vector<int>> before;  // before[j]: landmarks ordered before landmark j
  std::vector<char> is_goal;
};

// Empty when the task is too large for the quadratic labels (then the count is 0).
LandmarkGraph find_landmarks(const sas::Task& task);

class LandmarkCount {
 public:
  LandmarkCount(const sas::Task& task, LandmarkGraph graph);
  int num_landmarks() const { return static_cast<int>(graph_.landmarks.size()); }
  int words() const { return words_; }
  // Accepted landmarks of the initial state: those true in it.
  void initial(const std::vector<int>& state, std::uint64_t* accepted) const;
  // A landmark is accepted in a successor when it was, or it is true there and every
  // landmark ordered before it was accepted in the parent.
  void successor(const std::uint64_t* parent, const std::vector<int>& state,
                 std::uint64_t* accepted) const;
  int evaluate(const std::vector<int>& state, const std::uint64_t* accepted) const;

 private:
  static bool has(const std::uint64_t* bits, int i) { return (bits[i >> 6] >> (i & 63)) & 1u; }
  [[maybe_unused]] sas::Task const& task_;  // clang: -Wunused-private-field
  LandmarkGraph graph_;
  int words_ = 1;
};

}  // namespace mars::planner
