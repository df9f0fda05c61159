// Plan neighbourhood graph search (Nakhost & Müller, ICAPS 2010). The states nearest to
// the states a plan passes through are explored breadth-first, all at once, up to a
// number of states; the cheapest path through the explored graph from the initial state to
// any goal state is the new plan. Past the paper, a path may also end in any state of the
// graph that satisfies a kernel K_j of the plan (planner/plan_kernels.h) and finish with the
// plan's steps j+1..n: a detour need not come back to the plan's own states. The new plan
// never costs more than the old one (the old plan is a path of the graph), and when the
// exploration runs out of states before the limit, the graph is the whole reachable state
// space, so the plan found is optimal.
//
// One object serves every round of an improvement: the graph it has explored is kept, so
// a round around the same plan with a larger neighbourhood, or around a better plan found
// inside the graph, expands only the states it has not met before.
#pragma once

#include <string>
#include <vector>

#include "planner/open_list.h"
#include "planner/plan.h"
#include "planner/plan_kernels.h"
#include "planner/search_engine.h"

namespace mars::planner {

class PlanNeighbourhoodSearch final : public SearchEngine {
 public:
  // `rejoin_kernels` false: paths end in goal states only.
  explicit PlanNeighbourhoodSearch(const sas::Task& task, bool rejoin_kernels = true);
  // Starts a round around `plan` (a plan of `task`): run() then explores the `size` states
  // nearest to it (at least the plan's own) and finds the cheapest plan in the graph.
  void centre(const Plan& plan, long long size);
  StepStatus step() override;
  std::string progress_line() const override;
  // Whether the last round met every state reachable from the initial state.
  bool exhausted() const { return exhausted_; }
  // States of the graph, and of those the ones expanded (their edges are known).
  int graph_states() const { return registry_.size(); }
  long long expanded() const { return stats_.expanded; }

 private:
  struct Edge {
    StateId to;
    int op;
  };
  struct Entry {
    StateId id;
    int g;
    int steps;
  };
  enum class Phase { Idle, Seed, Explore, ShortestPath };
  void seed();
  void visit(StateId id);
  void expand(StateId id);
  void start_shortest_path();
  StepStatus shortest_path_step();
  StepStatus finish();
  void grow_per_state();

  Phase phase_ = Phase::Idle;
  std::vector<int> plan_operators_;
  bool rejoin_kernels_;
  PlanKernels kernels_;
  // The cheapest way found so far: the path to best_state_, then the plan from step best_j_.
  long long best_total_ = 0;
  StateId best_state_ = -1;
  std::size_t best_j_ = 0;
  long long size_ = 0;
  long long visited_ = 0;
  bool exhausted_ = false;
  int round_ = 0;
  std::vector<int> visited_in_round_;  // per state: the last round that queued it
  std::vector<StateId> queue_;         // this round's breadth-first order
  std::size_t queue_head_ = 0;
  std::vector<int> first_edge_;  // per state: its edges in edges_, -1 while unexpanded
  std::vector<int> num_edges_;
  std::vector<Edge> edges_;
  std::vector<int> steps_;      // per state: steps of the cheapest path found (ties: fewer)
  BucketOpenList<Entry> open_;  // by g: Dial's buckets (action costs are small integers)
  std::vector<int> values_;
  std::vector<int> applicable_;
};

}  // namespace mars::planner
