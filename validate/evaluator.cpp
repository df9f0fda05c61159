#include "validate/evaluator.h"

#include <fmt/format.h>

namespace mars::validate {
namespace {

using CondKind = pddl::Condition::Kind;
using EffKind = pddl::Effect::Kind;

// Calls `visit` for every assignment of `vars` (objects in id order) until it returns false;
// returns false when stopped early.
template <class Visit>
bool for_each_binding(const std::vector<CVariable>& vars, std::size_t i, Binding& binding,
                      Visit&& visit) {
  if (i == vars.size()) return visit();
  for (int object : *vars[i].objects) {
    binding[vars[i].slot] = object;
    if (!for_each_binding(vars, i + 1, binding, visit)) return false;
  }
  return true;
}

std::string indent(int depth) { return std::string(2 * static_cast<std::size_t>(depth), ' '); }

std::string types_text(const std::vector<std::string>& types) {
  if (types.empty()) return "object";
  if (types.size() == 1) return types.front();
  std::string out = "(either";
  for (const auto& t : types) out += " " + t;
  return out + ")";
}

}  // namespace

std::span<const int> Evaluator::ground(const CAtom& atom, const Binding& binding) {
  scratch_.resize(atom.args.size() + 1);
  scratch_[0] = atom.symbol;
  for (std::size_t i = 0; i < atom.args.size(); ++i)
    scratch_[i + 1] = term_value(atom.args[i], binding);
  return scratch_;
}

bool Evaluator::atom_true(const CAtom& atom, const State& state, const Binding& binding) {
  const int id = world_.find_atom(ground(atom, binding));
  return id >= 0 && id < static_cast<int>(state.size()) && state[id];
}

bool Evaluator::holds(const CCondition& c, const State& state, Binding& binding) {
  switch (c.kind) {
    case CondKind::And:
      for (const auto& child : c.children)
        if (!holds(child, state, binding)) return false;
      return true;
    case CondKind::Or:
      for (const auto& child : c.children)
        if (holds(child, state, binding)) return true;
      return false;
    case CondKind::Not:
      return !holds(c.children[0], state, binding);
    case CondKind::Imply:
      return !holds(c.children[0], state, binding) || holds(c.children[1], state, binding);
    case CondKind::Exists:
      return !for_each_binding(c.variables, 0, binding,
                               [&] { return !holds(c.children[0], state, binding); });
    case CondKind::Forall:
      return for_each_binding(c.variables, 0, binding,
                              [&] { return holds(c.children[0], state, binding); });
    case CondKind::Atom:
      return atom_true(c.atom, state, binding);
    case CondKind::Equals:
      return term_value(c.atom.args[0], binding) == term_value(c.atom.args[1], binding);
  }
  return false;
}

std::string Evaluator::term_text(const CTerm& t, const Binding& binding) const {
  const int value = term_value(t, binding);
  return value >= 0 ? world_.object_name(value) : t.name;
}

std::string Evaluator::bindings_text(const std::vector<CVariable>& vars,
                                     const Binding& binding) const {
  std::string out;
  for (const auto& v : vars) {
    if (!out.empty()) out += ", ";
    out += v.name + " = " + world_.object_name(binding[v.slot]);
  }
  return out;
}

std::string Evaluator::text(const CCondition& c, Binding& binding) {
  auto list = [&](const char* head) {
    std::string out = std::string("(") + head;
    for (const auto& child : c.children) out += " " + text(child, binding);
    return out + ")";
  };
  switch (c.kind) {
    case CondKind::And:
      return list("and");
    case CondKind::Or:
      return list("or");
    case CondKind::Not:
      return list("not");
    case CondKind::Imply:
      return list("imply");
    case CondKind::Exists:
    case CondKind::Forall: {
      // The quantified variables print as variables, whatever the last evaluation left.
      std::vector<int> saved;
      std::string out = c.kind == CondKind::Exists ? "(exists (" : "(forall (";
      for (std::size_t i = 0; i < c.variables.size(); ++i) {
        const auto& v = c.variables[i];
        saved.push_back(binding[v.slot]);
        binding[v.slot] = -1;
        out += (i ? " " : "") + v.name + " - " + types_text(v.types);
      }
      out += ") " + text(c.children[0], binding) + ")";
      for (std::size_t i = 0; i < c.variables.size(); ++i) binding[c.variables[i].slot] = saved[i];
      return out;
    }
    case CondKind::Atom: {
      std::string out = "(" + world_.predicate_name(c.atom.symbol);
      for (const auto& t : c.atom.args) out += " " + term_text(t, binding);
      return out + ")";
    }
    case CondKind::Equals:
      return "(= " + term_text(c.atom.args[0], binding) + " " + term_text(c.atom.args[1], binding) +
             ")";
  }
  return "?";
}

void Evaluator::explain(const CCondition& c, const State& state, Binding& binding, int depth,
                        std::vector<std::string>& out) {
  const std::string pad = indent(depth);
  switch (c.kind) {
    case CondKind::And:
      for (const auto& child : c.children)
        if (!holds(child, state, binding)) explain(child, state, binding, depth, out);
      return;
    case CondKind::Atom: {
      const auto ground_atom = ground(c.atom, binding);
      const std::vector<int> tuple(ground_atom.begin(), ground_atom.end());
      out.push_back(pad + text(c, binding) + " is false" + true_instead(tuple, state));
      return;
    }
    case CondKind::Equals:
      out.push_back(pad + fmt::format("{} is false: {} and {} are different objects",
                                      text(c, binding), term_text(c.atom.args[0], binding),
                                      term_text(c.atom.args[1], binding)));
      return;
    case CondKind::Not: {
      const CCondition& inner = c.children[0];
      if (inner.kind == CondKind::Atom) {
        out.push_back(pad + text(inner, binding) + " is true, but must be false");
      } else if (inner.kind == CondKind::Equals) {
        out.push_back(pad + fmt::format("{} is false: both sides are {}", text(c, binding),
                                        term_text(inner.atom.args[0], binding)));
      } else if (inner.kind == CondKind::Not) {
        explain(inner.children[0], state, binding, depth, out);
      } else if (inner.kind == CondKind::Exists) {
        // Name the witness: the first choice that makes the body true.
        std::string witness;
        for_each_binding(inner.variables, 0, binding, [&] {
          if (!holds(inner.children[0], state, binding)) return true;
          witness = bindings_text(inner.variables, binding);
          return false;
        });
        out.push_back(pad + fmt::format("{} is false: {} holds for {}", text(c, binding),
                                        text(inner, binding), witness));
      } else if (inner.kind == CondKind::Or) {
        for (const auto& alternative : inner.children) {
          if (!holds(alternative, state, binding)) continue;
          out.push_back(pad + fmt::format("{} is false: {} is true", text(c, binding),
                                          text(alternative, binding)));
          break;
        }
      } else {
        out.push_back(
            pad + fmt::format("{} is false: {} is true", text(c, binding), text(inner, binding)));
      }
      return;
    }
    case CondKind::Or: {
      // The alternatives are explained one per line below, so a long (or ...) is not repeated.
      std::string head = text(c, binding);
      if (head.size() > 100) head = "(or ...)";
      out.push_back(pad + fmt::format("{} is false: none of its {} alternatives holds:", head,
                                      c.children.size()));
      for (const auto& child : c.children) explain(child, state, binding, depth + 1, out);
      return;
    }
    case CondKind::Imply: {
      // "A holds, but B does not" says it all when B is an atom or a negated atom.
      const CCondition& then = c.children[1];
      const bool simple = then.kind == CondKind::Atom || then.kind == CondKind::Equals ||
                          (then.kind == CondKind::Not && then.children[0].kind == CondKind::Atom);
      out.push_back(pad + fmt::format("{} holds, but {} does not{}", text(c.children[0], binding),
                                      text(then, binding), simple ? "" : ":"));
      if (!simple) explain(then, state, binding, depth + 1, out);
      return;
    }
    case CondKind::Forall: {
      // Every failing case is counted; the first few are explained, one line each when
      // their reason fits on one ("for ?p = p0: (served p0) is false").
      constexpr int kShown = 5;
      int failing = 0, total = 0;
      std::vector<std::vector<int>> shown;
      for_each_binding(c.variables, 0, binding, [&] {
        ++total;
        if (!holds(c.children[0], state, binding) && failing++ < kShown) {
          shown.emplace_back();
          for (const auto& v : c.variables) shown.back().push_back(binding[v.slot]);
        }
        return true;
      });
      out.push_back(pad + fmt::format("{} is false in {} of {} case{}:", text(c, binding), failing,
                                      total, total == 1 ? "" : "s"));
      for (const auto& values : shown) {
        for (std::size_t i = 0; i < c.variables.size(); ++i)
          binding[c.variables[i].slot] = values[i];
        std::vector<std::string> reasons;
        explain(c.children[0], state, binding, depth + 2, reasons);
        const std::string head =
            indent(depth + 1) + "for " + bindings_text(c.variables, binding) + ":";
        if (reasons.size() == 1) {
          out.push_back(head + " " + reasons.front().substr(indent(depth + 2).size()));
        } else {
          out.push_back(head);
          out.insert(out.end(), reasons.begin(), reasons.end());
        }
      }
      if (failing > kShown)
        out.push_back(indent(depth + 1) + fmt::format("... and {} more", failing - kShown));
      return;
    }
    case CondKind::Exists: {
      long long total = 1;
      std::string names;
      for (const auto& v : c.variables) {
        total *= static_cast<long long>(v.objects->size());
        names += (names.empty() ? "" : ", ") + v.name + " - " + types_text(v.types);
      }
      if (total == 0) {
        std::string empty_type;
        for (const auto& v : c.variables)
          if (v.objects->empty()) empty_type = types_text(v.types);
        out.push_back(pad + fmt::format("{} is false: there is no object of type {}",
                                        text(c, binding), empty_type));
        return;
      }
      if (total > 3) {
        out.push_back(pad + fmt::format("{} is false: none of the {} choices of {} makes it true",
                                        text(c, binding), total, names));
        return;
      }
      out.push_back(pad + fmt::format("{} is false: no choice of {} makes it true:",
                                      text(c, binding), names));
      for_each_binding(c.variables, 0, binding, [&] {
        std::vector<std::string> reasons;
        explain(c.children[0], state, binding, depth + 2, reasons);
        const std::string head =
            indent(depth + 1) + "with " + bindings_text(c.variables, binding) + ":";
        if (reasons.size() == 1) {
          out.push_back(head + " " + reasons.front().substr(indent(depth + 2).size()));
        } else {
          out.push_back(head);
          out.insert(out.end(), reasons.begin(), reasons.end());
        }
        return true;
      });
      return;
    }
  }
}

std::string Evaluator::true_instead(std::span<const int> tuple, const State& state) {
  if (tuple.size() < 3) return {};
  auto key = [](int predicate, int first) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(predicate)) << 32) |
           static_cast<std::uint32_t>(first);
  };
  // Atoms interned since the last call are added, so the index stays complete.
  for (; indexed_atoms_ < world_.num_atoms(); ++indexed_atoms_) {
    const auto atom = world_.atom_tuple(indexed_atoms_);
    if (atom.size() >= 3) by_first_argument_[key(atom[0], atom[1])].push_back(indexed_atoms_);
  }
  auto it = by_first_argument_.find(key(tuple[0], tuple[1]));
  if (it == by_first_argument_.end()) return {};
  constexpr int kShown = 3;
  std::string out;
  int shown = 0, more = 0;
  for (int atom : it->second) {
    if (atom >= static_cast<int>(state.size()) || !state[atom]) continue;
    if (shown < kShown) {
      out += (shown++ ? ", " : "") + world_.atom_text(atom);
    } else {
      ++more;
    }
  }
  if (shown == 0) return {};
  if (more > 0) out += fmt::format(" and {} more", more);
  return " (true: " + out + ")";
}

void Evaluator::collect(const CEffect& e, const State& state, Binding& binding,
                        EffectOutcome& out) {
  switch (e.kind) {
    case EffKind::And:
      for (const auto& child : e.children) collect(child, state, binding, out);
      return;
    case EffKind::Add:
      out.adds.push_back(world_.intern_atom(ground(e.atom, binding)));
      return;
    case EffKind::Delete: {
      const int id = world_.find_atom(ground(e.atom, binding));
      if (id >= 0) out.deletes.push_back(id);
      return;
    }
    case EffKind::Forall:
      for_each_binding(e.variables, 0, binding, [&] {
        for (const auto& child : e.children) collect(child, state, binding, out);
        return true;
      });
      return;
    case EffKind::When:
      if (holds(e.condition[0], state, binding)) collect(e.children[0], state, binding, out);
      return;
    case EffKind::Increase: {
      if (!e.amount_is_function) {
        out.cost += e.amount;
        return;
      }
      const auto tuple = ground(e.amount_function, binding);
      if (auto value = world_.function_value(tuple)) {
        out.cost += *value;
      } else {
        out.cost_errors.push_back(world_.tuple_text(tuple, true) + " has no value in :init");
      }
      return;
    }
  }
}

void Evaluator::atoms_read(const CCondition& c, Binding& binding, std::vector<int>& out) {
  switch (c.kind) {
    case CondKind::Atom:
      out.push_back(world_.intern_atom(ground(c.atom, binding)));
      return;
    case CondKind::Equals:
      return;
    case CondKind::Exists:
    case CondKind::Forall:
      for_each_binding(c.variables, 0, binding, [&] {
        atoms_read(c.children[0], binding, out);
        return true;
      });
      return;
    default:
      for (const auto& child : c.children) atoms_read(child, binding, out);
  }
}

bool Evaluator::walk_effects(const CEffect& e, const State& state, Binding& binding,
                             const std::function<bool(const std::vector<int>&)>& when_read,
                             const std::function<bool(bool add, int atom)>& touch) {
  // One level's parts, nested conjunctions flattened into it (as VAL's effect lists are).
  std::vector<const CEffect*> parts;
  std::vector<const CEffect*> open{&e};
  while (!open.empty()) {
    const CEffect* x = open.back();
    open.pop_back();
    if (x->kind != EffKind::And) {
      parts.push_back(x);
      continue;
    }
    for (auto it = x->children.rbegin(); it != x->children.rend(); ++it) open.push_back(&*it);
  }
  for (EffKind kind : {EffKind::Add, EffKind::Delete, EffKind::When, EffKind::Forall}) {
    for (const CEffect* x : parts) {
      if (x->kind != kind) continue;
      switch (kind) {
        case EffKind::Add:
        case EffKind::Delete:
          if (!touch(kind == EffKind::Add, world_.intern_atom(ground(x->atom, binding))))
            return false;
          break;
        case EffKind::When: {
          if (!holds(x->condition[0], state, binding)) break;
          std::vector<int> read;
          atoms_read(x->condition[0], binding, read);
          if (!when_read(read)) return false;
          if (!walk_effects(x->children[0], state, binding, when_read, touch)) return false;
          break;
        }
        default: {
          bool ok = true;
          for_each_binding(x->variables, 0, binding, [&] {
            for (const auto& child : x->children)
              ok = ok && walk_effects(child, state, binding, when_read, touch);
            return ok;
          });
          if (!ok) return false;
        }
      }
    }
  }
  return true;
}

std::optional<double> Evaluator::value(const CNumeric& e, const Binding& binding,
                                       std::string& undefined) {
  using NK = pddl::NumericExpr::Kind;
  if (e.kind == NK::Number) return e.number;
  if (e.kind == NK::Function) {
    const auto tuple = ground(e.function, binding);
    if (auto v = world_.function_value(tuple)) return *v;
    undefined = world_.tuple_text(tuple, true);
    return std::nullopt;
  }
  std::vector<double> values;
  for (const auto& operand : e.operands) {
    auto v = value(operand, binding, undefined);
    if (!v) return std::nullopt;
    values.push_back(*v);
  }
  double out = values.at(0);
  if (e.op == '-' && values.size() == 1) return -out;
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (e.op == '+') out += values[i];
    if (e.op == '-') out -= values[i];
    if (e.op == '*') out *= values[i];
    if (e.op == '/') out /= values[i];
  }
  return out;
}

std::string Evaluator::text(const CNumeric& e, const Binding& binding) {
  using NK = pddl::NumericExpr::Kind;
  if (e.kind == NK::Number) return fmt::format("{}", e.number);
  if (e.kind == NK::Function) return world_.tuple_text(ground(e.function, binding), true);
  std::string out = std::string("(") + e.op;
  for (const auto& operand : e.operands) out += " " + text(operand, binding);
  return out + ")";
}

}  // namespace mars::validate
