#include "planner/temporal/stn.h"

namespace mars::planner::temporal {

int SimpleTemporalNetwork::add_point() {
  earliest_.push_back(0.0);
  out_.emplace_back();
  queued_.push_back(0);
  trail_.push_back({Change::Kind::Point, size() - 1, 0.0});
  return size() - 1;
}

void SimpleTemporalNetwork::raise(int point, double time) {
  trail_.push_back({Change::Kind::Time, point, earliest_[point]});
  earliest_[point] = time;
}

bool SimpleTemporalNetwork::add_constraint(int a, int b, double w) {
  const std::size_t start = mark();
  out_[a].push_back({b, w});
  trail_.push_back({Change::Kind::Edge, a, 0.0});
  if (earliest_[a] + w <= earliest_[b] + kTolerance) return true;
  // Raise b and everything after it. A positive cycle through the new edge is exactly a
  // raise that comes back to a (the network was consistent before the edge).
  raise(b, earliest_[a] + w);
  queue_.clear();
  queue_.push_back(b);
  queued_[b] = 1;
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int p = queue_[head];
    queued_[p] = 0;
    for (const Edge& e : out_[p]) {
      const double t = earliest_[p] + e.weight;
      if (t <= earliest_[e.to] + kTolerance) continue;
      if (e.to == a) {
        for (std::size_t k = head; k < queue_.size(); ++k) queued_[queue_[k]] = 0;
        undo_to(start);
        return false;
      }
      raise(e.to, t);
      if (!queued_[e.to]) {
        queued_[e.to] = 1;
        queue_.push_back(e.to);
      }
    }
  }
  return true;
}

void SimpleTemporalNetwork::undo_to(std::size_t mark) {
  while (trail_.size() > mark) {
    const Change c = trail_.back();
    trail_.pop_back();
    switch (c.kind) {
      case Change::Kind::Point:
        earliest_.pop_back();
        out_.pop_back();
        queued_.pop_back();
        break;
      case Change::Kind::Edge:
        out_[c.point].pop_back();
        break;
      case Change::Kind::Time:
        earliest_[c.point] = c.old_time;
        break;
    }
  }
}

}  // namespace mars::planner::temporal
