// What `mars simulate` and `mars run` write besides the summary: the events file (every
// message of the run, one JSON line each, --events), the readable log on stderr, and the
// picture of the run (--report, reactive/control/run_report.h). The log takes messages
// from whichever thread sees them (over a broker, the network thread).
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "core/output_set.h"
#include "reactive/control/simulate.h"
#include "reactive/transport/messages.h"

namespace mars::cli {

class EventLog {
 public:
  EventLog() = default;
  // Streamed: each line goes to the staged events file `events` of `outputs` at once
  // (core/output_set.h), so that a run of a day does not hold its log in memory; the
  // messages are kept only when `keep_messages` (for the report).
  EventLog(OutputSet& outputs, std::string events, bool keep_messages)
      : outputs_(&outputs), events_(std::move(events)), keep_messages_(keep_messages) {}
  void add(const reactive::Message& m);
  std::string text() const;  // the events file (empty when streamed)
  std::vector<reactive::Message> messages() const;

 private:
  mutable std::mutex mutex_;
  OutputSet* outputs_ = nullptr;
  std::string events_;  // "" without --events
  bool keep_messages_ = true;
  std::string text_;
  std::vector<reactive::Message> messages_;
};

// The report of a run: `command` ("mars run"), the PDDL files, its transport ("in-process"
// or the broker) and executors (`mars run`: "stdio" or their broker; else ""), the team
// (empty: the one agent "agent"), the result and what the run kept.
std::string run_report(const std::string& command, const std::string& domain,
                       const std::string& problem, const std::string& transport,
                       const std::string& executors, const reactive::AgentOptions& parties,
                       const reactive::SimulateResult& result, const EventLog& log);

}  // namespace mars::cli
