#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <set>

#include "core/error.h"
#include "parser/types.h"
#include "sas/lifted.h"

namespace mars::sas::lifted {
namespace {

class Normalizer {
 public:
  Normalizer(const pddl::Domain& domain, const pddl::Problem& problem,
             const TranslateOptions& options, bool temporal)
      : domain_(domain),
        problem_(problem),
        options_(options),
        temporal_(temporal),
        types_(domain, &problem) {}

  Task run() {
    task_.predicate_names.push_back("=");
    task_.predicate_arity.push_back(2);
    task_.is_type_predicate.push_back(0);
    task_.is_fluent.push_back(0);
    task_.is_kept_static.push_back(0);
    task_.type_objects.emplace_back();
    for (const std::string& obj : types_.all_objects()) object_id(obj);
    for (const pddl::PredicateDecl& decl : domain_.predicates)
      add_predicate(decl.name, static_cast<int>(decl.parameters.size()));

    for (std::size_t a = 0; a < domain_.actions.size(); ++a) normalize_action(a);
    if (temporal_) {
      task_.domain_file = domain_.file;
      for (std::size_t a = 0; a < domain_.durative_actions.size(); ++a) normalize_durative(a);
    }
    for (const ActionBranch& branch : task_.actions)
      for (const Effect& effect : branch.effects) task_.is_fluent[effect.literal.atom.pred] = 1;
    for (const std::string& name : options_.keep_static_predicates) {
      auto it = task_.predicate_index.find(name);
      if (it == task_.predicate_index.end())
        throw UsageError(fmt::format("--keep-static: the domain has no predicate '{}'", name));
      task_.is_fluent[it->second] = 1;
      task_.is_kept_static[it->second] = 1;
    }

    for (const pddl::Atom& atom : problem_.init) task_.init.push_back(ground_atom(atom));
    for (std::size_t p = 0; p < task_.type_objects.size(); ++p)
      if (task_.is_type_predicate[p])
        for (int obj : task_.type_objects[p])
          task_.init.push_back(Atom{static_cast<int>(p), {Term{obj, false}}});
    for (const pddl::FunctionValue& fv : problem_.init_values)
      task_.function_values[function_key(fv.function.predicate, ground_atom_args(fv.function))] =
          fv.value;
    if (problem_.goal) {
      Scope scope;
      task_.goal = nnf(*problem_.goal, false, scope, task_.goal_var_type);
    }
    task_.use_metric = problem_.metric.has_value() && problem_.metric->minimize &&
                       problem_.metric->expression.kind == pddl::NumericExpr::Kind::Function &&
                       problem_.metric->expression.function.predicate == "total-cost";
    return std::move(task_);
  }

 private:
  using Scope = std::vector<std::pair<std::string, int>>;  // innermost last

  int add_predicate(const std::string& name, int arity) {
    auto it = task_.predicate_index.find(name);
    if (it != task_.predicate_index.end()) return it->second;
    const int id = static_cast<int>(task_.predicate_names.size());
    task_.predicate_names.push_back(name);
    task_.predicate_arity.push_back(arity);
    task_.is_type_predicate.push_back(0);
    task_.is_fluent.push_back(0);
    task_.is_kept_static.push_back(0);
    task_.type_objects.emplace_back();
    task_.predicate_index.emplace(name, id);
    return id;
  }

  int object_id(const std::string& name) {
    auto it = task_.object_index.find(name);
    if (it != task_.object_index.end()) return it->second;
    const int id = static_cast<int>(task_.object_names.size());
    task_.object_names.push_back(name);
    task_.object_index.emplace(name, id);
    return id;
  }

  int known_object(const std::string& name, const pddl::Location& loc, const std::string& file) {
    auto it = task_.object_index.find(name);
    if (it == task_.object_index.end()) {
      SourceLocation where{file, loc.line, loc.column};
      std::string msg = fmt::format("unknown object '{}'", name);
      throw InputError(where, msg, render_diagnostic(where, msg));
    }
    return it->second;
  }

  // A static predicate holding exactly the objects of the given types.
  int type_predicate(const std::vector<std::string>& types) {
    std::vector<std::string> sorted = types;
    std::sort(sorted.begin(), sorted.end());
    std::string name = "type:";
    for (const std::string& t : sorted) name += t + "|";
    auto it = task_.predicate_index.find(name);
    if (it != task_.predicate_index.end()) return it->second;
    const int id = add_predicate(name, 1);
    task_.is_type_predicate[id] = 1;
    for (const std::string& obj : types_.objects_of_any(types))
      task_.type_objects[id].push_back(object_id(obj));
    return id;
  }

  int new_var(std::vector<int>& var_type, const pddl::TypedName& typed) {
    var_type.push_back(
        type_predicate(typed.types.empty() ? std::vector<std::string>{"object"} : typed.types));
    return static_cast<int>(var_type.size()) - 1;
  }

  Term term(const pddl::Term& t, const Scope& scope, const std::string& file) {
    if (t.kind == pddl::Term::Kind::Variable) {
      for (auto it = scope.rbegin(); it != scope.rend(); ++it)
        if (it->first == t.name) return Term{it->second, true};
      SourceLocation where{file, t.location.line, t.location.column};
      std::string msg = fmt::format("unbound variable '{}'", t.name);
      throw InputError(where, msg, render_diagnostic(where, msg));
    }
    return Term{known_object(t.name, t.location, file), false};
  }

  Atom atom(const pddl::Atom& a, const Scope& scope) {
    Atom out;
    if (a.predicate == "=") {
      out.pred = kEquality;
    } else {
      auto it = task_.predicate_index.find(a.predicate);
      if (it == task_.predicate_index.end()) {
        SourceLocation where{domain_.file, a.location.line, a.location.column};
        std::string msg = fmt::format("undeclared predicate '{}'", a.predicate);
        throw InputError(where, msg, render_diagnostic(where, msg));
      }
      out.pred = it->second;
    }
    for (const pddl::Term& t : a.args) out.args.push_back(term(t, scope, domain_.file));
    return out;
  }

  std::vector<int> ground_atom_args(const pddl::Atom& a) {
    std::vector<int> args;
    for (const pddl::Term& t : a.args)
      args.push_back(known_object(t.name, t.location, problem_.file));
    return args;
  }

  Atom ground_atom(const pddl::Atom& a) {
    Atom out;
    auto it = task_.predicate_index.find(a.predicate);
    out.pred = it == task_.predicate_index.end()
                   ? add_predicate(a.predicate, static_cast<int>(a.args.size()))
                   : it->second;
    for (int obj : ground_atom_args(a)) out.args.push_back(Term{obj, false});
    return out;
  }

 public:
  std::string function_key(const std::string& name, const std::vector<int>& args) const {
    std::string key = "(" + name;
    for (int a : args) key += " " + task_.object_names[a];
    return key + ")";
  }

 private:
  // AST condition -> NNF formula; quantified variables get fresh indices in `var_type`.
  Formula nnf(const pddl::Condition& c, bool negate, Scope& scope, std::vector<int>& var_type) {
    using K = pddl::Condition::Kind;
    Formula f;
    switch (c.kind) {
      case K::And:
      case K::Or: {
        const bool is_and = (c.kind == K::And) != negate;
        f.kind = is_and ? Formula::Kind::And : Formula::Kind::Or;
        for (const pddl::Condition& child : c.children)
          f.children.push_back(nnf(child, negate, scope, var_type));
        return f;
      }
      case K::Not:
        return nnf(c.children.at(0), !negate, scope, var_type);
      case K::Imply: {
        // a -> b  ==  (or (not a) b);  not (a -> b)  ==  (and a (not b))
        f.kind = negate ? Formula::Kind::And : Formula::Kind::Or;
        f.children.push_back(nnf(c.children.at(0), !negate, scope, var_type));
        f.children.push_back(nnf(c.children.at(1), negate, scope, var_type));
        return f;
      }
      case K::Exists:
      case K::Forall: {
        const bool is_forall = (c.kind == K::Forall) != negate;
        f.kind = is_forall ? Formula::Kind::Forall : Formula::Kind::Exists;
        const std::size_t mark = scope.size();
        for (const pddl::TypedName& v : c.variables) {
          const int id = new_var(var_type, v);
          f.vars.push_back(id);
          scope.emplace_back(v.name, id);
        }
        f.children.push_back(nnf(c.children.at(0), negate, scope, var_type));
        scope.resize(mark);
        return f;
      }
      case K::Atom:
      case K::Equals:
        f.kind = Formula::Kind::Lit;
        f.lit.atom = atom(c.atom, scope);
        f.lit.negated = negate;
        return f;
    }
    return f;
  }

  // Splits a formula into conjunctive alternatives (disjunctions multiplied out,
  // existentials to extra variables, universals kept whole).
  static std::vector<Conjunction> branches(const Formula& f) {
    using K = Formula::Kind;
    switch (f.kind) {
      case K::Lit: {
        Conjunction c;
        c.literals.push_back(f.lit);
        return {c};
      }
      case K::Forall: {
        Conjunction c;
        c.universals.push_back(f);
        return {c};
      }
      case K::Exists: {
        std::vector<Conjunction> out = branches(f.children.at(0));
        for (Conjunction& c : out)
          c.extra_vars.insert(c.extra_vars.begin(), f.vars.begin(), f.vars.end());
        return out;
      }
      case K::Or: {
        std::vector<Conjunction> out;
        for (const Formula& child : f.children) {
          std::vector<Conjunction> sub = branches(child);
          out.insert(out.end(), sub.begin(), sub.end());
        }
        return out;
      }
      case K::And: {
        std::vector<Conjunction> out(1);
        for (const Formula& child : f.children) {
          std::vector<Conjunction> sub = branches(child);
          std::vector<Conjunction> next;
          next.reserve(out.size() * sub.size());
          for (const Conjunction& a : out)
            for (const Conjunction& b : sub) {
              Conjunction c = a;
              c.literals.insert(c.literals.end(), b.literals.begin(), b.literals.end());
              c.universals.insert(c.universals.end(), b.universals.begin(), b.universals.end());
              c.extra_vars.insert(c.extra_vars.end(), b.extra_vars.begin(), b.extra_vars.end());
              next.push_back(std::move(c));
            }
          out = std::move(next);
          if (out.size() > 100000)
            throw UnsupportedError("a precondition has more than 100000 disjunctive branches");
        }
        return out;
      }
    }
    return {};
  }

  struct RawEffect {
    std::vector<int> vars;
    std::vector<Formula> conditions;
    Literal literal;
  };

  void collect_effects(const pddl::Effect& e, Scope& scope, std::vector<int>& var_type,
                       std::vector<int>& vars, std::vector<Formula>& conds,
                       std::vector<RawEffect>& out, std::vector<CostTerm>& cost) {
    using K = pddl::Effect::Kind;
    switch (e.kind) {
      case K::And:
        for (const pddl::Effect& child : e.children)
          collect_effects(child, scope, var_type, vars, conds, out, cost);
        return;
      case K::Forall: {
        const std::size_t mark = scope.size(), vmark = vars.size();
        for (const pddl::TypedName& v : e.variables) {
          const int id = new_var(var_type, v);
          vars.push_back(id);
          scope.emplace_back(v.name, id);
        }
        for (const pddl::Effect& child : e.children)
          collect_effects(child, scope, var_type, vars, conds, out, cost);
        scope.resize(mark);
        vars.resize(vmark);
        return;
      }
      case K::When: {
        conds.push_back(nnf(e.condition.at(0), false, scope, var_type));
        for (const pddl::Effect& child : e.children)
          collect_effects(child, scope, var_type, vars, conds, out, cost);
        conds.pop_back();
        return;
      }
      case K::Add:
      case K::Delete: {
        RawEffect raw;
        raw.vars = vars;
        raw.conditions = conds;
        raw.literal.atom = atom(e.atom, scope);
        raw.literal.negated = e.kind == K::Delete;
        out.push_back(std::move(raw));
        return;
      }
      case K::Increase: {
        if (e.target.predicate != "total-cost" || !e.target.args.empty())
          throw UnsupportedError(fmt::format(
              "{}:{}: numeric effects other than (increase (total-cost) ...) are not supported",
              domain_.file, e.location.line));
        if (!conds.empty() || !vars.empty())
          throw UnsupportedError(
              fmt::format("{}:{}: conditional or quantified cost effects are not supported",
                          domain_.file, e.location.line));
        CostTerm term;
        if (e.amount.kind == pddl::NumericExpr::Kind::Number) {
          term.number = e.amount.number;
        } else {
          term.is_function = true;
          term.function = e.amount.function.predicate;
          for (const pddl::Term& t : e.amount.function.args)
            term.args.push_back(this->term(t, scope, domain_.file));
        }
        cost.push_back(std::move(term));
        return;
      }
    }
  }

  // MA-PDDL's `:agent ?a - type` is the action's first parameter, as in the unfactored
  // files' own conversions: "(navigate rover0 w1 w2)" names the agent that acts. Returns how
  // many variables the parameters are.
  template <typename A>
  int parameters(const A& action, std::vector<int>& var_type, Scope& scope) {
    if (action.agent) scope.emplace_back(action.agent->name, new_var(var_type, *action.agent));
    for (const pddl::TypedName& p : action.parameters)
      scope.emplace_back(p.name, new_var(var_type, p));
    return static_cast<int>(var_type.size());
  }

  void normalize_action(std::size_t index) {
    const pddl::Action& action = domain_.actions[index];
    std::vector<int> var_type;
    Scope scope;
    const int num_params = parameters(action, var_type, scope);
    Formula pre;
    if (action.precondition) pre = nnf(*action.precondition, false, scope, var_type);
    std::vector<RawEffect> raw;
    std::vector<CostTerm> cost;
    if (action.effect) {
      std::vector<int> vars;
      std::vector<Formula> conds;
      collect_effects(*action.effect, scope, var_type, vars, conds, raw, cost);
    }
    std::vector<Effect> effects = expand(raw);
    for (Conjunction& c : branches(pre)) {
      ActionBranch b;
      b.name = action.name;
      b.action_index = static_cast<int>(index);
      b.num_external = num_params;
      // Existential variables become parameters (after the PDDL ones); every branch keeps
      // the whole variable table so effect variable indices stay valid.
      b.var_type = var_type;
      b.precondition = std::move(c.literals);
      b.universals = std::move(c.universals);
      for (int v = 0; v < num_params; ++v) b.params.push_back(v);
      b.params.insert(b.params.end(), c.extra_vars.begin(), c.extra_vars.end());
      b.effects = effects;
      b.cost = cost;
      task_.actions.push_back(std::move(b));
    }
  }

  // Effects with their conditions split into conjunctive alternatives.
  static std::vector<Effect> expand(std::vector<RawEffect>& raw) {
    std::vector<Effect> effects;
    for (RawEffect& r : raw) {
      Formula cond;
      cond.kind = Formula::Kind::And;
      cond.children = std::move(r.conditions);
      for (Conjunction& c : branches(cond)) {
        Effect e;
        e.vars = r.vars;
        e.vars.insert(e.vars.end(), c.extra_vars.begin(), c.extra_vars.end());
        c.extra_vars.clear();
        e.condition = std::move(c);
        e.literal = r.literal;
        effects.push_back(std::move(e));
      }
    }
    return effects;
  }

  DurationExpr duration(const pddl::NumericExpr& e, const Scope& scope) {
    DurationExpr out;
    out.kind = e.kind;
    out.number = e.number;
    out.op = e.op;
    out.location = e.location;
    if (e.kind == pddl::NumericExpr::Kind::Function) {
      out.function = e.function.predicate;
      out.location = e.function.location;
      for (const pddl::Term& t : e.function.args) out.args.push_back(term(t, scope, domain_.file));
    }
    for (const pddl::NumericExpr& operand : e.operands)
      out.operands.push_back(duration(operand, scope));
    return out;
  }

  // A durative action as start branches (at start) and end branches (at end, with the
  // over-all condition as the invariant), all over one variable table.
  void normalize_durative(std::size_t index) {
    const pddl::DurativeAction& action = domain_.durative_actions[index];
    std::vector<int> var_type;
    Scope scope;
    const int num_params = parameters(action, var_type, scope);
    const Formula at_start = nnf(action.at_start, false, scope, var_type);
    const Formula over_all = nnf(action.over_all, false, scope, var_type);
    const Formula at_end = nnf(action.at_end, false, scope, var_type);
    std::vector<Effect> effects[2];
    std::vector<CostTerm> cost[2];
    for (int part = 0; part < 2; ++part) {
      std::vector<RawEffect> raw;
      std::vector<int> vars;
      std::vector<Formula> conds;
      collect_effects(part == 0 ? action.start_effect : action.end_effect, scope, var_type, vars,
                      conds, raw, cost[part]);
      effects[part] = expand(raw);
    }
    const int d = static_cast<int>(task_.durative.size());
    DurativeInfo info;
    info.name = action.name;
    info.num_external = num_params;
    info.duration = duration(action.duration, scope);
    auto branch = [&](Snap snap) {
      ActionBranch b;
      b.name = action.name;
      b.action_index = static_cast<int>(index);
      b.num_external = num_params;
      b.var_type = var_type;
      for (int v = 0; v < num_params; ++v) b.params.push_back(v);
      b.snap = snap;
      b.durative = d;
      b.effects = effects[snap == Snap::Start ? 0 : 1];
      b.cost = cost[snap == Snap::Start ? 0 : 1];
      return b;
    };
    for (Conjunction& c : branches(at_start)) {
      ActionBranch b = branch(Snap::Start);
      b.precondition = std::move(c.literals);
      b.universals = std::move(c.universals);
      b.params.insert(b.params.end(), c.extra_vars.begin(), c.extra_vars.end());
      info.start_branches.push_back(static_cast<int>(task_.actions.size()));
      task_.actions.push_back(std::move(b));
    }
    const std::vector<Conjunction> invariants = branches(over_all);
    for (Conjunction& c : branches(at_end)) {
      for (const Conjunction& inv : invariants) {
        ActionBranch b = branch(Snap::End);
        b.precondition = c.literals;
        b.universals = c.universals;
        b.invariant = inv.literals;
        b.invariant_universals = inv.universals;
        b.params.insert(b.params.end(), c.extra_vars.begin(), c.extra_vars.end());
        b.params.insert(b.params.end(), inv.extra_vars.begin(), inv.extra_vars.end());
        info.end_branches.push_back(static_cast<int>(task_.actions.size()));
        task_.actions.push_back(std::move(b));
      }
    }
    task_.durative.push_back(std::move(info));
  }

  const pddl::Domain& domain_;
  const pddl::Problem& problem_;
  const TranslateOptions& options_;
  bool temporal_;
  pddl::TypeTable types_;
  Task task_;
};

}  // namespace

Task normalize(const pddl::Domain& domain, const pddl::Problem& problem,
               const TranslateOptions& options) {
  return Normalizer(domain, problem, options, false).run();
}

Task normalize_temporal(const pddl::Domain& domain, const pddl::Problem& problem,
                        const TranslateOptions& options) {
  return Normalizer(domain, problem, options, true).run();
}

}  // namespace mars::sas::lifted
