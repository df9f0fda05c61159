// The body of each kind of message of docs/messages.md, as a struct. A message is read once,
// where it enters a party (an agent, Control): read_body() checks the members and throws
// InputError naming the key that does not fit; past that point the parties read fields,
// not JSON. A member that is missing takes its default (a peer of an older version may
// leave one out); a member of the wrong type is an error. to_body() writes the JSON a
// message carries: a member that was not given stays out. A word of the protocol
// (protocol_words.h) that is none of its values is an error naming the key.
#pragma once

#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "reactive/transport/messages.h"
#include "reactive/transport/protocol_words.h"

namespace mars::reactive {

// Seconds (and sent_us, microseconds) by name: body.time, the only part that differs
// between runs.
using Timings = std::map<std::string, double>;

struct TickBody {  // tick: the world as the sensors read it
  std::vector<std::string> atoms;
};

// turn (control -> one party, in the team's order): "monitor" (check the monitor
// parameters, handle a failure) or "act" (act when the next step is free).
struct TurnBody {
  TurnPhase phase = TurnPhase::Monitor;  // required
};

struct ActBody {  // act (executor -> control), execute (monitor -> executor)
  std::string action;
  long long cost = 0;
};

struct SensedBody {  // sensed (control -> the party that acted)
  std::string action;
  std::vector<std::string> atoms;
};

struct ObservationBody {  // an agent to all: effect; an executor to its monitor: atoms
  std::string action;
  std::optional<StepEffect> effect;
  std::optional<std::vector<std::string>> atoms;
  std::optional<int> step;  // the plan step it was (0-based), with effect
};

struct DiscrepancyBody {
  std::string what;
};

// A plan step the new plan leaves out, and why.
struct SkippedStep {
  int step = 0;  // in the plan it replaces (0-based)
  std::string action;
  std::string why;
};

struct RecoveryBody {
  RecoveryBy by = RecoveryBy::Repaired;  // required
  std::vector<std::string> actions;
  std::optional<int> resume_step;  // missing: past the plan's end
  std::string helper;              // other-agent only
  // The team's plan from now on (the recovery, then the steps still to run) and the world
  // it starts from: every party takes it as its new plan.
  std::vector<std::string> plan;
  std::optional<std::vector<std::string>> state;
  std::vector<SkippedStep> skipped;
};

struct HelpRequestBody {
  std::string request;  // "<asker>/<n>"
  std::vector<std::string> fluents;
  std::vector<std::string> state;  // the asker's world
};

struct HelpAnswerBody {
  std::string request;
  HelpVerdict answer = HelpVerdict::Cannot;  // missing: cannot
  // The helper's search; absent when it could not even look (no T', a bad request).
  struct Offer {
    std::vector<std::string> path;
    long long path_cost = 0;
    long long total_cost = -1;
    bool rejoins = false;
    std::vector<std::string> back;   // rejoins only: its way back onto the plan
    std::optional<int> resume_step;  // rejoins only
  };
  std::optional<Offer> offer;
  std::string reason;
  Timings time;
};

// From Control: reason "start" (the first plan), "lost" (a party is gone: plan again
// without those in `without`) or "rejoin" (a party is back); from an agent to itself: no
// reason, what failed.
struct ReplanRequestBody {
  ReplanReason reason = ReplanReason::None;
  std::string what;
  std::vector<std::string> without;
};

struct NewPlanBody {
  std::vector<std::string> plan;
  long long cost = 0;
  std::optional<std::vector<std::string>> state;  // a replan: the world it was made from
  std::vector<std::string> without;               // agents gone, with no part in it
  long long expanded = -1;  // what the planning call cost: the bound of reactive searches
};

struct EventBody {  // from "world": an atom set by an event, or an action refused
  std::string atom;
  bool value = false;
  std::string cause;
  std::string refused;  // the action the world refused; then `why`
  std::string why;
  // An external executor's outcome that is not a plain "done" (`mars run`): the agent whose
  // executor it is, the action ("" for a sense request), "failed", "no-effect", "late",
  // "malformed", "gone" or "done" (done, where mars believed it could not run); then `why`.
  std::string executor;
  std::string action;
  std::string outcome;
};

struct FailureReport {
  std::string what;
  FixedBy fixed_by = FixedBy::NotFixed;
  std::string reason;
};

struct TickDoneBody {
  std::optional<FailureReport> failure;
  bool report = false;  // an answer to stop: the party's report (its timings)
  Timings time;
  // An answer to turn or sensed instead of an act (protocol_words.h).
  TickState state = TickState::None;
  std::vector<std::string> orders;  // one monitor: the executors it sent an action to
};

struct StopBody {
  std::string status;
};

// Reading: throws InputError naming `where` and the key ("body.atoms[2]").
TickBody read_tick(const Message& m);
TurnBody read_turn(const Message& m);
ActBody read_act(const Message& m);
SensedBody read_sensed(const Message& m);
ObservationBody read_observation(const Message& m);
DiscrepancyBody read_discrepancy(const Message& m);
RecoveryBody read_recovery(const Message& m);
HelpRequestBody read_help_request(const Message& m);
HelpAnswerBody read_help_answer(const Message& m);
ReplanRequestBody read_replan_request(const Message& m);
NewPlanBody read_new_plan(const Message& m);
EventBody read_event(const Message& m);
TickDoneBody read_tick_done(const Message& m);
StopBody read_stop(const Message& m);

// Writing: the message of each body (kind, body; the sender fills tick, from, to).
nlohmann::json to_body(const TickBody& b);
nlohmann::json to_body(const TurnBody& b);
nlohmann::json to_body(const ActBody& b);
nlohmann::json to_body(const SensedBody& b);
nlohmann::json to_body(const ObservationBody& b);
nlohmann::json to_body(const DiscrepancyBody& b);
nlohmann::json to_body(const RecoveryBody& b);
nlohmann::json to_body(const HelpRequestBody& b);
nlohmann::json to_body(const HelpAnswerBody& b);
nlohmann::json to_body(const ReplanRequestBody& b);
nlohmann::json to_body(const NewPlanBody& b);
nlohmann::json to_body(const EventBody& b);
nlohmann::json to_body(const TickDoneBody& b);
nlohmann::json to_body(const StopBody& b);

}  // namespace mars::reactive
