#include "sas/ground.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/error.h"
#include "core/hash.h"

namespace mars::sas::ground {

// ---------------------------------------------------------------- AtomTable

std::uint64_t AtomTable::hash(int pred, const int* args) const {
  Hasher h(static_cast<std::uint64_t>(pred));
  h.add_all(std::span<const int>(args, static_cast<std::size_t>(arity_[pred])));
  return h.finish();
}

int AtomTable::find(int pred, const int* args) const {
  const std::size_t mask = slots_.size() - 1;
  std::size_t slot = hash(pred, args) & mask;
  const int n = arity_[pred];
  while (true) {
    const int id = slots_[slot];
    if (id < 0) return -1;
    if (pred_[id] == pred && std::equal(args, args + n, data_.data() + offset_[id])) return id;
    slot = (slot + 1) & mask;
  }
}

void AtomTable::grow() {
  std::vector<int> old;
  old.swap(slots_);
  slots_.assign(old.size() * 2, -1);
  const std::size_t mask = slots_.size() - 1;
  for (int id : old) {
    if (id < 0) continue;
    std::size_t slot = hash(pred_[id], data_.data() + offset_[id]) & mask;
    while (slots_[slot] >= 0) slot = (slot + 1) & mask;
    slots_[slot] = id;
  }
}

int AtomTable::insert(int pred, const int* args, bool& inserted) {
  if ((pred_.size() + 1) * 2 > slots_.size()) grow();
  const std::size_t mask = slots_.size() - 1;
  std::size_t slot = hash(pred, args) & mask;
  const int n = arity_[pred];
  while (true) {
    const int id = slots_[slot];
    if (id < 0) break;
    if (pred_[id] == pred && std::equal(args, args + n, data_.data() + offset_[id])) {
      inserted = false;
      return id;
    }
    slot = (slot + 1) & mask;
  }
  const int id = static_cast<int>(pred_.size());
  pred_.push_back(pred);
  offset_.push_back(static_cast<std::uint32_t>(data_.size()));
  data_.insert(data_.end(), args, args + n);
  slots_[slot] = id;
  inserted = true;
  return id;
}

std::string atom_fd_name(const lifted::Task& task, const AtomTable& atoms, int atom) {
  const int pred = atoms.pred(atom);
  std::string out = task.predicate_names[pred];
  out += '(';
  const int* args = atoms.args(atom);
  for (int i = 0; i < atoms.arity_of(pred); ++i) {
    if (i > 0) out += ", ";
    out += task.object_names[args[i]];
  }
  out += ')';
  return out;
}

std::string atom_pddl_name(const lifted::Task& task, const AtomTable& atoms, int atom) {
  const int pred = atoms.pred(atom);
  std::string out = "(" + task.predicate_names[pred];
  const int* args = atoms.args(atom);
  for (int i = 0; i < atoms.arity_of(pred); ++i) {
    out += ' ';
    out += task.object_names[args[i]];
  }
  return out + ")";
}

namespace {

using lifted::Term;

struct RuleAtom {
  int pred = 0;
  std::vector<Term> args;
};

struct Filter {
  Term a, b;
  bool equal = true;
};

struct Rule {
  int num_vars = 0;
  std::vector<RuleAtom> body;
  std::vector<Filter> filters;
  RuleAtom head;
  // Per trigger position: the order to join the other body atoms, and after which
  // step (index into order, -1 = right after the trigger) each filter can be checked.
  std::vector<std::vector<int>> order;
  std::vector<std::vector<std::vector<int>>> filters_after;
};

std::vector<int> term_vars(const std::vector<Term>& args) {
  std::vector<int> out;
  for (const Term& t : args)
    if (t.var) out.push_back(t.id);
  return out;
}

void plan_rule(Rule& rule) {
  const int n = static_cast<int>(rule.body.size());
  rule.order.assign(std::max(n, 1), {});
  rule.filters_after.assign(std::max(n, 1), {});
  for (int trigger = 0; trigger < std::max(n, 1); ++trigger) {
    std::vector<char> bound(rule.num_vars, 0);
    if (n > 0)
      for (int v : term_vars(rule.body[trigger].args)) bound[v] = 1;
    std::vector<char> used(n, 0);
    if (n > 0) used[trigger] = 1;
    std::vector<int>& order = rule.order[trigger];
    auto& after = rule.filters_after[trigger];
    after.assign(n + 1, {});
    std::vector<char> filter_done(rule.filters.size(), 0);
    auto place_filters = [&](int step) {
      for (std::size_t f = 0; f < rule.filters.size(); ++f) {
        if (filter_done[f]) continue;
        const Filter& flt = rule.filters[f];
        if ((!flt.a.var || bound[flt.a.id]) && (!flt.b.var || bound[flt.b.id])) {
          after[step + 1].push_back(static_cast<int>(f));
          filter_done[f] = 1;
        }
      }
    };
    place_filters(-1);
    for (int step = 0; step < n - (n > 0 ? 1 : 0); ++step) {
      int best = -1;
      long best_score = std::numeric_limits<long>::min();
      for (int i = 0; i < n; ++i) {
        if (used[i]) continue;
        int bound_args = 0, unbound = 0;
        for (const Term& t : rule.body[i].args) {
          if (!t.var || bound[t.id])
            ++bound_args;
          else
            ++unbound;
        }
        long score = (unbound == 0 ? 1000000L : 0) + bound_args * 1000L - unbound * 10L;
        if (score > best_score) {
          best_score = score;
          best = i;
        }
      }
      used[best] = 1;
      order.push_back(best);
      for (int v : term_vars(rule.body[best].args)) bound[v] = 1;
      place_filters(step);
    }
  }
}

class Grounder {
 public:
  Grounder(const lifted::Task& task, ResourceLimits& limits)
      : task_(task), limits_(limits), g_(task.predicate_arity) {}

  Grounding run() {
    const int P = static_cast<int>(task_.predicate_names.size());
    g_.num_predicates = P;
    is_type_.assign(task_.is_type_predicate.begin(), task_.is_type_predicate.end());
    build_rules();
    // Initial atoms.
    std::vector<int> buffer;
    for (const lifted::Atom& atom : task_.init) {
      buffer.clear();
      for (const Term& t : atom.args) buffer.push_back(t.id);
      add_atom(atom.pred, buffer.data());
    }
    const int num_init = g_.atoms.size();
    // Rules without body fire once.
    for (std::size_t r = 0; r < rules_.size(); ++r)
      if (rules_[r].body.empty()) fire_empty(rules_[r]);
    flush();
    // Fixpoint: atoms are processed in the order they were found.
    for (int next = 0; next < g_.atoms.size(); ++next) {
      if ((next & 1023) == 0) check_limits();
      const int pred = g_.atoms.pred(next);
      if (pred < static_cast<int>(triggers_.size()))
        for (auto [r, pos] : triggers_[pred]) trigger(rules_[r], pos, next);
      flush();
    }
    g_.in_init.assign(g_.atoms.size(), 0);
    for (int id = 0; id < num_init; ++id) g_.in_init[id] = 1;
    for (int id = 0; id < g_.atoms.size(); ++id) {
      const int pred = g_.atoms.pred(id);
      if (pred < P && task_.is_fluent[pred]) g_.fluent_atoms.push_back(id);
    }
    instantiate_all();
    ground_goal();
    return std::move(g_);
  }

 private:
  void check_limits() {
    const LimitHit hit = limits_.check();
    if (hit == LimitHit::Time) throw Error(ExitCode::OutOfTime, "translation: time limit reached");
    if (hit == LimitHit::Memory)
      throw Error(ExitCode::OutOfMemory, "translation: memory limit reached");
  }

  // The predicate "the start of durative action d was reached with these arguments": an
  // end is reached only after its start (ids after the action predicates).
  int started_pred(int durative) const {
    return static_cast<int>(task_.predicate_names.size() + task_.actions.size()) + durative;
  }
  // "... and its end too": only such starts become operators (and have their duration
  // evaluated).
  int ended_pred(int durative) const {
    return started_pred(static_cast<int>(task_.durative.size())) + durative;
  }
  static RuleAtom external_args(int pred, const lifted::ActionBranch& branch) {
    RuleAtom out;
    out.pred = pred;
    for (int v = 0; v < branch.num_external; ++v) out.args.push_back(Term{v, true});
    return out;
  }

  void build_rules() {
    const int P = static_cast<int>(task_.predicate_names.size());
    for (std::size_t b = 0; b < task_.actions.size(); ++b)
      g_.atoms.add_predicate(static_cast<int>(task_.actions[b].params.size()));
    for (int twice = 0; twice < 2; ++twice)
      for (const lifted::DurativeInfo& d : task_.durative) g_.atoms.add_predicate(d.num_external);
    for (std::size_t b = 0; b < task_.actions.size(); ++b) {
      const lifted::ActionBranch& branch = task_.actions[b];
      const int action_pred = P + static_cast<int>(b);
      Rule rule;
      rule.num_vars = static_cast<int>(branch.var_type.size());
      add_body(rule, branch.precondition);
      if (branch.snap == lifted::Snap::Start) add_body(rule, static_end_conditions(branch));
      if (branch.snap == lifted::Snap::End) {  // the relaxed end needs its over-all too
        add_body(rule, branch.invariant);
        rule.body.push_back(external_args(started_pred(branch.durative), branch));
      }
      for (int v : branch.params)
        rule.body.push_back(RuleAtom{branch.var_type[v], {Term{v, true}}});
      rule.head.pred = action_pred;
      for (int v : branch.params) rule.head.args.push_back(Term{v, true});
      rules_.push_back(std::move(rule));
      if (branch.snap != lifted::Snap::None) {
        Rule reached;
        reached.num_vars = static_cast<int>(branch.var_type.size());
        reached.body.push_back(action_head(branch, action_pred));
        reached.head =
            external_args(branch.snap == lifted::Snap::Start ? started_pred(branch.durative)
                                                             : ended_pred(branch.durative),
                          branch);
        rules_.push_back(std::move(reached));
      }
      for (const lifted::Effect& effect : branch.effects) {
        if (effect.literal.negated) continue;
        Rule er;
        er.num_vars = static_cast<int>(branch.var_type.size());
        er.body.push_back(action_head(branch, action_pred));
        add_body(er, effect.condition.literals);
        for (int v : effect.vars) er.body.push_back(RuleAtom{branch.var_type[v], {Term{v, true}}});
        er.head.pred = effect.literal.atom.pred;
        er.head.args = effect.literal.atom.args;
        rules_.push_back(std::move(er));
      }
    }
    const std::size_t num_preds = P + task_.actions.size() + 2 * task_.durative.size();
    triggers_.assign(num_preds, {});
    for (std::size_t r = 0; r < rules_.size(); ++r) {
      plan_rule(rules_[r]);
      for (std::size_t pos = 0; pos < rules_[r].body.size(); ++pos) {
        const int pred = rules_[r].body[pos].pred;
        triggers_[pred].emplace_back(static_cast<int>(r), static_cast<int>(pos));
        if (indexed_.size() <= static_cast<std::size_t>(pred)) indexed_.resize(pred + 1, 0);
        indexed_[pred] = 1;
      }
    }
    by_pred_.resize(num_preds);
    index_.resize(num_preds);
  }

  // The static literals of a durative action's over-all and at-end conditions (on its
  // parameters only): they hold at its end only if they hold at its start, so the start
  // waits for them too (sokoban's `over all (MOVE-DIR ?from ?to ?dir)` would otherwise start
  // a move between any two places). Only when the end has one branch.
  std::vector<lifted::Literal> static_end_conditions(const lifted::ActionBranch& start) const {
    std::vector<lifted::Literal> out;
    const std::vector<int>& ends = task_.durative[start.durative].end_branches;
    if (ends.size() != 1) return out;
    const lifted::ActionBranch& end = task_.actions[ends[0]];
    for (const auto* list : {&end.precondition, &end.invariant})
      for (const lifted::Literal& l : *list) {
        if (l.atom.pred != lifted::kEquality && task_.is_fluent[l.atom.pred]) continue;
        bool external = true;
        for (const Term& t : l.atom.args)
          external = external && (!t.var || t.id < start.num_external);
        if (external) out.push_back(l);
      }
    return out;
  }

  static RuleAtom action_head(const lifted::ActionBranch& branch, int action_pred) {
    RuleAtom head;
    head.pred = action_pred;
    for (int v : branch.params) head.args.push_back(Term{v, true});
    return head;
  }

  static void add_body(Rule& rule, const std::vector<lifted::Literal>& literals) {
    for (const lifted::Literal& lit : literals) {
      if (lit.atom.pred == lifted::kEquality) {
        rule.filters.push_back(Filter{lit.atom.args[0], lit.atom.args[1], !lit.negated});
      } else if (!lit.negated) {
        rule.body.push_back(RuleAtom{lit.atom.pred, lit.atom.args});
      }
    }
  }

  void add_atom(int pred, const int* args) {
    bool inserted = false;
    const int id = g_.atoms.insert(pred, args, inserted);
    if (!inserted) return;
    if (by_pred_.size() <= static_cast<std::size_t>(pred)) {
      by_pred_.resize(pred + 1);
      index_.resize(pred + 1);
    }
    by_pred_[pred].push_back(id);
    if (static_cast<std::size_t>(pred) < indexed_.size() && indexed_[pred]) {
      const int n = g_.atoms.arity_of(pred);
      auto& idx = index_[pred];
      if (idx.empty()) idx.resize(n);
      for (int i = 0; i < n; ++i) {
        auto& by_obj = idx[i];
        const int obj = args[i];
        if (by_obj.size() <= static_cast<std::size_t>(obj))
          by_obj.resize(task_.object_names.size() + 1);
        by_obj[obj].push_back(id);
      }
    }
  }

  void flush() {
    for (std::size_t i = 0; i < pending_.size();) {
      const int pred = pending_[i];
      add_atom(pred, pending_.data() + i + 1);
      i += 1 + g_.atoms.arity_of(pred);
    }
    pending_.clear();
  }

  void emit(const Rule& rule) {
    pending_.push_back(rule.head.pred);
    for (const Term& t : rule.head.args) pending_.push_back(t.var ? binding_[t.id] : t.id);
  }

  bool filters_ok(const Rule& rule, const std::vector<int>& filters) const {
    for (int f : filters) {
      const Filter& flt = rule.filters[f];
      const int a = flt.a.var ? binding_[flt.a.id] : flt.a.id;
      const int b = flt.b.var ? binding_[flt.b.id] : flt.b.id;
      if ((a == b) != flt.equal) return false;
    }
    return true;
  }

  // Binds the unbound variables of `ra` to the arguments of `atom`; false (and nothing
  // left bound) when they do not match.
  bool match(const RuleAtom& ra, int atom, std::vector<int>& newly) {
    const int* args = g_.atoms.args(atom);
    const std::size_t mark = newly.size();
    for (std::size_t i = 0; i < ra.args.size(); ++i) {
      const Term& t = ra.args[i];
      if (!t.var) {
        if (t.id != args[i]) goto fail;
      } else if (binding_[t.id] >= 0) {
        if (binding_[t.id] != args[i]) goto fail;
      } else {
        binding_[t.id] = args[i];
        newly.push_back(t.id);
      }
    }
    return true;
  fail:
    for (std::size_t k = mark; k < newly.size(); ++k) binding_[newly[k]] = -1;
    newly.resize(mark);
    return false;
  }

  void join(const Rule& rule, int trigger_pos, int step) {
    const std::vector<int>& order = rule.order[trigger_pos];
    if (step == static_cast<int>(order.size())) {
      emit(rule);
      return;
    }
    const RuleAtom& ra = rule.body[order[step]];
    const auto& filters = rule.filters_after[trigger_pos][step + 1];
    // Fully bound: a lookup.
    int best_pos = -1;
    std::size_t best_size = ~std::size_t{0};
    bool all_bound = true;
    for (std::size_t i = 0; i < ra.args.size(); ++i) {
      const Term& t = ra.args[i];
      const int value = t.var ? binding_[t.id] : t.id;
      if (value < 0) {
        all_bound = false;
        continue;
      }
      const auto& idx = index_[ra.pred];
      std::size_t size = 0;
      if (!idx.empty() && static_cast<std::size_t>(value) < idx[i].size())
        size = idx[i][value].size();
      if (size < best_size) {
        best_size = size;
        best_pos = static_cast<int>(i);
      }
    }
    if (all_bound) {
      int args[16];
      for (std::size_t i = 0; i < ra.args.size(); ++i)
        args[i] = ra.args[i].var ? binding_[ra.args[i].id] : ra.args[i].id;
      if (g_.atoms.find(ra.pred, args) < 0) return;
      if (!filters_ok(rule, filters)) return;
      join(rule, trigger_pos, step + 1);
      return;
    }
    if (best_size == 0) return;
    const std::vector<int>* candidates = &by_pred_[ra.pred];
    if (best_pos >= 0) {
      const Term& t = ra.args[best_pos];
      const int value = t.var ? binding_[t.id] : t.id;
      candidates = &index_[ra.pred][best_pos][value];
    }
    std::vector<int> newly;
    for (std::size_t c = 0; c < candidates->size(); ++c) {
      if (!match(ra, (*candidates)[c], newly)) continue;
      if (filters_ok(rule, filters)) join(rule, trigger_pos, step + 1);
      for (int v : newly) binding_[v] = -1;
      newly.clear();
    }
  }

  void trigger(const Rule& rule, int pos, int atom) {
    binding_.assign(rule.num_vars, -1);
    std::vector<int> newly;
    if (!match(rule.body[pos], atom, newly)) return;
    if (!filters_ok(rule, rule.filters_after[pos][0])) return;
    join(rule, pos, 0);
  }

  void fire_empty(const Rule& rule) {
    binding_.assign(rule.num_vars, -1);
    for (const Filter& f : rule.filters) {
      if (f.a.var || f.b.var) return;  // unbound variables: nothing to ground
      if ((f.a.id == f.b.id) != f.equal) return;
    }
    for (const Term& t : rule.head.args)
      if (t.var) return;
    emit(rule);
  }

  // ---------------------------------------------------------- instantiation

  // Value of a literal under the binding: 1 true, 0 false, 2 a fluent literal (in `lit`).
  int literal_value(const lifted::Literal& l, const std::vector<int>& binding, int& lit) const {
    auto value_of = [&](const Term& t) { return t.var ? binding[t.id] : t.id; };
    if (l.atom.pred == lifted::kEquality) {
      const bool eq = value_of(l.atom.args[0]) == value_of(l.atom.args[1]);
      return eq != l.negated ? 1 : 0;
    }
    int args[16];
    for (std::size_t i = 0; i < l.atom.args.size(); ++i) args[i] = value_of(l.atom.args[i]);
    const int id = g_.atoms.find(l.atom.pred, args);
    if (!task_.is_fluent[l.atom.pred]) return (id >= 0) != l.negated ? 1 : 0;
    if (id < 0) return l.negated ? 1 : 0;
    lit = lit_of(id, l.negated);
    return 2;
  }

  using Dnf = std::vector<std::vector<int>>;  // {} = false, {{}} = true

  bool merge_into(std::vector<int>& target, const std::vector<int>& add) const {
    for (int l : add) {
      if (!allow_contradictions_ && std::find(target.begin(), target.end(), l ^ 1) != target.end())
        return false;
      if (std::find(target.begin(), target.end(), l) == target.end()) target.push_back(l);
    }
    return true;
  }

  Dnf product(const Dnf& a, const Dnf& b) const {
    Dnf out;
    for (const auto& x : a)
      for (const auto& y : b) {
        std::vector<int> c = x;
        if (merge_into(c, y)) out.push_back(std::move(c));
      }
    if (out.size() > 10000)
      throw UnsupportedError("a quantified condition expands to more than 10000 cases");
    return out;
  }

  Dnf eval(const lifted::Formula& f, std::vector<int>& binding) const {
    using K = lifted::Formula::Kind;
    switch (f.kind) {
      case K::Lit: {
        int lit = 0;
        const int v = literal_value(f.lit, binding, lit);
        if (v == 0) return {};
        if (v == 1) return {{}};
        return {{lit}};
      }
      case K::And: {
        Dnf acc{{}};
        for (const lifted::Formula& c : f.children) {
          acc = product(acc, eval(c, binding));
          if (acc.empty()) return acc;
        }
        return acc;
      }
      case K::Or: {
        Dnf acc;
        for (const lifted::Formula& c : f.children) {
          Dnf sub = eval(c, binding);
          for (auto& conj : sub) {
            if (conj.empty()) return {{}};
            acc.push_back(std::move(conj));
          }
        }
        return acc;
      }
      case K::Forall:
      case K::Exists: {
        const bool is_forall = f.kind == K::Forall;
        Dnf acc = is_forall ? Dnf{{}} : Dnf{};
        bool stop = false;
        for_each_tuple(f.vars, 0, binding, [&] {
          if (stop) return;
          Dnf sub = eval(f.children.at(0), binding);
          if (is_forall) {
            acc = product(acc, sub);
            if (acc.empty()) stop = true;
          } else {
            for (auto& conj : sub) {
              if (conj.empty()) {
                acc = {{}};
                stop = true;
                return;
              }
              acc.push_back(std::move(conj));
            }
          }
        });
        return acc;
      }
    }
    return {};
  }

  template <typename F>
  void for_each_tuple(const std::vector<int>& vars, std::size_t i, std::vector<int>& binding,
                      const F& body) const {
    if (i == vars.size()) {
      body();
      return;
    }
    for (int obj : task_.type_objects[current_->var_type[vars[i]]]) {
      binding[vars[i]] = obj;
      for_each_tuple(vars, i + 1, binding, body);
    }
    binding[vars[i]] = -1;
  }

  // The conjunction (literals + universals) as a DNF over fluent literals.
  Dnf conjunction(const std::vector<lifted::Literal>& literals,
                  const std::vector<lifted::Formula>& universals, std::vector<int>& binding) const {
    std::vector<int> lits;
    for (const lifted::Literal& l : literals) {
      int lit = 0;
      const int v = literal_value(l, binding, lit);
      if (v == 0) return {};
      if (v == 2 && !merge_into(lits, {lit})) return {};
    }
    Dnf acc{lits};
    for (const lifted::Formula& u : universals) {
      acc = product(acc, eval(u, binding));
      if (acc.empty()) return acc;
    }
    return acc;
  }

  void instantiate_all() {
    const int P = g_.num_predicates;
    const int action_end = P + static_cast<int>(task_.actions.size());
    std::vector<int> binding;
    for (int id = 0; id < g_.atoms.size(); ++id) {
      const int pred = g_.atoms.pred(id);
      if (pred < P || pred >= action_end) continue;
      ++g_.reachable_actions;
      if ((g_.reachable_actions & 255) == 0) check_limits();
      const int b = pred - P;
      const lifted::ActionBranch& branch = task_.actions[b];
      current_ = &branch;
      binding.assign(branch.var_type.size(), -1);
      const int* args = g_.atoms.args(id);
      for (std::size_t i = 0; i < branch.params.size(); ++i) binding[branch.params[i]] = args[i];
      Dnf pre = conjunction(branch.precondition, branch.universals, binding);
      if (pre.empty()) {
        // Dropped: count those whose precondition is contradictory (not statically false).
        allow_contradictions_ = true;
        if (!conjunction(branch.precondition, branch.universals, binding).empty())
          ++g_.contradictory_actions;
        allow_contradictions_ = false;
        continue;
      }
      // A start whose end the exploration never reached can never finish.
      if (branch.snap == lifted::Snap::Start &&
          g_.atoms.find(ended_pred(branch.durative), binding.data()) < 0)
        continue;
      Dnf invariant{{}};
      if (branch.snap == lifted::Snap::End) {
        invariant = conjunction(branch.invariant, branch.invariant_universals, binding);
        if (invariant.empty()) continue;  // the over-all condition is statically false
      }
      Operator op;
      op.branch = b;
      op.binding = binding;
      op.name = branch.name + " ";
      for (int i = 0; i < branch.num_external; ++i) {
        if (i > 0) op.name += ' ';
        op.name += task_.object_names[binding[i]];
      }
      if (branch.snap != lifted::Snap::None) {
        if (op.name.back() == ' ') op.name.pop_back();
        op.snap = branch.snap;
        op.instance = instance_of(branch, binding, op.name);
        op.duration = duration_of(branch, binding, op.name);
        op.name += branch.snap == lifted::Snap::Start ? " [start]" : " [end]";
      }
      op.cost = cost_of(branch, binding);
      record_static_preconditions(branch, binding, op);
      for (std::size_t e = 0; e < branch.effects.size(); ++e) {
        const lifted::Effect& effect = branch.effects[e];
        for_each_tuple(effect.vars, 0, binding, [&] {
          Dnf cond = conjunction(effect.condition.literals, effect.condition.universals, binding);
          if (cond.empty()) return;
          int args2[16];
          const auto& atom = effect.literal.atom;
          for (std::size_t i = 0; i < atom.args.size(); ++i)
            args2[i] = atom.args[i].var ? binding[atom.args[i].id] : atom.args[i].id;
          const int target = g_.atoms.find(atom.pred, args2);
          if (target < 0) return;  // deleting an unreachable atom does nothing
          for (auto& c : cond) {
            std::sort(c.begin(), c.end());
            Effect ge{std::move(c), target, static_cast<int>(e)};
            (effect.literal.negated ? op.dels : op.adds).push_back(std::move(ge));
          }
        });
      }
      // A delete with the same condition as an add of the same atom is overridden by it.
      std::erase_if(op.dels, [&](const Effect& d) {
        for (const Effect& a : op.adds)
          if (a.atom == d.atom && a.condition == d.condition) return true;
        return false;
      });
      for (std::size_t k = 0; k < pre.size(); ++k) {
        for (std::size_t i = 0; i < invariant.size(); ++i) {
          const bool last = k + 1 == pre.size() && i + 1 == invariant.size();
          Operator copy = last ? std::move(op) : op;
          copy.precondition = pre[k];
          std::sort(copy.precondition.begin(), copy.precondition.end());
          copy.invariant = invariant[i];
          std::sort(copy.invariant.begin(), copy.invariant.end());
          g_.operators.push_back(std::move(copy));
        }
      }
    }
  }

  // The id of the ground durative action (its start and end share it): the "started" atom
  // of its arguments, which the exploration reached when it reached the start.
  int instance_of(const lifted::ActionBranch& branch, const std::vector<int>& binding,
                  const std::string& name) {
    const int* args = binding.data();  // the external parameters come first
    const int atom = g_.atoms.find(started_pred(branch.durative), args);
    if (atom < 0) throw InternalError("translation: an end snap without its start");
    auto [it, fresh] = instance_ids_.try_emplace(atom, static_cast<int>(g_.instance_name.size()));
    if (fresh) {
      g_.instance_durative.push_back(branch.durative);
      g_.instance_name.push_back(name);
    }
    return it->second;
  }

  [[noreturn]] void duration_error(const lifted::DurationExpr& at,
                                   const std::string& message) const {
    SourceLocation where{task_.domain_file, at.location.line, at.location.column};
    throw InputError(where, message, render_diagnostic(where, message));
  }

  double evaluate(const lifted::DurationExpr& e, const std::vector<int>& binding,
                  const std::string& action) const {
    using K = pddl::NumericExpr::Kind;
    if (e.kind == K::Number) return e.number;
    if (e.kind == K::Function) {
      std::string key = "(" + e.function;
      for (const Term& t : e.args) key += " " + task_.object_names[t.var ? binding[t.id] : t.id];
      key += ")";
      auto it = task_.function_values.find(key);
      if (it == task_.function_values.end())
        duration_error(e, fmt::format("the duration of ({}) uses {}, which has no value in the "
                                      "problem's :init",
                                      action, key));
      return it->second;
    }
    std::vector<double> values;
    for (const lifted::DurationExpr& operand : e.operands)
      values.push_back(evaluate(operand, binding, action));
    double out = values.at(0);
    if (e.op == '-' && values.size() == 1) return -out;
    for (std::size_t i = 1; i < values.size(); ++i) {
      switch (e.op) {
        case '+':
          out += values[i];
          break;
        case '-':
          out -= values[i];
          break;
        case '*':
          out *= values[i];
          break;
        default:
          if (values[i] == 0)
            duration_error(e, fmt::format("the duration of ({}) divides by zero", action));
          out /= values[i];
      }
    }
    return out;
  }

  double duration_of(const lifted::ActionBranch& branch, const std::vector<int>& binding,
                     const std::string& action) const {
    const lifted::DurationExpr& e = task_.durative[branch.durative].duration;
    const double d = evaluate(e, binding, action);
    if (!std::isfinite(d) || d < 0)
      duration_error(e, fmt::format("the duration of ({}) is {} (durations must be finite and "
                                    ">= 0)",
                                    action, d));
    return d;
  }

  // Static literals of the precondition under the binding (all true, or the operator
  // would not exist); those inside quantifiers are not recorded.
  void record_static_preconditions(const lifted::ActionBranch& branch,
                                   const std::vector<int>& binding, Operator& op) const {
    int args[16];
    // An end snap relies on its over-all condition as much as on its at-end condition.
    std::vector<const lifted::Literal*> literals;
    for (const lifted::Literal& l : branch.precondition) literals.push_back(&l);
    for (const lifted::Literal& l : branch.invariant) literals.push_back(&l);
    for (const lifted::Literal* lp : literals) {
      const lifted::Literal& l = *lp;
      const int pred = l.atom.pred;
      if (pred == lifted::kEquality || task_.is_fluent[pred] || task_.is_type_predicate[pred])
        continue;
      for (std::size_t i = 0; i < l.atom.args.size(); ++i)
        args[i] = l.atom.args[i].var ? binding[l.atom.args[i].id] : l.atom.args[i].id;
      if (!l.negated) {
        const int id = g_.atoms.find(pred, args);
        if (id >= 0) op.static_true.push_back(id);
        continue;
      }
      std::string text = "(" + task_.predicate_names[pred];
      for (std::size_t i = 0; i < l.atom.args.size(); ++i)
        text += " " + task_.object_names[args[i]];
      op.static_false.push_back(text + ")");
    }
  }

  int cost_of(const lifted::ActionBranch& branch, const std::vector<int>& binding) const {
    if (!task_.use_metric) return 1;
    double total = 0;
    for (const lifted::CostTerm& term : branch.cost) {
      if (!term.is_function) {
        total += term.number;
        continue;
      }
      std::string key = "(" + term.function;
      for (const Term& t : term.args) key += " " + task_.object_names[t.var ? binding[t.id] : t.id];
      key += ")";
      auto it = task_.function_values.find(key);
      if (it == task_.function_values.end())
        throw UnsupportedError(fmt::format("the cost {} has no value in the initial state", key));
      total += it->second;
    }
    if (total < 0)
      throw UnsupportedError(fmt::format("action '{}' has a negative cost", branch.name));
    return static_cast<int>(std::lround(total));
  }

  void ground_goal() {
    // Quantified goal variables have a variable table of their own.
    lifted::ActionBranch none;
    none.var_type = task_.goal_var_type;
    current_ = &none;
    std::vector<int> binding(none.var_type.size(), -1);
    Dnf goal = eval(task_.goal, binding);
    if (goal.empty()) {
      g_.goal_reachable = false;
      return;
    }
    if (goal.size() > 1)
      throw UnsupportedError("disjunctive goals are not supported (they would need axioms)");
    g_.goal = goal[0];
    std::sort(g_.goal.begin(), g_.goal.end());
  }

 private:
  const lifted::Task& task_;
  ResourceLimits& limits_;
  Grounding g_;
  std::vector<char> is_type_;
  std::vector<Rule> rules_;
  std::vector<std::vector<std::pair<int, int>>> triggers_;
  std::vector<char> indexed_;
  std::vector<std::vector<int>> by_pred_;
  std::vector<std::vector<std::vector<std::vector<int>>>> index_;
  std::vector<int> pending_;
  std::vector<int> binding_;
  const lifted::ActionBranch* current_ = nullptr;
  bool allow_contradictions_ = false;
  std::unordered_map<int, int> instance_ids_;  // "started" atom -> instance id
};

}  // namespace

Grounding ground(const lifted::Task& task, ResourceLimits& limits) {
  return Grounder(task, limits).run();
}

}  // namespace mars::sas::ground
