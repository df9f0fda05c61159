// The planning agent of a party: the first plan (made, or the one `mars agent PLAN.json`
// was given), a new plan from the world as sensed when nothing cheaper fixed a failure, and
// the plans the others' planning agents send. A new plan starts from the old one: when the
// steps still to run reach the goal from the world as it is, they are the new plan and the
// planner is not called. The planner never uses an action the party no longer trusts
// while it finds a plan without it. It builds the party's T' on each plan: the first before
// execution starts, later ones while the plan runs.
#pragma once

#include <string>
#include <vector>

#include "reactive/execution/party_context.h"

namespace mars::reactive {

class PlanningAgent {
 public:
  explicit PlanningAgent(PartyContext& party) : party_(party) {}

  // Control's start: plans, broadcasts the plan, builds its T'. Then tells Control (a
  // failure when there is no plan). True when it took a plan.
  bool first_plan();
  // Another party's plan: grounds the same problem (the world it was made from) and takes
  // it. True when it took it.
  bool take_new_plan(const NewPlanBody& plan, const std::string& from);
  // A recovery another party announced: the same task from the world it gives.
  bool take_recovery(const RecoveryBody& recovery, const std::string& from);
  // A plan from the world as sensed, with every present agent's actions but those in
  // `without`, broadcast; its T' comes after the tick. True when it took one; else
  // `failure` says why.
  bool replan(Failure& failure, const std::vector<std::string>& without = {});
  // Its T' on a plan that has none yet.
  void build_pending();
  // What it reports when the run stops: the seconds its T's and translations took.
  Timings report() const;

 private:
  void build_context(bool first);

  PartyContext& party_;
  double prepare_s_ = 0;    // its T' on the first plan
  double rebuild_s_ = 0;    // its T's on later plans (built while the plan runs)
  double translate_s_ = 0;  // grounding the tasks of plans made by others
  bool first_built_ = false;
};

}  // namespace mars::reactive
