#include "reactive/failures/task_projection.h"

#include <fmt/format.h>

#include <algorithm>
#include <unordered_set>

namespace mars::reactive {

namespace {

std::string predicate_of(const std::string& atom) {
  return atom.substr(1, atom.find_first_of(" )") - 1);
}

}  // namespace

TaskProjection::TaskProjection(const sas::Task& task, const GroundModel& ground)
    : task_(task), ground_(ground) {
  const int atoms = ground.num_atoms();
  atom_kind_.assign(atoms, Atom::Other);
  atom_var_.assign(atoms, -1);
  relied_on_.assign(atoms, 0);
  const std::unordered_set<std::string> static_predicates(task.static_predicates.begin(),
                                                          task.static_predicates.end());
  for (int a = 0; a < atoms; ++a) {
    const std::string& name = ground.atom_name(a);
    if (!name.empty() && !static_predicates.count(predicate_of(name)))
      atom_kind_[a] = Atom::Unreached;  // unless a table below has it
  }
  for (const std::string& text : task.irrelevant_atoms)
    if (const int a = ground.atom_id(text); a >= 0) atom_kind_[a] = Atom::Irrelevant;
  std::vector<int> static_true(task.static_atoms.size(), -1);
  std::vector<int> static_false(task.static_false_atoms.size(), -1);
  for (std::size_t i = 0; i < task.static_atoms.size(); ++i)
    if (const int a = ground.atom_id(task.static_atoms[i]); a >= 0) {
      atom_kind_[a] = Atom::StaticTrue;
      static_true[i] = a;
    }
  for (std::size_t i = 0; i < task.static_false_atoms.size(); ++i)
    if (const int a = ground.atom_id(task.static_false_atoms[i]); a >= 0) {
      atom_kind_[a] = Atom::StaticFalse;
      static_false[i] = a;
    }
  for (const sas::Operator& op : task.operators) {
    for (int i : op.static_true)
      if (static_true[i] >= 0) relied_on_[static_true[i]] = 1;
    for (int i : op.static_false)
      if (static_false[i] >= 0) relied_on_[static_false[i]] = 1;
  }
  // Values last: a static atom that T' holds as a variable is read as that variable.
  value_atoms_.resize(task.num_variables());
  default_value_.assign(task.num_variables(), -1);
  for (int var = 0; var < task.num_variables(); ++var) {
    const auto& values = task.variables[var].values;
    for (int value = 0; value < static_cast<int>(values.size()); ++value) {
      int atom = -1;
      if (values[value].rfind("Atom ", 0) == 0) {
        atom = ground.atom_id(sas::value_name_to_pddl(values[value]));
        if (atom >= 0) {
          atom_kind_[atom] = Atom::Value;
          atom_var_[atom] = var;
        }
      } else if (default_value_[var] < 0) {
        default_value_[var] = value;  // "<none of those>" or "NegatedAtom ..."
      }
      value_atoms_[var].push_back(atom);
    }
  }
  groups_of_var_.resize(task.num_variables());
  for (std::size_t g = 0; g < task.mutex_groups.size(); ++g)
    for (const sas::Fact& f : task.mutex_groups[g].facts) {
      auto& groups = groups_of_var_[f.var];
      if (groups.empty() || groups.back() != static_cast<int>(g))
        groups.push_back(static_cast<int>(g));
    }
}

int TaskProjection::read_variable(int var, const AtomState& state) const {
  int found = -1;
  for (int value = 0; value < static_cast<int>(value_atoms_[var].size()); ++value) {
    const int atom = value_atoms_[var][value];
    if (atom < 0 || !state[atom]) continue;
    if (found >= 0) return -2;  // two values at once
    found = value;
  }
  return found >= 0 ? found : default_value_[var];
}

std::vector<int> TaskProjection::values_of(const AtomState& state) const {
  std::vector<int> values(task_.num_variables());
  for (int var = 0; var < task_.num_variables(); ++var) values[var] = read_variable(var, state);
  return values;
}

void TaskProjection::write(const std::vector<int>& values, AtomState& state) const {
  for (int var = 0; var < task_.num_variables(); ++var)
    for (int value = 0; value < static_cast<int>(value_atoms_[var].size()); ++value)
      if (const int atom = value_atoms_[var][value]; atom >= 0) state[atom] = value == values[var];
}

std::string TaskProjection::mutex_violation(const std::vector<int>& values,
                                            const std::vector<int>& vars) const {
  std::vector<int> seen;
  for (int var : vars)
    for (int g : groups_of_var_[var]) {
      if (std::find(seen.begin(), seen.end(), g) != seen.end()) continue;
      seen.push_back(g);
      std::vector<std::string> held;
      for (const sas::Fact& f : task_.mutex_groups[g].facts)
        if (values[f.var] == f.value)
          held.push_back(sas::value_name_to_pddl(task_.variables[f.var].values[f.value]));
      if (held.size() > 1)
        return fmt::format("{} hold together, which a mutex group of the task excludes",
                           fmt::join(held, " and "));
    }
  return "";
}

Projection TaskProjection::project(const std::vector<int>& base, const AtomState& state,
                                   const std::vector<AtomChange>& changes) const {
  Projection out;
  out.values = base;
  std::vector<int> touched;
  std::string broken;
  // An atom may change twice (two events): what counts is how it ends, in `state`.
  for (const AtomChange& c : changes) {
    const std::string& name = ground_.atom_name(c.atom);
    switch (atom_kind_[c.atom]) {
      case Atom::Value:
        if (std::find(touched.begin(), touched.end(), atom_var_[c.atom]) == touched.end())
          touched.push_back(atom_var_[c.atom]);
        break;
      case Atom::StaticTrue:
        if (!state[c.atom] && relied_on_[c.atom] && broken.empty())
          broken = fmt::format("{} is false, and the task compiled it away as always true", name);
        break;
      case Atom::StaticFalse:
        if (state[c.atom] && relied_on_[c.atom] && broken.empty())
          broken = fmt::format("{} holds, and the task compiled it away as always false", name);
        break;
      case Atom::Unreached:
        if (state[c.atom]) {
          out.kind = Projection::Kind::Outside;
          out.why = fmt::format(
              "{} holds, and no variable of the task has it (the translator never reached it)",
              name);
          return out;
        }
        break;
      case Atom::Irrelevant:
      case Atom::Other:
        break;
    }
  }
  for (int var : touched) {
    const int value = read_variable(var, state);
    if (value < 0) {
      std::vector<std::string> held;
      for (int atom : value_atoms_[var])
        if (atom >= 0 && state[atom]) held.push_back(ground_.atom_name(atom));
      out.kind = Projection::Kind::Outside;
      out.why = value == -2 ? fmt::format("{} hold together: they are values of one variable ({})",
                                          fmt::join(held, " and "), task_.variables[var].name)
                            : fmt::format("no value of variable {} holds, and it always has one",
                                          task_.variables[var].name);
      return out;
    }
    out.values[var] = value;
  }
  if (std::string why = mutex_violation(out.values, touched); !why.empty()) {
    out.kind = Projection::Kind::MutexBroken;
    out.why = std::move(why);
    return out;
  }
  if (!broken.empty()) {
    out.kind = Projection::Kind::BrokenStatic;
    out.why = std::move(broken);
  }
  return out;
}

}  // namespace mars::reactive
