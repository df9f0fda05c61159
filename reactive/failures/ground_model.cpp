#include "reactive/failures/ground_model.h"

#include <fmt/format.h>

#include <filesystem>

#include "core/error.h"
#include "core/file_io.h"
#include "parser/parser.h"
#include "parser/source.h"
#include "sas/ground.h"
#include "sas/lifted.h"

namespace mars::reactive {

namespace {

// A ground action as literals over atom ids.
struct GroundAction {
  std::vector<int> pre_true, pre_false;
  struct Effect {
    std::vector<int> when_true, when_false;
    int atom = 0;
    bool add = false;
  };
  std::vector<Effect> effects;
};

// "block-path dust-storm w2 w1" (the grounder's name) -> "(block-path dust-storm w2 w1)".
std::string action_text(std::string name) {
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return "(" + name + ")";
}

bool holds_all(const AtomState& state, const std::vector<int>& yes, const std::vector<int>& no) {
  for (int a : yes)
    if (!state[a]) return false;
  for (int a : no)
    if (state[a]) return false;
  return true;
}

}  // namespace

struct GroundModel::Compiled {
  std::vector<std::string> names;  // by atom id ("" for the grounder's action atoms)
  std::unordered_map<std::string, int> ids;
  AtomState init;
  std::vector<GroundAction> actions;
  std::unordered_map<std::string, std::vector<int>> by_action;  // domain actions' branches
  std::vector<int> instances_per_schema;
};

GroundModel::~GroundModel() = default;
GroundModel::GroundModel(GroundModel&&) noexcept = default;

GroundModel::GroundModel(const FailureModel& model, const sas::PddlText& pddl,
                         ResourceLimits& limits)
    : model_(model), compiled_(std::make_unique<Compiled>()) {
  if (!pddl.present())
    throw UsageError(
        "a failure model needs the PDDL the task came from (a plan.json of `mars plan "
        "DOMAIN PROBLEM`; this task was read from a .sas file)");
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  const pddl::Domain domain = model.with_events(parsed.domain);
  const sas::lifted::Task lifted = sas::lifted::normalize(domain, parsed.problem, {});
  sas::ground::Grounding g = sas::ground::ground(lifted, limits);
  Compiled& c = *compiled_;
  const int atoms = g.atoms.size();
  c.names.resize(atoms);
  c.init.assign(atoms, 0);
  for (int a = 0; a < atoms; ++a) {
    if (g.atoms.pred(a) >= g.num_predicates) continue;  // the grounder's own action atoms
    c.names[a] = sas::ground::atom_pddl_name(lifted, g.atoms, a);
    c.ids.emplace(c.names[a], a);
    c.init[a] = a < static_cast<int>(g.in_init.size()) && g.in_init[a];
  }
  std::unordered_map<std::string, int> schema_index;
  for (std::size_t e = 0; e < model.events.size(); ++e)
    schema_index.emplace(model.events[e].name, static_cast<int>(e));
  c.instances_per_schema.assign(model.events.size(), 0);
  std::unordered_map<std::string, int> instance_of;
  for (const sas::ground::Operator& op : g.operators) {
    GroundAction a;
    for (int lit : op.precondition)
      (sas::ground::lit_negated(lit) ? a.pre_false : a.pre_true)
          .push_back(sas::ground::lit_atom(lit));
    a.pre_true.insert(a.pre_true.end(), op.static_true.begin(), op.static_true.end());
    for (const std::string& text : op.static_false)
      if (const auto it = c.ids.find(text); it != c.ids.end()) a.pre_false.push_back(it->second);
    for (const auto* list : {&op.dels, &op.adds})
      for (const sas::ground::Effect& e : *list) {
        GroundAction::Effect out;
        out.atom = e.atom;
        out.add = list == &op.adds;
        for (int lit : e.condition)
          (sas::ground::lit_negated(lit) ? out.when_false : out.when_true)
              .push_back(sas::ground::lit_atom(lit));
        a.effects.push_back(std::move(out));
      }
    const int index = static_cast<int>(c.actions.size());
    c.actions.push_back(std::move(a));
    const std::string text = action_text(op.name);
    const std::string& schema = lifted.actions[op.branch].name;
    if (const auto s = schema_index.find(schema); s != schema_index.end()) {
      auto [it, fresh] = instance_of.emplace(text, static_cast<int>(events_.size()));
      if (fresh) {
        events_.push_back({s->second, text, {}});
        ++c.instances_per_schema[s->second];
      }
      events_[it->second].branches.push_back(index);
    } else {
      c.by_action[text].push_back(index);
    }
  }
}

int GroundModel::instances_of(int schema) const { return compiled_->instances_per_schema[schema]; }
int GroundModel::num_atoms() const { return static_cast<int>(compiled_->names.size()); }
AtomState GroundModel::initial_state() const { return compiled_->init; }
const std::string& GroundModel::atom_name(int atom) const { return compiled_->names[atom]; }

int GroundModel::atom_id(const std::string& atom) const {
  const auto it = compiled_->ids.find(atom);
  return it == compiled_->ids.end() ? -1 : it->second;
}

AtomState GroundModel::state_of(const std::vector<std::string>& true_atoms) const {
  AtomState state(compiled_->names.size(), 0);
  for (const std::string& atom : true_atoms)
    if (const int id = atom_id(atom); id >= 0) state[id] = 1;
  return state;
}

std::vector<char> GroundModel::deleted_by_events() const {
  std::vector<char> out(compiled_->names.size(), 0);
  for (const Instance& instance : events_)
    for (int b : instance.branches)
      for (const GroundAction::Effect& e : compiled_->actions[b].effects)
        if (!e.add) out[e.atom] = 1;
  return out;
}

const std::vector<int>* GroundModel::action(const std::string& action) const {
  const auto it = compiled_->by_action.find(action);
  return it == compiled_->by_action.end() ? nullptr : &it->second;
}

int GroundModel::applicable(const std::vector<int>& branches, const AtomState& state) const {
  for (int b : branches) {
    const GroundAction& a = compiled_->actions[b];
    if (holds_all(state, a.pre_true, a.pre_false)) return b;
  }
  return -1;
}

void GroundModel::apply(int branch, AtomState& state, std::vector<AtomChange>& changes) const {
  const GroundAction& a = compiled_->actions[branch];
  // Conditions are read in the state before the action; deletes first, then adds.
  std::vector<const GroundAction::Effect*> firing;
  for (const GroundAction::Effect& e : a.effects)
    if (holds_all(state, e.when_true, e.when_false)) firing.push_back(&e);
  std::vector<AtomChange> before;  // first value of each atom touched
  for (const auto* e : firing) before.push_back({e->atom, static_cast<bool>(state[e->atom])});
  for (const auto* e : firing)
    if (!e->add) state[e->atom] = 0;
  for (const auto* e : firing)
    if (e->add) state[e->atom] = 1;
  for (std::size_t k = 0; k < before.size(); ++k) {
    const int atom = before[k].atom;
    bool first = true;  // one change per atom, however many effects touched it
    for (std::size_t j = 0; j < k; ++j) first &= before[j].atom != atom;
    if (first && static_cast<bool>(state[atom]) != before[k].value)
      changes.push_back({atom, static_cast<bool>(state[atom])});
  }
}

void GroundModel::undo(AtomState& state, const std::vector<AtomChange>& changes, std::size_t from) {
  for (std::size_t k = changes.size(); k > from; --k)
    state[changes[k - 1].atom] = !changes[k - 1].value;
}

void refuse_inapplicable_events(const GroundModel& ground, const std::string& problem_file) {
  const FailureModel& model = ground.model();
  for (std::size_t e = 0; e < model.events.size(); ++e) {
    if (ground.instances_of(static_cast<int>(e)) > 0) continue;
    const EventSchema& event = model.events[e];
    const std::string message = fmt::format(
        "event '{}' ({}: key '{}') can never apply: no instance of it is reachable from the "
        "initial state of {} (its precondition never holds, even relaxed)",
        event.name, model.path, event.key, problem_file);
    // The schema's line with a caret when its file is at hand (a plan.json carries the
    // domain's text, not always the file).
    const std::string text = std::filesystem::exists(event.file) ? read_file(event.file) : "";
    throw pddl::SourceFile(event.file, text).error(event.location, message);
  }
}

FailureModel load_failure_model(const std::string& path, const sas::PddlText& pddl,
                                ResourceLimits& limits) {
  if (!pddl.present())
    throw UsageError(
        "--failures needs the PDDL the task came from (a plan.json of `mars plan DOMAIN "
        "PROBLEM`; this one was read from a .sas file)");
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  FailureModel model = read_failure_model(path, parsed.domain);
  refuse_inapplicable_events(GroundModel(model, pddl, limits), pddl.problem_file);
  return model;
}

}  // namespace mars::reactive
