#include "reactive/control/scenario.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "core/file_io.h"
#include "core/file_kind.h"
#include "core/json_reader.h"
#include "parser/atom_text.h"
#include "parser/types.h"

namespace mars::reactive {
namespace {

// The canonical text of the atom (or action) `text`, once its predicate and objects are
// known to exist and fit in arity.
std::string checked_atom(const JsonReader& in, const std::string& key, const std::string& text,
                         bool is_action, const pddl::Domain& domain, const pddl::TypeTable& types) {
  std::size_t pos = 0;
  pddl::AtomText atom;
  const char* what = is_action ? "action" : "atom";
  try {
    atom = pddl::read_atom(text, pos, what);
  } catch (const pddl::AtomSyntaxError& e) {
    in.fail(key, fmt::format("\"{}\", column {}: {}", text, e.column(), e.what()));
  }
  if (text.find_first_not_of(" \t\r\n\f\v", pos) != std::string::npos)
    in.fail(key, fmt::format("\"{}\": text after the {} (one {} a key)", text, what, what));
  std::size_t arity = 0;
  bool found = false;
  if (is_action) {
    for (const pddl::Action& a : domain.actions)
      if (a.name == atom.name) {
        found = true;
        arity = pddl::all_parameters(a).size();
      }
  } else {
    for (const pddl::PredicateDecl& p : domain.predicates)
      if (p.name == atom.name) {
        found = true;
        arity = p.parameters.size();
      }
  }
  if (!found)
    in.fail(key, fmt::format("the domain has no {} '{}'", is_action ? "action" : "predicate",
                             atom.name));
  if (arity != atom.args.size())
    in.fail(key,
            fmt::format("'{}' takes {} arguments, {} given", atom.name, arity, atom.args.size()));
  for (const std::string& arg : atom.args)
    if (!types.has_object(arg)) in.fail(key, fmt::format("'{}' is no object of the problem", arg));
  return pddl::atom_text(atom);
}

}  // namespace

std::vector<ScenarioEvent> read_scenario(const std::string& path, const pddl::Domain& domain,
                                         const pddl::Problem& problem, int max_ticks) {
  const pddl::TypeTable types(domain, &problem);
  return read_json_text(read_file(path), path, [&](const nlohmann::json& root) {
    const JsonReader in(path);
    std::vector<ScenarioEvent> out;
    in.object(root, "");
    expect_no_other_kind(in, root, kScenarioKind);
    const nlohmann::json& events = in.array(in.member(root, "events", ""), "events");
    for (std::size_t k = 0; k < events.size(); ++k) {
      const std::string key = json_index("events", k);
      const nlohmann::json& e = in.object(events[k], key);
      ScenarioEvent event;
      event.key = key;
      event.tick = in.integer(in.member(e, "tick", key), json_key(key, "tick"));
      if (event.tick < 0 || event.tick >= max_ticks)
        in.fail(json_key(key, "tick"),
                fmt::format("tick {} is outside the run (0 .. {})", event.tick, max_ticks - 1));
      if (const auto* action = in.find(e, "no_effect", key)) {
        event.kind = ScenarioEvent::Kind::NoEffect;
        event.action =
            checked_atom(in, json_key(key, "no_effect"),
                         in.string(*action, json_key(key, "no_effect")), true, domain, types);
        // "times": how many of its executions from the tick on do nothing (a broken
        // actuator: a large number).
        if (const auto* times = in.find(e, "times", key)) {
          event.times = in.integer(*times, json_key(key, "times"));
          if (event.times < 1) in.fail(json_key(key, "times"), "times is 1 or more");
        }
      } else if (const auto* atom = in.find(e, "set", key)) {
        event.atom = checked_atom(in, json_key(key, "set"), in.string(*atom, json_key(key, "set")),
                                  false, domain, types);
        event.value = in.boolean(in.member(e, "value", key), json_key(key, "value"));
      } else if (const auto* removed = in.find(e, "remove", key)) {
        event.atom =
            checked_atom(in, json_key(key, "remove"), in.string(*removed, json_key(key, "remove")),
                         false, domain, types);
      } else {
        in.fail(key, "expected one of \"no_effect\", \"set\" or \"remove\"");
      }
      out.push_back(std::move(event));
    }
    std::stable_sort(out.begin(), out.end(), [](const ScenarioEvent& a, const ScenarioEvent& b) {
      return a.tick < b.tick;
    });
    return out;
  });
}

}  // namespace mars::reactive
