#include <fmt/format.h>

#include <utility>

#include "core/error.h"
#include "validate/compiled.h"

namespace mars::validate {
namespace {

using CondKind = pddl::Condition::Kind;
using EffKind = pddl::Effect::Kind;

[[noreturn]] void fail(const std::string& file, const pddl::Location& at,
                       const std::string& message) {
  SourceLocation where{file, at.line, at.column};
  throw InputError(where, message, render_diagnostic(where, message));
}

class Compiler {
 public:
  Compiler(World& world, const std::string& file) : world_(world), file_(file) {}

  std::vector<CVariable> open_scope(const std::vector<pddl::TypedName>& names) {
    std::vector<CVariable> vars;
    for (const auto& n : names) {
      for (const auto& type : n.types)
        if (!world_.is_known_type(type))
          fail(file_, n.location, fmt::format("type '{}' of {} is not declared", type, n.name));
      CVariable v;
      v.slot = next_slot_++;
      v.name = n.name;
      v.types = n.types;
      v.objects = &world_.objects_of(n.types);
      scope_.emplace_back(n.name, v.slot);
      vars.push_back(std::move(v));
    }
    return vars;
  }
  void close_scope(std::size_t count) { scope_.resize(scope_.size() - count); }
  int num_slots() const { return next_slot_; }

  CTerm term(const pddl::Term& t) {
    CTerm out;
    out.name = t.name;
    if (t.kind == pddl::Term::Kind::Variable) {
      for (auto it = scope_.rbegin(); it != scope_.rend(); ++it)
        if (it->first == t.name) {
          out.slot = it->second;
          return out;
        }
      fail(file_, t.location, fmt::format("variable {} is not declared here", t.name));
    }
    out.object = world_.object_id(t.name);
    if (out.object < 0)
      fail(file_, t.location,
           fmt::format("'{}' is neither a constant of the domain nor an object of the problem",
                       t.name));
    return out;
  }

  CAtom atom(const pddl::Atom& a, bool function) {
    CAtom out;
    out.symbol = function ? world_.function_id(a.predicate) : world_.predicate_id(a.predicate);
    for (const auto& t : a.args) out.args.push_back(term(t));
    return out;
  }

  CCondition condition(const pddl::Condition& c) {
    CCondition out;
    out.kind = c.kind;
    switch (c.kind) {
      case CondKind::Atom:
      case CondKind::Equals:
        if (c.atom.predicate == "=") out.kind = CondKind::Equals;
        if (out.kind == CondKind::Equals && c.atom.args.size() != 2)
          fail(file_, c.location, "an equality (= a b) takes exactly two arguments");
        out.atom = atom(c.atom, false);
        break;
      case CondKind::Exists:
      case CondKind::Forall: {
        out.variables = open_scope(c.variables);
        for (const auto& child : c.children) out.children.push_back(condition(child));
        close_scope(c.variables.size());
        break;
      }
      default:
        for (const auto& child : c.children) out.children.push_back(condition(child));
    }
    const std::size_t arity = out.children.size();
    if ((c.kind == CondKind::Not || c.kind == CondKind::Exists || c.kind == CondKind::Forall) &&
        arity != 1)
      fail(file_, c.location, "a not/exists/forall condition takes exactly one condition");
    if (c.kind == CondKind::Imply && arity != 2)
      fail(file_, c.location, "an imply condition takes exactly two conditions");
    return out;
  }

  CEffect effect(const pddl::Effect& e) {
    CEffect out;
    out.kind = e.kind;
    switch (e.kind) {
      case EffKind::Add:
      case EffKind::Delete:
        out.atom = atom(e.atom, false);
        break;
      case EffKind::Forall:
        out.variables = open_scope(e.variables);
        for (const auto& child : e.children) out.children.push_back(effect(child));
        close_scope(e.variables.size());
        break;
      case EffKind::When:
        if (e.condition.size() != 1 || e.children.size() != 1)
          fail(file_, e.location, "a when effect takes one condition and one effect");
        out.condition.push_back(condition(e.condition.front()));
        out.children.push_back(effect(e.children.front()));
        break;
      case EffKind::Increase:
        if (e.target.predicate != "total-cost" || !e.target.args.empty()) {
          SourceLocation where{file_, e.location.line, e.location.column};
          throw UnsupportedError(render_diagnostic(
              where, fmt::format("numeric fluent '{}': the validator evaluates only "
                                 "(increase (total-cost) ...)",
                                 e.target.predicate)));
        }
        out.amount_is_function = e.amount.kind == pddl::NumericExpr::Kind::Function;
        out.amount = e.amount.number;
        if (out.amount_is_function) out.amount_function = atom(e.amount.function, true);
        break;
      case EffKind::And:
        for (const auto& child : e.children) out.children.push_back(effect(child));
        break;
    }
    return out;
  }

  CNumeric numeric(const pddl::NumericExpr& e) {
    CNumeric out;
    out.kind = e.kind;
    out.number = e.number;
    out.op = e.op;
    if (e.kind == pddl::NumericExpr::Kind::Function) out.function = atom(e.function, true);
    for (const auto& operand : e.operands) out.operands.push_back(numeric(operand));
    return out;
  }

 private:
  World& world_;
  const std::string& file_;
  std::vector<std::pair<std::string, int>> scope_;
  int next_slot_ = 0;
};

}  // namespace

CAction compile_action(World& world, const pddl::Action& action, const std::string& file) {
  Compiler compiler(world, file);
  CAction out;
  out.name = action.name;
  out.parameters = compiler.open_scope(pddl::all_parameters(action));
  if (action.precondition) out.precondition = compiler.condition(*action.precondition);
  if (action.effect) out.effect = compiler.effect(*action.effect);
  out.num_slots = compiler.num_slots();
  return out;
}

CDurative compile_durative_action(World& world, const pddl::DurativeAction& action,
                                  const std::string& file) {
  Compiler compiler(world, file);
  CDurative out;
  out.name = action.name;
  out.parameters = compiler.open_scope(pddl::all_parameters(action));
  out.duration = compiler.numeric(action.duration);
  out.at_start = compiler.condition(action.at_start);
  out.over_all = compiler.condition(action.over_all);
  out.at_end = compiler.condition(action.at_end);
  out.start_effect = compiler.effect(action.start_effect);
  out.end_effect = compiler.effect(action.end_effect);
  out.num_slots = compiler.num_slots();
  return out;
}

CCondition compile_goal(World& world, const pddl::Condition& goal, const std::string& file,
                        int& num_slots) {
  Compiler compiler(world, file);
  CCondition out = compiler.condition(goal);
  num_slots = compiler.num_slots();
  return out;
}

}  // namespace mars::validate
