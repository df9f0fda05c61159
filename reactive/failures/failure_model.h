// A failure model (docs/failure-models.md): what can go wrong in a domain, written by the
// user next to it. Exogenous events are PDDL action schemas, either actions of the domain
// that no agent runs (the Mars storm's `block-path`) or schemas of an events file read
// with mars's own PDDL parser, each with a probability per tick; every action schema has
// a probability of having no effect when executed (a default, and per schema). The model
// is read once and checked against the domain; a bad one is InputError (exit 31) naming
// the model's key, or the file, line and column of the schema, with the reason.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "parser/ast.h"

namespace mars::reactive {

struct EventSchema {
  std::string name;        // the action schema, lower-case as the parser reads names
  double probability = 0;  // per tick: with it, one applicable instance (drawn uniformly) happens
  std::string key;         // "events.block-path", for messages
  std::string file;        // where the schema is written: the domain or the events file
  pddl::Location location;
};

struct FailureModel {
  std::string path;  // the model file, for messages
  std::vector<EventSchema> events;
  // The events file's schemas (not in the domain), and its requirements.
  std::vector<pddl::Action> event_actions;
  std::vector<pddl::Requirement> requirements;
  double no_effect_default = 0;
  std::map<std::string, double> no_effect;  // by action schema

  // The probability that an executed action of `schema` ("navigate") has no effect.
  double no_effect_of(const std::string& schema) const;
  const EventSchema* event(const std::string& schema) const;  // nullptr: not an event
  // `domain` with the events file's schemas as actions of its own.
  pddl::Domain with_events(const pddl::Domain& domain) const;
};

// Reads and checks `path` against `domain` (already parsed and checked). Throws InputError.
FailureModel read_failure_model(const std::string& path, const pddl::Domain& domain);

// "(navigate rover-a w2 w1)" or "navigate rover-a w2 w1" -> "navigate".
std::string schema_of(const std::string& action);

}  // namespace mars::reactive
