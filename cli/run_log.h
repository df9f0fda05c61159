// What `mars simulate` and `mars run` write besides the summary: the events file (every
// message of the run, one JSON line each, --events), the readable log on stderr, and the
// picture of the run (--report, reactive/control/run_report.h). The log takes messages
// from whichever thread sees them (over a broker, the network thread).
#pragma once

#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reactive/control/simulate.h"
#include "reactive/transport/messages.h"

namespace mars::cli {

class EventLog {
 public:
  void add(const reactive::Message& m);
  std::string text() const;  // the events file
  std::vector<reactive::Message> messages() const;

 private:
  mutable std::mutex mutex_;
  std::string text_;
  std::vector<reactive::Message> messages_;
};

// The report of a run: `command` ("mars run"), the PDDL files, the summary as printed, the
// team (empty: the one agent "agent") and what the run kept.
std::string run_report(const std::string& command, const std::string& domain,
                       const std::string& problem, const nlohmann::json& summary,
                       const reactive::AgentOptions& parties,
                       const reactive::SimulateResult& result, const EventLog& log);

}  // namespace mars::cli
