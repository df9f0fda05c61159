// A simple temporal network over the happenings of a partial plan: one time point per
// happening, all at or after time 0, and difference constraints t_b - t_a >= w (an upper
// bound t_b - t_a <= u is t_a - t_b >= -u). It keeps the earliest time of every point (the
// least solution) and stays consistent as constraints are added, one at a time, or refuses
// the constraint that would make it inconsistent.
//
// Incremental rather than Floyd-Warshall or a Bellman-Ford pass over the whole network:
// the search adds one happening at a time to a network that was consistent, so a positive
// cycle can only run through the new constraint, and propagating the raised earliest times
// from it (label correcting) finds that cycle exactly when it raises the constraint's own
// source point. That costs what changes, usually nothing or a few points, where a full pass
// costs the plan's length squared or cubed at every node. An undo trail lets the search
// try a happening and take it back, and move from one partial plan to its sibling.
#pragma once

#include <cstddef>
#include <vector>

namespace mars::planner::temporal {

class SimpleTemporalNetwork {
 public:
  // Earliest times are compared with this slack, so that sums of durations that should
  // cancel (a duration's lower and upper bound) never look like a positive cycle.
  static constexpr double kTolerance = 1e-7;

  // A new time point, at or after time 0; returns its index (0, 1, ...).
  int add_point();
  // Adds t_b >= t_a + w. Returns false, and leaves the network as it was, when that makes
  // it inconsistent.
  bool add_constraint(int a, int b, double w);

  int size() const { return static_cast<int>(earliest_.size()); }
  double earliest(int point) const { return earliest_[point]; }
  const std::vector<double>& earliest_times() const { return earliest_; }

  // A checkpoint to come back to with undo_to(): every point and constraint added after it
  // is removed and the earliest times are those of then.
  std::size_t mark() const { return trail_.size(); }
  void undo_to(std::size_t mark);

 private:
  struct Edge {
    int to;
    double weight;
  };
  struct Change {
    enum class Kind { Point, Edge, Time } kind;
    int point;
    double old_time;  // Kind::Time
  };
  void raise(int point, double time);

  std::vector<double> earliest_;
  std::vector<std::vector<Edge>> out_;
  std::vector<Change> trail_;
  std::vector<int> queue_;
  std::vector<char> queued_;
};

}  // namespace mars::planner::temporal
