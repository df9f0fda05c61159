#include "reactive/observation/observation.h"

#include <fmt/format.h>

#include <unordered_set>

#include "core/error.h"

namespace mars::reactive {
namespace {

[[noreturn]] void fail_at(const std::string& file, const GivenAtom& atom,
                          const std::string& message) {
  if (atom.line > 0) {
    SourceLocation where{file, atom.line, atom.column};
    throw InputError(where, message, render_diagnostic(where, message, atom.source_line));
  }
  const std::string text =
      atom.key.empty() ? message : fmt::format("key '{}': {}", atom.key, message);
  throw InputError::in_file(file, text);
}

std::string predicate_of(const std::string& normalized) {
  const auto end = normalized.find_first_of(" )");
  return normalized.substr(1, end - 1);
}

std::string normalized_or_fail(const std::string& file, const GivenAtom& atom) {
  const std::string normalized = normalize_atom(atom.text);
  if (normalized.empty())
    fail_at(file, atom, fmt::format("'{}' is not an atom like \"(at rover-a w3)\"", atom.text));
  if (normalized.rfind("(not ", 0) == 0 || normalized == "(not)")
    fail_at(file, atom,
            fmt::format("'{}': list the true atoms under \"facts\" (and false ones under "
                        "\"false\")",
                        atom.text));
  return normalized;
}

}  // namespace

ObservationReader::ObservationReader(const sas::Task& task, sas::PddlText pddl)
    : task_(task), pddl_(std::move(pddl)) {
  for (std::size_t p = 0; p < task.static_predicates.size(); ++p)
    static_predicate_.emplace(task.static_predicates[p], static_cast<int>(p));
  static_predicate_names_ = task.static_predicates;
  auto static_predicate_index = [&](const std::string& atom) {
    auto it = static_predicate_.find(predicate_of(atom));
    return it == static_predicate_.end() ? -1 : it->second;
  };
  default_value_.assign(task.num_variables(), -1);
  static_var_predicate_.assign(task.num_variables(), -1);
  for (int var = 0; var < task.num_variables(); ++var) {
    const auto& values = task.variables[var].values;
    for (int value = 0; value < static_cast<int>(values.size()); ++value) {
      const std::string& name = values[value];
      if (name.rfind("Atom ", 0) == 0) {
        const std::string atom = normalize_atom(sas::value_name_to_pddl(name));
        values_.emplace(atom, sas::Fact{var, value});
        // A static atom made a variable (T' with static events): the static rule applies.
        if (values.size() == 2) static_var_predicate_[var] = static_predicate_index(atom);
      } else if (default_value_[var] < 0) {
        default_value_[var] = value;  // "<none of those>" or "NegatedAtom ..."
      }
    }
  }
  for (std::size_t i = 0; i < task.static_atoms.size(); ++i) {
    const std::string atom = normalize_atom(task.static_atoms[i]);
    if (!values_.count(atom))
      static_atoms_.emplace(atom, StaticAtom{static_cast<int>(i), static_predicate_index(atom)});
  }
  for (std::size_t i = 0; i < task.static_false_atoms.size(); ++i)
    static_false_.emplace(normalize_atom(task.static_false_atoms[i]), static_cast<int>(i));
  for (std::size_t i = 0; i < task.irrelevant_atoms.size(); ++i)
    irrelevant_.emplace(normalize_atom(task.irrelevant_atoms[i]), static_cast<int>(i));
}

ObservationReader::~ObservationReader() = default;

const Vocabulary* ObservationReader::vocabulary() const {
  if (!vocabulary_ && pddl_.present()) vocabulary_ = std::make_unique<Vocabulary>(pddl_);
  return vocabulary_.get();
}

Observation ObservationReader::read(const ObservedAtoms& atoms, const std::string& file) const {
  const sas::Task& task = task_;
  Observation out;
  out.state.assign(task.num_variables(), -1);
  std::vector<int> given_by(task.num_variables(), -1);
  std::vector<char> listed(static_predicate_names_.size(), 0);
  std::unordered_set<int> static_seen;
  std::unordered_set<std::string> seen_false;

  // An atom none of the task's tables has: a misspelling, or an event the task cannot
  // express. Only the PDDL's names can tell.
  auto unknown = [&](const GivenAtom& atom, const std::string& normalized) {
    const Vocabulary* names = vocabulary();
    if (names == nullptr)
      fail_at(file, atom,
              fmt::format("unknown atom '{}': no variable of the task has it (the task was read "
                          "from a .sas file, so mars cannot tell a misspelling from an atom the "
                          "translator never reached)",
                          normalized));
    const std::string why = names->why_unknown(normalized);
    if (!why.empty()) fail_at(file, atom, fmt::format("unknown atom '{}': {}", normalized, why));
  };

  for (const GivenAtom& atom : atoms.false_atoms) {
    const std::string normalized = normalized_or_fail(file, atom);
    if (!values_.count(normalized) && !static_atoms_.count(normalized) &&
        !static_false_.count(normalized) && !irrelevant_.count(normalized) &&
        !static_predicate_.count(predicate_of(normalized)))
      unknown(atom, normalized);  // known names but never reached: false anyway
    seen_false.insert(normalized);
  }
  std::vector<const GivenAtom*> given_false_of(task.num_variables(), nullptr);
  for (const GivenAtom& atom : atoms.false_atoms) {
    auto it = values_.find(normalize_atom(atom.text));
    if (it != values_.end()) given_false_of[it->second.var] = &atom;
  }

  std::unordered_set<std::string> seen_true;
  for (const GivenAtom& atom : atoms.true_atoms) {
    const std::string normalized = normalized_or_fail(file, atom);
    if (seen_false.count(normalized))
      fail_at(file, atom, fmt::format("'{}' is listed both true and false", normalized));
    if (!seen_true.insert(normalized).second) continue;
    const std::string predicate = predicate_of(normalized);
    auto sp = static_predicate_.find(predicate);
    if (sp != static_predicate_.end()) listed[sp->second] = 1;
    if (auto v = values_.find(normalized); v != values_.end()) {
      const sas::Fact fact = v->second;
      if (given_by[fact.var] >= 0 && out.state[fact.var] != fact.value)
        fail_at(file, atom,
                fmt::format("two values for one variable ({}): '{}' and '{}' exclude each other",
                            task.variables[fact.var].name,
                            normalize_atom(atoms.true_atoms[given_by[fact.var]].text), normalized));
      out.state[fact.var] = fact.value;
      given_by[fact.var] = static_cast<int>(&atom - atoms.true_atoms.data());
      out.true_atoms.push_back(normalized);
    } else if (auto s = static_atoms_.find(normalized); s != static_atoms_.end()) {
      static_seen.insert(s->second.index);
    } else if (auto f = static_false_.find(normalized); f != static_false_.end()) {
      out.broken_static_false.push_back(f->second);
      out.new_static.push_back(normalized);
      out.true_atoms.push_back(normalized);
    } else if (irrelevant_.count(normalized)) {
      out.ignored.push_back(normalized);
      out.true_atoms.push_back(normalized);
    } else if (sp != static_predicate_.end()) {
      out.new_static.push_back(normalized);
      out.true_atoms.push_back(normalized);
    } else {
      unknown(atom, normalized);
      out.inexpressible.push_back(
          fmt::format("{} holds, and no variable of the task has it (the translator never "
                      "reached it from the problem's initial state)",
                      normalized));
      out.true_atoms.push_back(normalized);
    }
  }

  // Static atoms the task compiled away: held as in the problem unless the observation
  // listed atoms of their predicate (then only those) or named them false.
  for (std::size_t i = 0; i < task.static_atoms.size(); ++i) {
    const std::string atom = normalize_atom(task.static_atoms[i]);
    auto it = static_atoms_.find(atom);
    if (it == static_atoms_.end()) continue;  // held by a variable
    const StaticAtom& sa = it->second;
    const bool held = static_seen.count(sa.index) > 0 ||
                      (sa.predicate >= 0 && !listed[sa.predicate] && !seen_false.count(atom));
    if (held) {
      out.true_atoms.push_back(atom);
    } else {
      out.broken_static_true.push_back(sa.index);
      out.false_static.push_back(atom);
    }
  }

  for (int var = 0; var < task.num_variables(); ++var) {
    const int predicate = static_var_predicate_[var];
    if (predicate >= 0 && out.state[var] < 0) {
      // A static atom kept as a variable (T' with static events): the same rule.
      const std::string atom =
          normalize_atom(sas::value_name_to_pddl(task.variables[var].values[0]));
      const bool held = !listed[predicate] && !seen_false.count(atom);
      out.state[var] = held ? 0 : 1;
      if (held)
        out.true_atoms.push_back(atom);
      else
        out.false_static.push_back(atom);
      continue;
    }
    if (out.state[var] >= 0) continue;
    out.state[var] = default_value_[var];
    if (out.state[var] >= 0) continue;
    std::string options;
    for (const std::string& v : task.variables[var].values)
      options += (options.empty() ? "" : ", ") + sas::value_name_to_pddl(v);
    const GivenAtom* named_false = given_false_of[var];
    out.inexpressible.push_back(fmt::format(
        "none of {} holds{}: the task always has one of them (variable {})", options,
        named_false ? fmt::format(" ('{}' is listed false)", normalize_atom(named_false->text))
                    : "",
        task.variables[var].name));
  }

  std::vector<char> has_atoms(static_predicate_names_.size(), 0);
  for (const auto& [atom, sa] : static_atoms_)
    if (sa.predicate >= 0) has_atoms[sa.predicate] = 1;
  for (int p : static_var_predicate_)
    if (p >= 0) has_atoms[p] = 1;
  for (std::size_t p = 0; p < static_predicate_names_.size(); ++p)
    if (has_atoms[p] && !listed[p]) out.assumed_predicates.push_back(static_predicate_names_[p]);
  return out;
}

Observation observation_of_state(std::vector<int> state) {
  Observation out;
  out.state = std::move(state);
  return out;
}

std::vector<char> disabled_operators(const sas::Task& task, const Observation& observation) {
  std::vector<char> broken_true(task.static_atoms.size(), 0);
  std::vector<char> broken_false(task.static_false_atoms.size(), 0);
  for (int i : observation.broken_static_true) broken_true[i] = 1;
  for (int i : observation.broken_static_false) broken_false[i] = 1;
  std::vector<char> disabled(task.num_operators(), 0);
  for (int op = 0; op < task.num_operators(); ++op) {
    for (int i : task.operators[op].static_true) disabled[op] |= broken_true[i];
    for (int i : task.operators[op].static_false) disabled[op] |= broken_false[i];
  }
  return disabled;
}

}  // namespace mars::reactive
