// The reactive planner RP of a party, in the paper's order: its own T' (a lookup, or an
// online search no costlier than replanning was), then the other agents: the fluents it
// needs from them, asked of the agents team/help_steps.h chooses, one helper at a time in
// the team's order, so the chain of messages is the same whatever carries them; here only
// the sending and the waiting. A way back becomes the team's new plan: the recovery (or the
// helpers' paths), then the steps still to run, checked from the world as sensed before
// anyone takes it. It also answers the other agents' help requests.
#pragma once

#include <optional>
#include <string>

#include "reactive/execution/monitor.h"
#include "reactive/execution/party_context.h"
#include "reactive/team/help_steps.h"

namespace mars::reactive {

class ReactivePlanner {
 public:
  explicit ReactivePlanner(PartyContext& party) : party_(party) {}

  // Back onto the plan from T' or online (going around the step `d` names when it had no
  // effect); false with failure.reason when there is no way within the bounds.
  bool go_around(Failure& failure, const Discrepancy& d);
  // The other agents' help; false with failure.reason when nobody can or does.
  bool ask_for_help(Failure& failure, const Discrepancy& d);
  void answer_help(const HelpRequestBody& request, const std::string& from);
  // Every expansion of this party's searches, for its report.
  long long expanded() const { return expanded_; }

 private:
  // A helper's answer without a search, when its own next steps make the fluents true.
  bool answer_from_plan(const HelpRequestBody& request, HelpAnswerBody& body);
  // One helper's answer to `fluents`, or a "cannot" when it is gone or silent.
  // `state`: the world (atoms) the helper starts from.
  HelpAnswerBody ask(const std::string& helper, const std::vector<std::string>& fluents,
                     const std::vector<std::string>& state);
  // The fluents to ask the others for: the broken link's, else what the agent's remaining
  // steps were to give the goal and the other agents.
  std::vector<sas::Fact> fluents_needed(const Discrepancy& d, const std::vector<int>& state) const;
  // Takes `actions` from the world as sensed as the team's plan, when they reach the goal
  // there, and tells everyone.
  bool announce(RecoveryBy by, const std::vector<std::string>& recovery,
                const std::vector<std::string>& plan, int resume_step,
                const std::vector<SkippedStep>& skipped, const std::string& helper,
                Failure& failure);
  RepairQuery query_now(const RepairContext& ctx) const;
  // The team's plan from the world as sensed, after help.
  struct TeamPlan {
    std::vector<std::string> actions;
    int resume_step = 0;  // of the old plan
    std::vector<SkippedStep> skipped;
  };
  // After help for a fluent a step needs now (`paths`, from `now`): the paths put into the
  // steps still to run (team/help_steps.h), or else the paths and the agent's own way back
  // from where they leave the world (its T'); nullopt with failure.reason.
  std::optional<TeamPlan> plan_after_help(const std::vector<std::string>& paths,
                                          const std::vector<PlanStep>& rest,
                                          const std::vector<int>& now,
                                          const std::vector<char>& disabled, Failure& failure);

  PartyContext& party_;
  int help_requests_ = 0;
  long long expanded_ = 0;
};

}  // namespace mars::reactive
