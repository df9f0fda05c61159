// The protocol's words (reactive/transport/protocol_words.h) as the messages carry them:
// every value goes out under its name and comes back as itself, a name that is none of
// them is bad input naming the key and the names it could be, and a word left out takes
// the protocol's default (or is an error where there is none).
#include "reactive/transport/protocol_words.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "reactive/transport/protocol.h"

using namespace mars;
using namespace mars::reactive;
using nlohmann::json;

namespace {

Message message(MessageKind kind, json body) {
  Message m;
  m.kind = kind;
  m.from = "rover-a";
  m.id = "rover-a#7";
  m.body = std::move(body);
  return m;
}

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("protocol words: every value goes out by its name and comes back",
          "[reactive][protocol]") {
  for (FixedBy by : kAllFixedBy) {
    TickDoneBody done;
    done.failure = FailureReport{"no effect: (navigate rover-a w2 w1)", by, "tried again"};
    const json body = to_body(done);
    CHECK(body["failure"]["fixed_by"] == fixed_by_name(by));
    CHECK(read_tick_done(message(MessageKind::TickDone, body)).failure->fixed_by == by);
  }
  for (TickState state : kAllTickStates) {
    TickDoneBody done;
    done.state = state;
    const json body = to_body(done);
    // No state is no key: a tick-done of nothing to say is {}.
    CHECK(body.contains("state") == (state != TickState::None));
    CHECK(read_tick_done(message(MessageKind::TickDone, body)).state == state);
  }
  for (HelpVerdict verdict : kAllHelpVerdicts) {
    HelpAnswerBody answer;
    answer.request = "rover-b/1";
    answer.answer = verdict;
    const json body = to_body(answer);
    CHECK(body["answer"] == verdict_name(verdict));
    CHECK(read_help_answer(message(MessageKind::HelpAnswer, body)).answer == verdict);
  }
  for (RecoveryBy by : kAllRecoveryBy) {
    RecoveryBody recovery;
    recovery.by = by;
    const json body = to_body(recovery);
    CHECK(body["by"] == recovery_by_name(by));
    CHECK(read_recovery(message(MessageKind::Recovery, body)).by == by);
  }
  for (TurnPhase phase : kAllTurnPhases) {
    const json body = to_body(TurnBody{phase});
    CHECK(body["phase"] == turn_phase_name(phase));
    CHECK(read_turn(message(MessageKind::Turn, body)).phase == phase);
  }
  for (StepEffect effect : kAllStepEffects) {
    const json body = to_body(ObservationBody{"(navigate rover-a w2 w1)", effect, std::nullopt, 0});
    CHECK(body["effect"] == step_effect_name(effect));
    CHECK(read_observation(message(MessageKind::Observation, body)).effect == effect);
  }
  for (ReplanReason reason : kAllReplanReasons) {
    const json body = to_body(ReplanRequestBody{reason, "rover-b is gone", {}});
    CHECK(body.contains("reason") == (reason != ReplanReason::None));
    CHECK(read_replan_request(message(MessageKind::ReplanRequest, body)).reason == reason);
  }
  // The names on the wire are those of docs/messages.md.
  CHECK(std::string(fixed_by_name(FixedBy::OtherAgent)) == "other-agent");
  CHECK(std::string(verdict_name(HelpVerdict::WillNot)) == "will-not");
  CHECK(std::string(recovery_by_name(RecoveryBy::RepairedOnline)) == "repaired-online");
  CHECK(std::string(step_effect_name(StepEffect::NoEffect)) == "none");
}

TEST_CASE("protocol words: a name that is no value is bad input at its key",
          "[reactive][protocol]") {
  const std::string fixed = error_of([] {
    read_tick_done(
        message(MessageKind::TickDone, {{"failure", {{"what", "x"}, {"fixed_by", "luck"}}}}));
  });
  CHECK_THAT(fixed, Catch::Contains("body.failure.fixed_by"));
  CHECK_THAT(fixed,
             Catch::Contains("'luck' is not one of retry, t-prime, online, other-agent, replan, "
                             "not-fixed"));
  CHECK_THAT(fixed, Catch::Contains("rover-a#7"));
  const std::string state = error_of([] {
    read_tick_done(message(MessageKind::TickDone, {{"state", "asleep"}}));
  });
  // The empty name of "nothing to say" is no name a peer sends: not offered.
  CHECK_THAT(state, Catch::Contains("'asleep' is not one of waits, idle, pending"));
  CHECK_THAT(error_of([] {
               read_turn(message(MessageKind::Turn, {{"phase", 3}}));
             }),
             Catch::Contains("body.phase"));
  CHECK_THAT(error_of([] {
               read_help_answer(
                   message(MessageKind::HelpAnswer, {{"request", "a/1"}, {"answer", "maybe"}}));
             }),
             Catch::Contains("'maybe' is not one of can-help, cannot, will-not"));
}

TEST_CASE("protocol words: a word left out takes the protocol's default", "[reactive][protocol]") {
  CHECK(read_tick_done(message(MessageKind::TickDone, json::object())).state == TickState::None);
  CHECK(read_tick_done(message(MessageKind::TickDone, {{"failure", json::object()}}))
            .failure->fixed_by == FixedBy::NotFixed);
  CHECK(read_help_answer(message(MessageKind::HelpAnswer, {{"request", "a/1"}})).answer ==
        HelpVerdict::Cannot);
  CHECK(read_replan_request(message(MessageKind::ReplanRequest, json::object())).reason ==
        ReplanReason::None);
  CHECK_FALSE(read_observation(message(MessageKind::Observation, {{"action", "(a)"}})).effect);
  // A turn or a recovery that does not say which is not one: there is no default.
  CHECK_THAT(error_of([] { read_turn(message(MessageKind::Turn, json::object())); }),
             Catch::Contains("body.phase"));
  CHECK_THAT(error_of([] {
               read_recovery(message(MessageKind::Recovery, {{"actions", json::array()}}));
             }),
             Catch::Contains("body.by"));
}
