// The reactive planner RP of a party, in the paper's order: its own T' (a lookup, or a
// bounded online search), then the other agents (help requests, one helper at a time in
// the team's order, so the chain of messages is the same whatever carries them). It also
// answers the other agents' help requests from its own T'.
#pragma once

#include <optional>
#include <string>

#include "reactive/execution/party_context.h"

namespace mars::reactive {

class ReactivePlanner {
 public:
  explicit ReactivePlanner(PartyContext& party) : party_(party) {}

  // A recovery from its T' or with a helper, broadcast and queued; false when neither.
  bool repair(Failure& failure, std::optional<int> failed_step);
  void answer_help(const HelpRequestBody& request, const std::string& from);

 private:
  bool ask_for_help(const RepairAnswer& answer, Failure& failure);
  // One helper's answer to `fluents`, or a "cannot" when it is gone or silent.
  HelpAnswerBody ask(const std::string& helper, const std::vector<std::string>& fluents);
  void announce_recovery(const std::string& by, const std::vector<std::string>& actions,
                         int resume_step, const std::string& helper = {});

  PartyContext& party_;
  int help_requests_ = 0;
};

}  // namespace mars::reactive
