// A picture of one run (`mars simulate --report run.html`, `mars run --report ...`): one
// self-contained HTML file (inline CSS and SVG, no script, no server, no network; a
// content security policy says so to the browser) with a timeline per agent (what it did
// each tick, its waits, its failures and how each was fixed and by whom, the help asked
// and answered between agents, the world's events and the executors' troubles), the first
// plan's schedule drawn under what happened, and the summary's figures. Everything drawn
// comes from the run's result and its messages, read as the replay reads them
// (control/run_replay.h); elements carry data-* attributes (lane, failure, help, figure) so
// that a test, or a script of the user's, can find them.
#pragma once

#include <string>
#include <vector>

#include "reactive/control/simulate.h"
#include "reactive/transport/messages.h"

namespace mars::reactive {

struct RunReportInput {
  std::string command;  // "mars simulate", "mars run"
  std::string domain_file, problem_file;
  SimulateResult result;
  std::string transport = "in-process";  // a broker's URL
  std::string executors;                 // `mars run`: "stdio" or the executors' broker
  std::vector<std::string> agents;       // one lane each, in the team's order
  std::vector<Message> messages;         // every message of the run, in the order sent
};

std::string run_report_html(const RunReportInput& input);

}  // namespace mars::reactive
