#include "cli/run_log.h"

#include <nlohmann/json.hpp>

#include "cli/message_text.h"
#include "core/progress.h"
#include "reactive/control/run_report.h"

namespace mars::cli {

void EventLog::add(const reactive::Message& m) {
  const std::string line = readable_message(m);
  nlohmann::json json = m.to_json();
  json["body"]["time"]["logged_us"] = reactive::monotonic_us();  // when Control saw it
  std::lock_guard<std::mutex> lock(mutex_);
  if (outputs_) {
    if (!events_.empty()) outputs_->append(events_, json.dump() + "\n");
  } else {
    text_ += json.dump() + "\n";
  }
  if (keep_messages_) messages_.push_back(m);
  if (!line.empty()) progress("tick {}: {}", m.tick, line);
}

std::string EventLog::text() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return text_;
}

std::vector<reactive::Message> EventLog::messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_;
}

std::string run_report(const std::string& command, const std::string& domain,
                       const std::string& problem, const std::string& transport,
                       const std::string& executors, const reactive::AgentOptions& parties,
                       const reactive::SimulateResult& result, const EventLog& log) {
  reactive::RunReportInput input;
  input.command = command;
  input.domain_file = domain;
  input.problem_file = problem;
  input.result = result;
  input.transport = transport;
  input.executors = executors;
  input.agents = parties.team.empty() ? std::vector<std::string>{"agent"} : parties.team;
  input.messages = log.messages();
  return reactive::run_report_html(input);
}

}  // namespace mars::cli
