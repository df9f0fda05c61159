#include "reactive/failures/failure_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/file_io.h"
#include "core/file_kind.h"
#include "core/json_reader.h"
#include "core/progress.h"
#include "parser/checks.h"
#include "parser/parser.h"
#include "parser/source.h"

namespace mars::reactive {

std::string schema_of(const std::string& action) {
  std::size_t begin = action.find_first_not_of("( ");
  if (begin == std::string::npos) return "";
  const std::size_t end = action.find_first_of(" )", begin);
  return action.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

double FailureModel::no_effect_of(const std::string& schema) const {
  const auto it = no_effect.find(schema);
  return it == no_effect.end() ? no_effect_default : it->second;
}

const EventSchema* FailureModel::event(const std::string& schema) const {
  for (const EventSchema& e : events)
    if (e.name == schema) return &e;
  return nullptr;
}

pddl::Domain FailureModel::with_events(const pddl::Domain& domain) const {
  pddl::Domain out = domain;
  out.actions.insert(out.actions.end(), event_actions.begin(), event_actions.end());
  out.requirements.insert(out.requirements.end(), requirements.begin(), requirements.end());
  return out;
}

namespace {

using nlohmann::json;

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

const pddl::Action* domain_action(const pddl::Domain& domain, const std::string& name) {
  for (const pddl::Action& a : domain.actions)
    if (a.name == name) return &a;
  return nullptr;
}

// The events file: a PDDL domain file that holds only :requirements and :action sections
// (the predicates, types and constants are the domain's). Its schemas are checked as the
// domain's own actions would be, located in the events file.
void read_events_file(const std::string& path, const pddl::Domain& domain, FailureModel& model) {
  const std::string text = read_file(path);
  const pddl::SourceFile source(path, text);
  pddl::Domain events = pddl::parse_domain(text, path);
  auto refuse_section = [&](bool present, pddl::Location where, const char* what) {
    if (present)
      source.fail(where, fmt::format("an events file holds only :requirements and :action "
                                     "sections; declare the {} in the domain ({})",
                                     what, domain.file));
  };
  refuse_section(!events.types.empty(),
                 events.types.empty() ? pddl::Location{} : events.types[0].location, "types");
  refuse_section(!events.constants.empty(),
                 events.constants.empty() ? pddl::Location{} : events.constants[0].location,
                 "constants");
  refuse_section(!events.predicates.empty(),
                 events.predicates.empty() ? pddl::Location{} : events.predicates[0].location,
                 "predicates");
  refuse_section(!events.functions.empty(),
                 events.functions.empty() ? pddl::Location{} : events.functions[0].location,
                 "functions");
  for (const pddl::Action& a : events.actions)
    if (domain_action(domain, a.name))
      source.fail(a.location, fmt::format("event '{}' has the name of an action of the domain ({})",
                                          a.name, domain.file));
  // The schemas against the domain's names: undefined predicates, arities, types, unbound
  // variables are errors at their place in the events file.
  pddl::Domain check = domain;
  check.file = path;
  check.actions = events.actions;
  check.requirements.insert(check.requirements.end(), events.requirements.begin(),
                            events.requirements.end());
  // The domain's own warnings (checked with the domain) would come out again, under the
  // events file's name: only the events' are said.
  pddl::Domain declarations = check;
  declarations.actions.clear();
  const std::vector<std::string> known = pddl::check_domain(declarations, text);
  for (const std::string& w : pddl::check_domain(check, text))
    if (std::find(known.begin(), known.end(), w) == known.end()) warning("{}", w);
  model.event_actions = std::move(events.actions);
  model.requirements = std::move(events.requirements);
}

double probability(const JsonReader& in, const json& value, const std::string& key) {
  const double p = in.number(value, key);
  if (!(p >= 0 && p <= 1))
    in.fail(key, fmt::format("{} is not a probability: it must lie in [0, 1]", p));
  return p;
}

}  // namespace

FailureModel read_failure_model(const std::string& path, const pddl::Domain& domain) {
  const std::string text = read_file(path);
  return read_json_text(text, path, [&](const json& root) {
    const JsonReader in(path);
    FailureModel model;
    model.path = path;
    in.object(root, "");
    expect_file_format(in, root, "mars-failures", "a failure model, docs/failure-models.md");
    if (in.integer(in.member(root, "version", ""), "version") != 1)
      in.fail("version", "expected 1");
    static const std::set<std::string> known = {"format",      "version", "description",
                                                "events_file", "events",  "no_effect"};
    for (const auto& [name, value] : root.items())
      if (!known.count(name))
        in.fail(name,
                "unknown key (expected format, version, description, events_file, "
                "events, no_effect)");
    std::string events_path;  // the events file, relative to the model's folder
    if (const json* file = in.find(root, "events_file", "")) {
      const std::filesystem::path given = in.string(*file, "events_file");
      events_path =
          (given.is_absolute() ? given : std::filesystem::path(path).parent_path() / given)
              .string();
      if (!std::filesystem::exists(events_path))
        in.fail("events_file", fmt::format("no file {}", events_path));
      read_events_file(events_path, domain, model);
      for (const pddl::Action& a : model.event_actions)
        if (!root.contains("events") || !root["events"].is_object() ||
            !root["events"].contains(a.name))
          pddl::SourceFile(events_path, read_file(events_path))
              .fail(a.location,
                    fmt::format("event '{}' has no probability in the model ({}: key 'events.{}')",
                                a.name, path, a.name));
    }
    if (const json* events = in.find(root, "events", "")) {
      in.object(*events, "events");
      for (const auto& [given_name, spec] : events->items()) {
        const std::string key = json_key("events", given_name);
        EventSchema e;
        e.name = lower(given_name);
        e.key = key;
        if (const pddl::Action* a = domain_action(domain, e.name)) {
          e.file = domain.file;
          e.location = a->location;
        } else {
          const auto it = std::find_if(model.event_actions.begin(), model.event_actions.end(),
                                       [&](const pddl::Action& x) { return x.name == e.name; });
          if (it == model.event_actions.end())
            in.fail(key, fmt::format("no action '{}' in the domain ({}){}", e.name, domain.file,
                                     model.event_actions.empty() ? " and no events_file"
                                                                 : " nor in the events file"));
          e.file = events_path;
          e.location = it->location;
        }
        in.object(spec, key);
        const json* p = in.find(spec, "probability", key);
        const json* rate = in.find(spec, "rate", key);
        if ((p != nullptr) == (rate != nullptr))
          in.fail(key,
                  "give either \"probability\" (per tick) or \"rate\" (expected "
                  "occurrences per tick)");
        for (const auto& [name, value] : spec.items())
          if (name != "probability" && name != "rate")
            in.fail(json_key(key, name), "unknown key (expected probability or rate)");
        if (p) {
          e.probability = probability(in, *p, json_key(key, "probability"));
        } else {
          const double r = in.number(*rate, json_key(key, "rate"));
          if (!(r >= 0) || !std::isfinite(r))
            in.fail(json_key(key, "rate"), fmt::format("{} is not a rate: it must be >= 0", r));
          e.probability = 1 - std::exp(-r);  // at least one occurrence in a tick
        }
        model.events.push_back(std::move(e));
      }
    }
    if (const json* no_effect = in.find(root, "no_effect", "")) {
      in.object(*no_effect, "no_effect");
      for (const auto& [given_name, value] : no_effect->items()) {
        const std::string key = json_key("no_effect", given_name);
        const std::string name = lower(given_name);
        const double p = probability(in, value, key);
        if (name == "default") {
          model.no_effect_default = p;
          continue;
        }
        if (model.event(name))
          in.fail(key, fmt::format("'{}' is an event of the model: only actions the agents "
                                   "execute can have no effect",
                                   name));
        if (!domain_action(domain, name))
          in.fail(key, fmt::format("no action '{}' in the domain ({})", name, domain.file));
        model.no_effect[name] = p;
      }
    }
    return model;
  });
}

}  // namespace mars::reactive
