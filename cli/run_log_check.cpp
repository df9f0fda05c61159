#include "cli/run_log_check.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_file.h"
#include "parser/atom_text.h"
#include "validate/execution.h"

namespace mars::cli {

using nlohmann::json;

nlohmann::json check_run_log(const pddl::Domain& domain, const pddl::Problem& problem,
                             const std::string& log_path) {
  std::vector<json> log;
  std::vector<int> line_of;  // each message's line in the file, for errors
  std::istringstream lines(read_file(log_path));
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.empty()) continue;
    json m = parse_json_text(line, fmt::format("{}:{}", log_path, n));
    if (!m.is_object() || !m.contains("kind") || !m["kind"].is_string() || !m.contains("body") ||
        !m["body"].is_object())
      throw InputError::in_file(fmt::format("{}:{}", log_path, n),
                                "not a message of mars simulate");
    log.push_back(std::move(m));
    line_of.push_back(n);
  }
  validate::Execution world(domain, problem);
  json out = {{"format", "mars-run-check"}, {"version", 1}, {"valid", true}};
  int actions = 0, events = 0;
  const auto text = [](const json& body, const char* key) {
    return body.contains(key) && body[key].is_string() ? body[key].get<std::string>()
                                                       : std::string();
  };
  // One message of the log; false when the replay stops there (an act the world refuses).
  const auto replay = [&](std::size_t k) {
    const json& m = log[k];
    const json& body = m["body"];
    if (m["kind"] == "event" && body.contains("atom") && body.contains("value") &&
        body["value"].is_boolean()) {
      world.set_atom(text(body, "atom"), body["value"].get<bool>());
      ++events;
      return true;
    }
    if (m["kind"] != "act") return true;
    // What became of it: the tick-done that follows the `sensed` of this action.
    const std::string action = text(body, "action");
    bool had_effect = true;
    for (std::size_t j = k + 1; j < log.size(); ++j) {
      if (log[j]["kind"] != "sensed" || text(log[j]["body"], "action") != action) continue;
      for (std::size_t i = j + 1; i < log.size(); ++i)
        if (log[i]["kind"] == "tick-done") {
          had_effect = text(log[i]["body"], "state") != "pending";
          break;
        }
      break;
    }
    if (!had_effect) return true;
    std::size_t pos = 0;
    const pddl::AtomText atom = pddl::read_atom(action, pos, "action");
    if (const auto issue = world.apply({atom.name, atom.args, 0, 0}, actions + 1)) {
      out["valid"] = false;
      out["issue"] = fmt::format("{} cannot run in the replayed world: {}", action, issue->message);
      return false;
    }
    ++actions;
    return true;
  };
  for (std::size_t k = 0; k < log.size(); ++k) {
    try {
      if (!replay(k)) break;
    } catch (const pddl::AtomSyntaxError& e) {
      // An atom or action that is not one: bad input, where it is.
      throw InputError::in_file(fmt::format("{}:{}", log_path, line_of[k]),
                                fmt::format("body: {}", e.what()));
    }
  }
  out["actions"] = actions;
  out["events"] = events;
  out["goal_holds"] = out["valid"].get<bool>() && world.goal_holds();
  return out;
}

}  // namespace mars::cli
