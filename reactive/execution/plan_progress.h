// The team's plan as it runs: its schedule (each agent one action at a time, a step waits
// for the other agents' steps it depends on), which steps are done, and what each agent's
// monitor must watch. Every party holds the same progress: each learns of every step done
// from the broadcasts.
#pragma once

#include <vector>

#include "reactive/team/schedule.h"
#include "sas/task.h"

namespace mars::reactive {

class PlanProgress {
 public:
  PlanProgress() = default;
  // `owner` per operator: its agent (0 .. agents-1); the schedule makes each a unary resource.
  PlanProgress(const sas::Task& task, const std::vector<int>& plan, const std::vector<int>& owner);

  int steps() const { return static_cast<int>(plan_.size()); }
  int agent_of_step(int step) const { return owner_[plan_[step]]; }
  const Schedule& schedule() const { return schedule_; }
  bool done(int step) const { return done_[step] != 0; }
  void mark_done(int step) { done_[step] = 1; }
  int done_count() const;
  // The steps done are the plan's first ones (the team kept to the plan's order).
  bool done_first() const;
  // Per step: done or not (a repair query's done set).
  std::vector<char> done_flags() const { return done_; }
  bool all_done() const { return done_count() == steps(); }
  // The first step of `agent` not done, or -1.
  int next_step(int agent) const;
  // Every step it waits for (other agents' steps it depends on) is done.
  bool free(int step) const;
  // What `step` waits for: a step not done that it follows, followed down to one that is
  // free (the one that holds the others up); -1 when `step` is free.
  int blocker(int step) const;
  // The steps not done, in plan order.
  std::vector<int> remaining() const;
  // The causal links the monitor of `agent` watches now: consumed by a step of its not
  // yet done, produced by the initial state or by a step done (a link whose producer has
  // not run yet is a wait, not a failure). With `goals`, the goal links it produced too.
  std::vector<CausalLink> open_links(int agent, bool goals) const;

 private:
  std::vector<int> plan_;
  std::vector<int> owner_;
  Schedule schedule_;
  std::vector<char> done_;
};

}  // namespace mars::reactive
