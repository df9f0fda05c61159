// The words of the protocol (docs/messages.md): the closed sets of values that messages
// carry as strings (how a failure was fixed, a helper's verdict, a recovery's kind, a
// turn's phase, a tick-done's state, an action's effect, why a replan is asked), each an
// enumeration with its name on the wire. Messages hold them typed (transport/protocol.h)
// and read each once; every room below and above speaks them from here.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace mars::reactive {

// How a failure was fixed (tick-done's failure.fixed_by, the run's summary), in the paper's
// order, cheapest means first.
// Retry: the step that did nothing run again (no lookup, no search); TPrime: an answer of T'
// (a stored recovery, a path over its transitions, or its kernels saying the plan still
// holds).
enum class FixedBy { Retry, TPrime, Online, OtherAgent, Replan, NotFixed };
inline constexpr std::array kAllFixedBy = {FixedBy::Retry,      FixedBy::TPrime, FixedBy::Online,
                                           FixedBy::OtherAgent, FixedBy::Replan, FixedBy::NotFixed};
const char* fixed_by_name(FixedBy by);  // "t-prime", "online", "other-agent", ...

// A helper's answer to a help request (help-answer's answer, `mars assist`).
enum class HelpVerdict { CanHelp, Cannot, WillNot };
inline constexpr std::array kAllHelpVerdicts = {HelpVerdict::CanHelp, HelpVerdict::Cannot,
                                                HelpVerdict::WillNot};
const char* verdict_name(HelpVerdict verdict);  // "can-help", "cannot", "will-not"

// What a recovery message's path is (recovery's by): the agent's own answer from T' or its
// online search, or the helpers' paths.
enum class RecoveryBy { OnPlan, Repaired, RepairedOnline, OtherAgent };
inline constexpr std::array kAllRecoveryBy = {RecoveryBy::OnPlan, RecoveryBy::Repaired,
                                              RecoveryBy::RepairedOnline, RecoveryBy::OtherAgent};
const char* recovery_by_name(RecoveryBy by);  // "on-plan", "repaired", ...

// Which turn Control gives a party (turn's phase).
enum class TurnPhase { Monitor, Act };
inline constexpr std::array kAllTurnPhases = {TurnPhase::Monitor, TurnPhase::Act};
const char* turn_phase_name(TurnPhase phase);  // "monitor", "act"

// What a party answers a turn or a sensed instead of acting (tick-done's state): nothing
// to say (None: the key is left out), its next step waits for others, nothing is left, or
// a failure it handles at its next monitor turn (the action it sensed had no effect).
enum class TickState { None, Waits, Idle, Pending };
inline constexpr std::array kAllTickStates = {TickState::None, TickState::Waits, TickState::Idle,
                                              TickState::Pending};
const char* tick_state_name(TickState state);  // "", "waits", "idle", "pending"

// Whether a step had its effect (observation's effect).
enum class StepEffect { AsExpected, NoEffect };
inline constexpr std::array kAllStepEffects = {StepEffect::AsExpected, StepEffect::NoEffect};
const char* step_effect_name(StepEffect effect);  // "as-expected", "none"

// Why a replan is asked (replan-request's reason): an agent's own failure (None: the key is
// left out), Control's first plan, a party lost, a party back or restarted.
enum class ReplanReason { None, Start, Lost, Rejoin };
inline constexpr std::array kAllReplanReasons = {ReplanReason::None, ReplanReason::Start,
                                                 ReplanReason::Lost, ReplanReason::Rejoin};
const char* replan_reason_name(ReplanReason reason);  // "", "start", "lost", "rejoin"

// The word whose name is `name` among `all`, or nullopt.
template <typename Word, std::size_t N, typename Name>
std::optional<Word> word_named(std::string_view name, const std::array<Word, N>& all,
                               Name name_of) {
  for (Word w : all)
    if (name == name_of(w)) return w;
  return std::nullopt;
}

}  // namespace mars::reactive
