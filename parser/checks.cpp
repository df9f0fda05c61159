#include "parser/checks.h"

#include <fmt/format.h>

#include <set>
#include <unordered_map>
#include <unordered_set>

#include "parser/leniencies.h"
#include "parser/source.h"
#include "parser/types.h"

namespace mars::pddl {

namespace {

std::string type_text(const std::vector<std::string>& types) {
  if (types.size() == 1) return fmt::format("'{}'", types[0]);
  return fmt::format("'(either {})'", fmt::join(types, " "));
}

std::string where(Location l) { return fmt::format("{}:{}", l.line, l.column); }

std::string atom_text(const Atom& atom) {
  std::string out = "(" + atom.predicate;
  for (const Term& t : atom.args) out += " " + t.name;
  return out + ")";
}

struct Scope {
  struct Binding {
    const std::string* name;
    const std::vector<std::string>* types;
  };
  std::vector<Binding> bindings;
  const std::vector<std::string>* find(const std::string& name) const {
    for (auto it = bindings.rbegin(); it != bindings.rend(); ++it)
      if (*it->name == name) return it->types;
    return nullptr;
  }
};

class Checker {
 public:
  Checker(const Domain& domain, const Problem* problem, std::string_view text)
      : domain_(domain),
        problem_(problem),
        source_(problem ? problem->file : domain.file, text),
        types_(domain, problem) {
    // Leniencies are noted in the file being checked only.
    for (const auto& r : domain.requirements) add_requirement(r, problem == nullptr);
    if (problem)
      for (const auto& r : problem->requirements) add_requirement(r, true);
    for (const auto& p : domain.predicates) predicates_.try_emplace(p.name, &p);
    for (const auto& f : domain.functions) functions_.try_emplace(f.name, &f);
  }

  std::vector<std::string> domain_checks();
  std::vector<std::string> problem_checks();
  std::vector<std::string> leniencies() const { return notes_.render(source_); }

 private:
  void add_requirement(const Requirement& requirement, bool in_this_file) {
    const std::string& r = requirement.name;
    requirements_.insert(r);
    if (r == ":negation") {  // in Fast Downward's list of requirements, not in PDDL's
      if (in_this_file)
        notes_.note("negation", requirement.location,
                    "requirement ':negation' is read as ':negative-preconditions', as Fast "
                    "Downward does");
      requirements_.insert(":negative-preconditions");
    }
    // ADL domains of the IPC (miconic-fulladl) negate preconditions under :adl alone;
    // PDDL 1.2 had no :negative-preconditions, so :adl is taken to include it.
    if (r == ":adl") {
      for (const char* implied :
           {":strips", ":typing", ":disjunctive-preconditions", ":negative-preconditions",
            ":equality", ":existential-preconditions", ":universal-preconditions",
            ":conditional-effects"})
        requirements_.insert(implied);
    }
    if (r == ":quantified-preconditions") {
      requirements_.insert(":existential-preconditions");
      requirements_.insert(":universal-preconditions");
    }
  }
  // Lenient like Fast Downward: a construct whose requirement is missing is a warning,
  // once per requirement and file.
  void need(const std::string& requirement, Location at, std::string_view construct) {
    if (requirements_.count(requirement) || !warned_.insert(requirement).second) return;
    warnings_.push_back(source_.locate(
        at, fmt::format("{} used but requirement '{}' not declared", construct, requirement)));
  }
  void warn(Location at, const std::string& message) {
    warnings_.push_back(source_.locate(at, message));
  }
  [[noreturn]] void fail(Location at, const std::string& message) const {
    source_.fail(at, message);
  }

  void check_type_names(const std::vector<std::string>& types, Location at) {
    for (const std::string& t : types)
      if (!types_.has_type(t)) fail(at, fmt::format("undefined type '{}'", t));
    if (types.size() > 1) need(":typing", at, "'either'");
  }
  // A repeated name in a predicate or function declaration only names a slot twice
  // (IPC logistics has `(in ?obj ?obj)`), so it is a warning there; in an action or a
  // quantifier it makes the binding ambiguous and is an error.
  void check_typed_vars(const std::vector<TypedName>& vars, std::string_view what,
                        std::set<std::string>& seen, bool repeat_is_error = true) {
    for (const TypedName& v : vars) {
      check_type_names(v.types, v.location);
      if (v.types != std::vector<std::string>{"object"})
        need(":typing", v.location, "a typed parameter");
      if (seen.insert(v.name).second) continue;
      const std::string message = fmt::format("duplicate parameter '{}' in {}", v.name, what);
      if (repeat_is_error) fail(v.location, message);
      warn(v.location, message);
    }
  }
  void push(Scope& scope, const std::vector<TypedName>& vars) {
    for (const TypedName& v : vars) scope.bindings.push_back({&v.name, &v.types});
  }
  void pop(Scope& scope, size_t n) { scope.bindings.resize(scope.bindings.size() - n); }

  // Fails on an unbound variable or an undefined constant/object. Returns the variable's
  // types, or null for a constant and then sets `object` to its id.
  const std::vector<std::string>* term_types(const Term& term, const Scope& scope,
                                             int* object = nullptr) {
    if (term.kind == Term::Kind::Variable) {
      const auto* types = scope.find(term.name);
      if (!types)
        fail(term.location, fmt::format("unbound variable '{}' (not a parameter and not bound "
                                        "by 'forall' or 'exists')",
                                        term.name));
      return types;
    }
    const int id = types_.object_id(term.name);
    if (id < 0)
      fail(term.location, problem_ ? fmt::format("undefined object '{}' (neither an object of "
                                                 "the problem nor a constant of the domain)",
                                                 term.name)
                                   : fmt::format("undefined constant '{}'", term.name));
    if (object) *object = id;
    return nullptr;
  }
  // Type ids of a declaration's parameter, looked up once per declaration (large problems
  // check the same few predicates tens of thousands of times).
  const std::vector<int>& param_type_ids(const TypedName& param) {
    auto [it, fresh] = param_ids_.try_emplace(&param);
    if (fresh)
      for (const std::string& t : param.types) it->second.push_back(types_.type_id(t));
    return it->second;
  }
  bool term_fits(const std::vector<std::string>* arg_types, int object, const TypedName& param) {
    for (int p : param_type_ids(param)) {
      if (p < 0) continue;  // undefined parameter type: reported with the declaration
      if (!arg_types) {
        if (types_.object_id_has_type(object, p)) return true;
      } else {
        for (const std::string& a : *arg_types) {
          const int t = types_.type_id(a);
          if (t >= 0 && types_.is_subtype_id(t, p)) return true;
        }
      }
    }
    return false;
  }
  void check_args(const Atom& atom, const std::vector<TypedName>& params, std::string_view kind,
                  const Scope& scope) {
    if (atom.args.size() != params.size())
      fail(atom.location, fmt::format("wrong number of arguments for {} '{}': expected {}, "
                                      "found {}",
                                      kind, atom.predicate, params.size(), atom.args.size()));
    for (size_t i = 0; i < atom.args.size(); ++i) {
      const Term& term = atom.args[i];
      int object = -1;
      const auto* arg_types = term_types(term, scope, &object);
      if (!term_fits(arg_types, object, params[i])) {
        const std::string is = arg_types ? type_text(*arg_types) : object_types_text(term.name);
        fail(term.location,
             fmt::format("argument {} of {} '{}' has the wrong type: '{}' is of "
                         "type {}, expected {}",
                         i + 1, kind, atom.predicate, term.name, is, type_text(params[i].types)));
      }
    }
  }
  std::string object_types_text(const std::string& object) const {
    std::vector<std::string> types;
    auto collect = [&](const std::vector<TypedName>& list) {
      for (const TypedName& o : list)
        if (o.name == object) types.insert(types.end(), o.types.begin(), o.types.end());
    };
    collect(domain_.constants);
    if (problem_) collect(problem_->objects);
    return types.empty() ? "'object'" : type_text(types);
  }
  void check_atom(const Atom& atom, const Scope& scope) {
    // Init facts come in runs of one predicate: the last one found is tried first.
    if (last_predicate_ && last_predicate_->name == atom.predicate) {
      check_args(atom, last_predicate_->parameters, "predicate", scope);
      return;
    }
    auto it = predicates_.find(atom.predicate);
    if (it == predicates_.end()) {
      // Kovacs-style MA-PDDL concurrency constraints use action names as atoms.
      auto refuse_action = [&](const std::string& name) {
        if (name == atom.predicate)
          source_.unsupported(atom.location,
                              fmt::format("'{}' is an action, not a predicate: conditions on "
                                          "actions (MA-PDDL concurrency constraints) are not "
                                          "supported",
                                          atom.predicate));
      };
      for (const Action& a : domain_.actions) refuse_action(a.name);
      for (const DurativeAction& a : domain_.durative_actions) refuse_action(a.name);
      fail(atom.location, fmt::format("undefined predicate '{}'", atom.predicate));
    }
    last_predicate_ = it->second;
    check_args(atom, it->second->parameters, "predicate", scope);
  }
  void check_function_term(const Atom& f, const Scope& scope) {
    auto it = functions_.find(f.predicate);
    if (it == functions_.end())
      fail(f.location, fmt::format("undefined function '{}'", f.predicate));
    check_args(f, it->second->parameters, "function", scope);
  }
  void check_condition(const Condition& c, Scope& scope) {
    switch (c.kind) {
      case Condition::Kind::And:
        break;
      case Condition::Kind::Or:
        need(":disjunctive-preconditions", c.location, "'or'");
        break;
      case Condition::Kind::Imply:
        need(":disjunctive-preconditions", c.location, "'imply'");
        break;
      case Condition::Kind::Not:
        if (c.children.size() == 1 && c.children[0].kind != Condition::Kind::Equals)
          need(":negative-preconditions", c.location, "'not' in a condition");
        break;
      case Condition::Kind::Exists:
      case Condition::Kind::Forall: {
        const bool exists = c.kind == Condition::Kind::Exists;
        need(exists ? ":existential-preconditions" : ":universal-preconditions", c.location,
             exists ? "'exists'" : "'forall'");
        std::set<std::string> seen;
        check_typed_vars(c.variables, exists ? "'exists'" : "'forall'", seen);
        push(scope, c.variables);
        for (const Condition& child : c.children) check_condition(child, scope);
        pop(scope, c.variables.size());
        return;
      }
      case Condition::Kind::Atom:
        check_atom(c.atom, scope);
        return;
      case Condition::Kind::Equals:
        need(":equality", c.location, "'='");
        for (const Term& t : c.atom.args) term_types(t, scope);
        return;
    }
    for (const Condition& child : c.children) check_condition(child, scope);
  }
  void check_effect(const Effect& e, Scope& scope) {
    switch (e.kind) {
      case Effect::Kind::And:
        for (const Effect& child : e.children) check_effect(child, scope);
        return;
      case Effect::Kind::Add:
      case Effect::Kind::Delete:
        check_atom(e.atom, scope);
        return;
      case Effect::Kind::Forall: {
        need(":conditional-effects", e.location, "'forall' in an effect");
        std::set<std::string> seen;
        check_typed_vars(e.variables, "'forall'", seen);
        push(scope, e.variables);
        for (const Effect& child : e.children) check_effect(child, scope);
        pop(scope, e.variables.size());
        return;
      }
      case Effect::Kind::When:
        need(":conditional-effects", e.location, "'when'");
        for (const Condition& c : e.condition) check_condition(c, scope);
        for (const Effect& child : e.children) check_effect(child, scope);
        return;
      case Effect::Kind::Increase:
        need(":action-costs", e.location, "'increase'");
        check_function_term(e.target, scope);
        if (e.amount.kind == NumericExpr::Kind::Number) {
          if (e.amount.number < 0)
            fail(e.amount.location,
                 fmt::format("negative action cost {} (costs must be >= 0)", e.amount.number));
        } else {
          check_function_term(e.amount.function, scope);
        }
        return;
    }
  }

  // A duration: numbers and function terms, with arithmetic around them.
  void check_duration(const NumericExpr& e, const Scope& scope) {
    if (e.kind == NumericExpr::Kind::Function) check_function_term(e.function, scope);
    if (e.kind == NumericExpr::Kind::Number && e.number < 0)
      fail(e.location, fmt::format("negative duration {} (durations must be >= 0)", e.number));
    for (const NumericExpr& operand : e.operands) check_duration(operand, scope);
  }
  void check_action_name(const std::string& name, Location at,
                         std::unordered_map<std::string, Location>& names) {
    auto [it, fresh] = names.emplace(name, at);
    if (!fresh)
      fail(at,
           fmt::format("duplicate action '{}' (first declared at {})", name, where(it->second)));
  }
  // The agent and the parameters, checked, as the scope of the action's body.
  Scope parameter_scope(const std::optional<TypedName>& agent,
                        const std::vector<TypedName>& parameters, const std::string& what);
  void check_durative_action(const DurativeAction& a);

  void check_types();
  void check_declarations();
  void check_actions();

  const Domain& domain_;
  const Problem* problem_;
  SourceFile source_;
  TypeTable types_;
  std::unordered_map<std::string, const PredicateDecl*> predicates_;
  std::unordered_map<std::string, const FunctionDecl*> functions_;
  std::unordered_map<const TypedName*, std::vector<int>> param_ids_;
  const PredicateDecl* last_predicate_ = nullptr;
  std::set<std::string> requirements_;
  std::set<std::string> warned_;
  std::vector<std::string> warnings_;
  Leniencies notes_;
};

void Checker::check_types() {
  std::unordered_map<std::string, Location> declared;
  for (const TypedName& t : domain_.types) {
    if (t.name == "object" && t.types == std::vector<std::string>{"object"}) continue;
    if (t.name == "object")
      fail(t.location, "type 'object' is built in and cannot have a parent type");
    auto [it, fresh] = declared.emplace(t.name, t.location);
    if (!fresh)  // IPC storage does it; the type table merges the parents, as FD does
      notes_.note("type-twice", t.location,
                  fmt::format("type '{}' declared again (first at {}): it has the parent "
                              "types of both, as Fast Downward reads it",
                              t.name, where(it->second)));
    for (const std::string& parent : t.types)
      if (parent == t.name || types_.is_subtype(parent, t.name))
        fail(t.location, fmt::format("cyclic type hierarchy: '{}' is its own ancestor", t.name));
  }
  if (!domain_.types.empty()) need(":typing", domain_.types.front().location, "':types'");
}

void Checker::check_declarations() {
  std::unordered_map<std::string, Location> constants;
  for (const TypedName& c : domain_.constants) {
    check_type_names(c.types, c.location);
    auto [it, fresh] = constants.emplace(c.name, c.location);
    if (!fresh)
      fail(c.location, fmt::format("duplicate constant '{}' (first declared at {})", c.name,
                                   where(it->second)));
  }
  std::unordered_map<std::string, const PredicateDecl*> predicates;
  for (const PredicateDecl& p : domain_.predicates) {
    auto [it, fresh] = predicates.emplace(p.name, &p);
    // The parser keeps one of two equal declarations (parse_domain.cpp); two different
    // ones are ambiguous.
    if (!fresh)
      fail(p.location, fmt::format("duplicate predicate '{}' with other parameters (first "
                                   "declared at {})",
                                   p.name, where(it->second->location)));
    std::set<std::string> seen;
    check_typed_vars(p.parameters, fmt::format("predicate '{}'", p.name), seen, false);
  }
  std::unordered_map<std::string, Location> functions;
  for (const FunctionDecl& f : domain_.functions) {
    auto [it, fresh] = functions.emplace(f.name, f.location);
    if (!fresh)
      fail(f.location, fmt::format("duplicate function '{}' (first declared at {})", f.name,
                                   where(it->second)));
    if (predicates.count(f.name))
      fail(f.location,
           fmt::format("'{}' is declared both as a predicate and as a function", f.name));
    if (f.name == "total-cost" && !f.parameters.empty())
      fail(f.location, "function 'total-cost' takes no parameters");
    std::set<std::string> seen;
    check_typed_vars(f.parameters, fmt::format("function '{}'", f.name), seen, false);
  }
}

Scope Checker::parameter_scope(const std::optional<TypedName>& agent,
                               const std::vector<TypedName>& parameters, const std::string& what) {
  std::set<std::string> seen;
  Scope scope;
  if (agent) {
    check_typed_vars({*agent}, what, seen);
    scope.bindings.push_back({&agent->name, &agent->types});
  }
  check_typed_vars(parameters, what, seen);
  push(scope, parameters);
  return scope;
}

void Checker::check_durative_action(const DurativeAction& a) {
  need(":durative-actions", a.location, "':durative-action'");
  Scope scope = parameter_scope(a.agent, a.parameters, fmt::format("durative action '{}'", a.name));
  check_duration(a.duration, scope);
  for (const Condition* c : {&a.at_start, &a.over_all, &a.at_end}) check_condition(*c, scope);
  for (const Effect* e : {&a.start_effect, &a.end_effect}) check_effect(*e, scope);
}

void Checker::check_actions() {
  std::unordered_map<std::string, Location> actions;
  for (const Action& a : domain_.actions) {
    check_action_name(a.name, a.location, actions);
    Scope scope = parameter_scope(a.agent, a.parameters, fmt::format("action '{}'", a.name));
    if (a.precondition) check_condition(*a.precondition, scope);
    if (a.effect) check_effect(*a.effect, scope);
  }
  for (const DurativeAction& a : domain_.durative_actions) {
    check_action_name(a.name, a.location, actions);
    check_durative_action(a);
  }
}

std::vector<std::string> Checker::domain_checks() {
  check_types();
  check_declarations();
  check_actions();
  return std::move(warnings_);
}

std::vector<std::string> Checker::problem_checks() {
  const Problem& p = *problem_;
  if (p.domain_name != domain_.name)
    warn(p.domain_name_location,
         fmt::format("problem '{}' names domain '{}', but the domain file defines '{}'", p.name,
                     p.domain_name, domain_.name));
  // Duplicates through the type table's object ids (constants come first there), so no
  // second map over tens of thousands of objects is built.
  std::vector<Location> declared(types_.all_objects().size());
  for (const TypedName& c : domain_.constants) declared[types_.object_id(c.name)] = c.location;
  std::vector<char> is_constant(declared.size(), 0);
  for (size_t i = 0; i < declared.size(); ++i) is_constant[i] = declared[i].line > 0 ? 1 : 0;
  std::vector<char> seen(declared.size(), 0);
  std::vector<const TypedName*> first(declared.size(), nullptr);
  for (const TypedName& o : p.objects) {
    check_type_names(o.types, o.location);
    const int id = types_.object_id(o.name);
    if (seen[id] && first[id] && first[id]->types != o.types) {
      // IPC tms declares `kiln0 - kiln8` and `kiln0 - kiln20`: read as POPF and Fast Downward
      // read it, one object of both types, and said.
      const std::string message = fmt::format(
          "object '{}' declared again with type {} (first at {} with type {}): read as one "
          "object of both types",
          o.name, type_text(o.types), where(declared[id]), type_text(first[id]->types));
      notes_.note("object-twice", o.location, message);
      warn(o.location, message);
      continue;
    }
    if (seen[id])
      fail(o.location, fmt::format("duplicate object '{}' (first declared at {})", o.name,
                                   where(declared[id])));
    first[id] = &o;
    if (is_constant[id])
      warn(o.location, fmt::format("object '{}' is also a constant of the domain", o.name));
    seen[id] = 1;
    declared[id] = o.location;
  }
  const Scope ground;
  for (const Atom& fact : p.init) {
    if (fact.predicate == "=")
      fail(fact.location,
           "'=' in ':init' is not allowed: equality is built in (only "
           "'(= (function ...) number)' sets a function value)");
    for (const Term& t : fact.args)
      if (t.kind == Term::Kind::Variable)
        fail(t.location, fmt::format("variable '{}' in ':init': facts must be ground", t.name));
    check_atom(fact, ground);
  }
  if (!p.init_false.empty()) {  // `(not ...)` in :init, read as FD does: checked, then ignored
    std::unordered_set<std::string> true_facts;
    for (const Atom& fact : p.init) true_facts.insert(atom_text(fact));
    for (const Atom& fact : p.init_false) {
      check_atom(fact, ground);
      if (true_facts.count(atom_text(fact)))
        fail(fact.location, fmt::format("{} is both true and false in ':init'", atom_text(fact)));
    }
  }
  std::unordered_set<std::string> valued;
  valued.reserve(p.init_values.size());
  for (const FunctionValue& v : p.init_values) {
    for (const Term& t : v.function.args)
      if (t.kind == Term::Kind::Variable)
        fail(t.location, fmt::format("variable '{}' in ':init': values must be ground", t.name));
    check_function_term(v.function, ground);
    std::string key = v.function.predicate;
    for (const Term& t : v.function.args) key += " " + t.name;
    if (!valued.insert(key).second)
      fail(v.location, fmt::format("function value '({})' given twice in ':init'", key));
  }
  if (p.goal) {
    Scope scope;
    check_condition(*p.goal, scope);
  }
  if (p.metric) {
    // (total-time), PDDL 2.1's makespan, is built in: no domain declares it.
    if (p.metric->expression.kind == NumericExpr::Kind::Function &&
        !is_total_time(p.metric->expression))
      check_function_term(p.metric->expression.function, ground);
  }
  return std::move(warnings_);
}

}  // namespace

std::vector<std::string> check_domain(const Domain& domain, std::string_view source_text,
                                      std::vector<std::string>* leniencies) {
  Checker checker(domain, nullptr, source_text);
  auto warnings = checker.domain_checks();
  if (leniencies) {
    auto notes = checker.leniencies();
    leniencies->insert(leniencies->end(), notes.begin(), notes.end());
  }
  return warnings;
}

std::vector<std::string> check_problem(const Domain& domain, const Problem& problem,
                                       std::string_view source_text,
                                       std::vector<std::string>* leniencies) {
  Checker checker(domain, &problem, source_text);
  auto warnings = checker.problem_checks();
  if (leniencies) {
    auto notes = checker.leniencies();
    leniencies->insert(leniencies->end(), notes.begin(), notes.end());
  }
  return warnings;
}

}  // namespace mars::pddl
