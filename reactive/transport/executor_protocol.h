// The executor protocol, version 1 (docs/messages.md, "Executors outside mars"): how mars
// dispatches an action to an executor it does not contain (a robot, a test rig) and what
// the executor answers: the outcome and what it senses. The objects are the same on every
// carrier (JSON lines on a child's stdin and stdout, control/child_executor.h; MQTT topics,
// net/mqtt_executors.h). An answer is read here, once, where it enters mars: a line that
// does not fit is an InputError naming the key, which mars takes as a malformed answer.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mars::reactive {

inline constexpr int kExecutorProtocolVersion = 1;

// mars -> executor. `hello` opens the conversation; the executor answers `ready`.
struct ExecutorHello {
  std::vector<std::string> agents;  // the agents this executor is to run actions for
  std::vector<std::string> team;    // every agent of the run
  std::string domain, problem;      // the PDDL files of the run (absolute paths)
};

// At the start of every tick: what do you sense? `believed` is what mars holds true now
// (an executor that senses only its own robot may take the rest of the world from it).
struct SenseRequest {
  long long id = 0;
  int tick = 0;
  std::vector<std::string> believed;
};

// Run `action` of `agent`; answer within `deadline_s` seconds.
struct Dispatch {
  long long id = 0;
  int tick = 0;
  std::string agent;
  std::string action;
  double deadline_s = 0;
};

std::string hello_line(const ExecutorHello& hello);  // one JSON object, no newline
std::string sense_line(const SenseRequest& request);
std::string dispatch_line(const Dispatch& dispatch);
std::string stop_line(const std::string& status);  // the run is over; no answer expected

// What an executor senses: a part of the world (the atoms listed as true are true, those
// listed as false are false, the rest is as mars believed), or the whole world (`world`:
// every atom not listed is false, static ones included).
struct Senses {
  std::optional<std::vector<std::string>> world;
  std::vector<std::string> true_atoms;
  std::vector<std::string> false_atoms;
};

enum class ActionOutcome { Done, Failed, NoEffect };
const char* outcome_name(ActionOutcome outcome);  // done, failed, no-effect

// executor -> mars.
struct ExecutorAnswer {
  enum class Kind { Ready, Outcome, Sensed } kind = Kind::Ready;
  long long id = 0;                 // outcome, sensed: the id of the request it answers
  int version = 0;                  // ready
  std::vector<std::string> agents;  // ready: the agents it runs actions for
  std::string agent, action;        // outcome: may repeat the dispatch's, then must match
  ActionOutcome outcome = ActionOutcome::Done;
  std::string reason;  // outcome: why it failed or did nothing
  Senses senses;       // outcome, sensed
};

// Reads one line from an executor. Throws InputError naming `where` (the executor) and the
// key that does not fit. read_answer_id gets the id alone, from a line that may be bad
// otherwise, so that a malformed answer can still be matched to its request.
ExecutorAnswer read_executor_answer(const std::string& line, const std::string& where);
std::optional<long long> read_answer_id(const std::string& line);

}  // namespace mars::reactive
