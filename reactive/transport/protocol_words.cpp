#include "reactive/transport/protocol_words.h"

namespace mars::reactive {

const char* fixed_by_name(FixedBy by) {
  switch (by) {
    case FixedBy::Retry:
      return "retry";
    case FixedBy::TPrime:
      return "t-prime";
    case FixedBy::Online:
      return "online";
    case FixedBy::OtherAgent:
      return "other-agent";
    case FixedBy::Replan:
      return "replan";
    case FixedBy::NotFixed:
      return "not-fixed";
  }
  return "?";
}

const char* verdict_name(HelpVerdict verdict) {
  switch (verdict) {
    case HelpVerdict::CanHelp:
      return "can-help";
    case HelpVerdict::Cannot:
      return "cannot";
    case HelpVerdict::WillNot:
      return "will-not";
  }
  return "?";
}

const char* recovery_by_name(RecoveryBy by) {
  switch (by) {
    case RecoveryBy::OnPlan:
      return "on-plan";
    case RecoveryBy::Repaired:
      return "repaired";
    case RecoveryBy::RepairedOnline:
      return "repaired-online";
    case RecoveryBy::OtherAgent:
      return "other-agent";
  }
  return "?";
}

const char* turn_phase_name(TurnPhase phase) {
  return phase == TurnPhase::Monitor ? "monitor" : "act";
}

const char* tick_state_name(TickState state) {
  switch (state) {
    case TickState::None:
      return "";
    case TickState::Waits:
      return "waits";
    case TickState::Idle:
      return "idle";
    case TickState::Pending:
      return "pending";
  }
  return "?";
}

const char* step_effect_name(StepEffect effect) {
  return effect == StepEffect::AsExpected ? "as-expected" : "none";
}

const char* replan_reason_name(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::None:
      return "";
    case ReplanReason::Start:
      return "start";
    case ReplanReason::Lost:
      return "lost";
    case ReplanReason::Rejoin:
      return "rejoin";
  }
  return "?";
}

}  // namespace mars::reactive
