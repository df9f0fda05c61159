#include "reactive/control/run_replay.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_file.h"
#include "parser/atom_text.h"
#include "reactive/execution/agent_options.h"
#include "reactive/transport/protocol.h"
#include "validate/execution.h"

namespace mars::reactive {

namespace {

// Whether the act at `k` had its effect: the answer to its `sensed` (see the header),
// both within the act's tick (up to the next `tick`).
bool had_effect(const std::vector<Message>& log, std::size_t k, const std::string& action) {
  const Message& act = log[k];
  for (std::size_t j = k + 1; j < log.size() && log[j].kind != MessageKind::Tick; ++j) {
    const Message& sensed = log[j];
    if (sensed.kind != MessageKind::Sensed || sensed.to != act.from || sensed.tick != act.tick)
      continue;
    try {
      if (read_sensed(sensed).action != action) continue;
    } catch (const InputError&) {
      continue;
    }
    for (std::size_t i = j + 1; i < log.size() && log[i].kind != MessageKind::Tick; ++i) {
      const Message& done = log[i];
      if (done.kind != MessageKind::TickDone ||
          (done.from != act.from && done.from != kMonitorName))
        continue;
      try {
        return read_tick_done(done).state != TickState::Pending;
      } catch (const InputError&) {
        return true;
      }
    }
    return true;
  }
  return true;
}

}  // namespace

std::vector<WorldChange> world_changes(const std::vector<Message>& log) {
  std::vector<WorldChange> out;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const Message& m = log[k];
    try {
      switch (m.kind) {
        case MessageKind::Tick:
          out.push_back({WorldChange::Kind::Tick, m.tick, k, {}, {}, false, {}, true});
          break;
        case MessageKind::Event: {
          const EventBody e = read_event(m);
          if (e.atom.empty()) break;  // an action refused, an executor's trouble
          out.push_back({WorldChange::Kind::Event, m.tick, k, {}, e.atom, e.value, e.cause, true});
          break;
        }
        case MessageKind::Act: {
          const ActBody a = read_act(m);
          out.push_back({WorldChange::Kind::Act,
                         m.tick,
                         k,
                         m.from,
                         a.action,
                         false,
                         {},
                         had_effect(log, k, a.action)});
          break;
        }
        default:
          break;
      }
    } catch (const InputError&) {
      // A body the parties could not read either: it changed nothing.
    }
  }
  return out;
}

RunLog read_run_log(const std::string& path) {
  RunLog out;
  std::istringstream lines(read_file(path));
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.empty()) continue;
    const std::string where = fmt::format("{}:{}", path, n);
    nlohmann::json m = parse_json_text(line, where);
    if (!m.is_object() || !m.contains("kind") || !m["kind"].is_string() || !m.contains("body") ||
        !m["body"].is_object())
      throw InputError::in_file(where, "not a message of mars simulate");
    // A log cut by hand may leave out the rest of the envelope.
    if (!m.contains("tick")) m["tick"] = 0;
    if (!m.contains("from")) m["from"] = "?";
    if (!m.contains("to")) m["to"] = "?";
    Message message = Message::from_json(m, where);
    // The world runs an act, and sets an event's atom, as an atom: one that is none is bad
    // input where it is.
    try {
      std::size_t pos = 0;
      if (message.kind == MessageKind::Act)
        pddl::read_atom(read_act(message).action, pos, "action");
      if (message.kind == MessageKind::Event)
        if (const EventBody e = read_event(message); !e.atom.empty())
          pddl::read_atom(e.atom, pos, "atom");
    } catch (const pddl::AtomSyntaxError& e) {
      throw InputError::in_file(where, fmt::format("body: {}", e.what()));
    } catch (const InputError&) {
      // A body that does not fit its kind: the parties skipped it, so does the replay.
    }
    out.messages.push_back(std::move(message));
    out.lines.push_back(n);
  }
  return out;
}

ReplayResult replay_changes(
    const pddl::Domain& domain, const pddl::Problem& problem,
    const std::vector<WorldChange>& changes, bool stop_at_refused,
    const std::function<void(int, const validate::Execution&)>& each_world) {
  validate::Execution world(domain, problem);
  ReplayResult out;
  if (each_world) each_world(0, world);
  for (const WorldChange& c : changes) {
    switch (c.kind) {
      case WorldChange::Kind::Tick:
        if (each_world) each_world(c.tick, world);
        break;
      case WorldChange::Kind::Event:
        world.set_atom(c.what, c.value);
        ++out.events;
        break;
      case WorldChange::Kind::Act: {
        if (!c.had_effect) break;
        std::size_t pos = 0;
        const pddl::AtomText atom = pddl::read_atom(c.what, pos, "action");
        if (const auto issue = world.apply({atom.name, atom.args, 0, 0}, out.actions + 1)) {
          out.refused.push_back({c.tick, c.what, issue->message, c.message});
          if (stop_at_refused) return out;
          break;
        }
        ++out.actions;
        if (each_world) each_world(c.tick, world);
        break;
      }
    }
  }
  out.goal_holds = world.goal_holds();
  return out;
}

}  // namespace mars::reactive
