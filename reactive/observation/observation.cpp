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

ObservationReader::ObservationReader(const sas::Task& task, sas::PddlText pddl,
                                     std::shared_ptr<const AtomIndex> index)
    : own_(std::make_shared<TaskSource>(
          std::shared_ptr<const sas::Task>(std::shared_ptr<const void>(), &task))),
      task_(own_->view()),
      pddl_(std::move(pddl)),
      index_(index ? std::move(index) : build_atom_index(task)) {}

ObservationReader::ObservationReader(const TaskView& task, sas::PddlText pddl,
                                     std::shared_ptr<const AtomIndex> index)
    : task_(task), pddl_(std::move(pddl)), index_(std::move(index)) {
  if (!index_) throw InternalError("ObservationReader: a task view comes with its atom index");
}

ObservationReader::~ObservationReader() = default;

const Vocabulary* ObservationReader::vocabulary() const {
  if (!vocabulary_ && pddl_.present()) vocabulary_ = std::make_unique<Vocabulary>(pddl_);
  return vocabulary_.get();
}

Observation ObservationReader::read(const ObservedAtoms& atoms, const std::string& file) const {
  const TaskView& task = task_;
  Observation out;
  out.state.assign(task.num_variables(), -1);
  std::vector<int> given_by(task.num_variables(), -1);
  const AtomIndex& index = *index_;
  using Kind = AtomIndex::Kind;
  std::vector<char> listed(static_cast<std::size_t>(task.num_static_predicates()), 0);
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
    if (!index.find(Kind::Value, normalized) && !index.find(Kind::StaticAtom, normalized) &&
        !index.find(Kind::StaticFalse, normalized) && !index.find(Kind::Irrelevant, normalized) &&
        !index.find(Kind::StaticPredicate, predicate_of_atom(normalized)))
      unknown(atom, normalized);  // known names but never reached: false anyway
    seen_false.insert(normalized);
  }
  std::vector<const GivenAtom*> given_false_of(task.num_variables(), nullptr);
  for (const GivenAtom& atom : atoms.false_atoms) {
    if (const auto* value = index.find(Kind::Value, normalize_atom(atom.text)))
      given_false_of[value->a] = &atom;
  }

  std::unordered_set<std::string> seen_true;
  for (const GivenAtom& atom : atoms.true_atoms) {
    const std::string normalized = normalized_or_fail(file, atom);
    if (seen_false.count(normalized))
      fail_at(file, atom, fmt::format("'{}' is listed both true and false", normalized));
    if (!seen_true.insert(normalized).second) continue;
    const auto* sp = index.find(Kind::StaticPredicate, predicate_of_atom(normalized));
    if (sp != nullptr) listed[sp->a] = 1;
    if (const auto* v = index.find(Kind::Value, normalized)) {
      const sas::Fact fact{v->a, v->b};
      if (given_by[fact.var] >= 0 && out.state[fact.var] != fact.value)
        fail_at(file, atom,
                fmt::format("two values for one variable ({}): '{}' and '{}' exclude each other",
                            task.variable_name(fact.var),
                            normalize_atom(atoms.true_atoms[given_by[fact.var]].text), normalized));
      out.state[fact.var] = fact.value;
      given_by[fact.var] = static_cast<int>(&atom - atoms.true_atoms.data());
      out.true_atoms.push_back(normalized);
    } else if (const auto* s = index.find(Kind::StaticAtom, normalized)) {
      static_seen.insert(s->a);
    } else if (const auto* f = index.find(Kind::StaticFalse, normalized)) {
      out.broken_static_false.push_back(f->a);
      out.new_static.push_back(normalized);
      out.true_atoms.push_back(normalized);
    } else if (index.find(Kind::Irrelevant, normalized)) {
      out.ignored.push_back(normalized);
      out.true_atoms.push_back(normalized);
    } else if (sp != nullptr) {
      out.new_static.push_back(normalized);
      out.true_atoms.push_back(normalized);
    } else {
      unknown(atom, normalized);
      out.unknown_atoms.push_back(normalized);
      out.inexpressible.push_back(
          fmt::format("{} holds, and no variable of the task has it (the translator never "
                      "reached it from the problem's initial state)",
                      normalized));
      out.true_atoms.push_back(normalized);
    }
  }

  // Static atoms the task compiled away: held as in the problem unless the observation
  // listed atoms of their predicate (then only those) or named them false.
  for (int i = 0; i < task.num_static_atoms(); ++i) {
    const int first = index.static_atom_index[i];  // the table's entry for its text
    if (first < 0) continue;                       // held by a variable
    const std::string atom(index.strings[index.static_atom_text[i]]);
    const int predicate = index.static_atom_predicate[i];
    const bool held = static_seen.count(first) > 0 ||
                      (predicate >= 0 && !listed[predicate] && !seen_false.count(atom));
    if (held) {
      out.true_atoms.push_back(atom);
    } else {
      out.broken_static_true.push_back(first);
      out.false_static.push_back(atom);
    }
  }

  for (int var = 0; var < task.num_variables(); ++var) {
    const int predicate = index.static_var_predicate[var];
    if (predicate >= 0 && out.state[var] < 0) {
      // A static atom kept as a variable (T' with static events): the same rule.
      const std::string atom(index.strings[index.static_var_atom[var]]);
      const bool held = !listed[predicate] && !seen_false.count(atom);
      out.state[var] = held ? 0 : 1;
      if (held)
        out.true_atoms.push_back(atom);
      else
        out.false_static.push_back(atom);
      continue;
    }
    if (out.state[var] >= 0) continue;
    out.state[var] = index.default_value[var];
    if (out.state[var] >= 0) continue;
    std::string options;
    for (int v = 0; v < task.domain_size(var); ++v)
      options += (options.empty() ? "" : ", ") + value_atom(task, var, v);
    const GivenAtom* named_false = given_false_of[var];
    out.inexpressible.push_back(fmt::format(
        "none of {} holds{}: the task always has one of them (variable {})", options,
        named_false ? fmt::format(" ('{}' is listed false)", normalize_atom(named_false->text))
                    : "",
        task.variable_name(var)));
  }

  for (int p = 0; p < task.num_static_predicates(); ++p)
    if (index.predicate_has_atoms[p] && !listed[p])
      out.assumed_predicates.emplace_back(task.static_predicate(p));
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

std::vector<char> disabled_operators(const TaskView& task, const Observation& observation) {
  std::vector<char> disabled(static_cast<std::size_t>(task.num_operators()), 0);
  // Nothing broken (the usual observation): no operator is read.
  if (observation.broken_static_true.empty() && observation.broken_static_false.empty())
    return disabled;
  std::vector<char> broken_true(static_cast<std::size_t>(task.num_static_atoms()), 0);
  std::vector<char> broken_false(static_cast<std::size_t>(task.num_static_false_atoms()), 0);
  for (int i : observation.broken_static_true) broken_true[i] = 1;
  for (int i : observation.broken_static_false) broken_false[i] = 1;
  for (int op = 0; op < task.num_operators(); ++op) {
    for (int i : task.static_true(op)) disabled[op] |= broken_true[i];
    for (int i : task.static_false(op)) disabled[op] |= broken_false[i];
  }
  return disabled;
}

}  // namespace mars::reactive
