#include "sas/translate.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

#include "core/error.h"
#include "core/progress.h"
#include "sas/ground.h"
#include "sas/invariants.h"
#include "sas/lifted.h"
#include "sas/translate_lifted.h"

namespace mars::sas {
namespace {

using ground::lit_atom;
using ground::lit_negated;
using Pair = std::pair<int, int>;    // (var, value)
using CondDict = std::vector<Pair>;  // sorted by var

constexpr const char* kNoneOfThose = "<none of those>";

// Fast Downward's operator layout, kept until the end because its simplifications work on
// it (an effect that disappears takes its `pre` with it).
struct PrePost {
  int var = 0, pre = -1, post = 0;
  CondDict cond;
};
struct FdOperator {
  std::string name;
  CondDict prevail;
  std::vector<PrePost> pre_post;
  int cost = 1;
  std::vector<int> static_true;           // ground atom ids relied on being true
  std::vector<std::string> static_false;  // atoms relied on being false, "(pred a b)"
  // A snap of a durative action (ground::Operator): kept although it may change nothing,
  // for its partner may; simplified with its over-all condition.
  lifted::Snap snap = lifted::Snap::None;
  int instance = -1;
  double duration = 0;
  CondDict invariant;
};

struct FdTask {
  std::vector<std::vector<std::string>> values;  // value names per variable
  // The ground atom of each value ("Atom x" and "NegatedAtom x" both name x), -1 for
  // "<none of those>": how a value that turns out constant is remembered as an atom.
  std::vector<std::vector<int>> value_atom;
  std::vector<char> keep;  // kept-static variable: never pruned
  std::vector<std::vector<Pair>> mutexes;
  std::vector<int> init;
  CondDict goal;
  std::vector<FdOperator> operators;
};

Task trivial_task(bool solvable) {
  Task task;
  task.use_metric = true;
  task.variables.push_back(Variable{"var0", -1, {"Atom dummy(val1)", "Atom dummy(val2)"}});
  task.initial_state = {0};
  task.goal = {Fact{0, solvable ? 0 : 1}};
  return task;
}

class Translator {
 public:
  Translator(const lifted::Task& task, ground::Grounding& g, ResourceLimits& limits)
      : task_(task), g_(g), limits_(limits) {}

  // Builds variables from the chosen groups; returns false with a reason when the task is
  // found unsolvable.
  bool build(const std::vector<std::vector<int>>& invariant_groups, std::string& reason) {
    sort_key_.assign(g_.atoms.size(), {});
    std::vector<std::vector<int>> groups = invariant_groups;
    for (auto& group : groups) sort_group(group);
    std::sort(groups.begin(), groups.end(), [&](const auto& a, const auto& b) {
      return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(),
                                          [&](int x, int y) { return atom_less(x, y); });
    });
    // All mutex groups: every invariant group plus singletons of the uncovered atoms.
    std::vector<char> covered(g_.atoms.size(), 0);
    std::vector<std::vector<int>> mutex_groups = groups;
    for (const auto& group : groups)
      for (int atom : group) covered[atom] = 1;
    for (int atom : g_.fluent_atoms)
      if (!covered[atom]) mutex_groups.push_back({atom});
    mutex_of_.assign(g_.atoms.size(), {});
    for (std::size_t m = 0; m < mutex_groups.size(); ++m)
      if (mutex_groups[m].size() >= 2)
        for (int atom : mutex_groups[m]) mutex_of_[atom].push_back(static_cast<int>(m));

    std::vector<std::vector<int>> chosen = choose_groups(groups);
    for (auto& group : chosen) sort_group(group);
    std::sort(chosen.begin(), chosen.end(), [&](const auto& a, const auto& b) {
      return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(),
                                          [&](int x, int y) { return atom_less(x, y); });
    });
    sas_of_.assign(g_.atoms.size(), {-1, -1});
    for (std::size_t v = 0; v < chosen.size(); ++v) {
      std::vector<std::string> names;
      for (std::size_t i = 0; i < chosen[v].size(); ++i) {
        sas_of_[chosen[v][i]] = {static_cast<int>(v), static_cast<int>(i)};
        names.push_back("Atom " + ground::atom_fd_name(task_, g_.atoms, chosen[v][i]));
      }
      names.push_back(chosen[v].size() == 1
                          ? "NegatedAtom " + ground::atom_fd_name(task_, g_.atoms, chosen[v][0])
                          : std::string(kNoneOfThose));
      fd_.values.push_back(std::move(names));
      std::vector<int> atoms(chosen[v].begin(), chosen[v].end());
      atoms.push_back(chosen[v].size() == 1 ? chosen[v][0] : -1);
      fd_.value_atom.push_back(std::move(atoms));
      bool kept = false;
      for (int atom : chosen[v]) kept = kept || task_.is_kept_static[g_.atoms.pred(atom)];
      fd_.keep.push_back(kept ? 1 : 0);
    }
    num_groups_ = static_cast<long long>(mutex_groups.size());
    for (const auto& group : mutex_groups) {
      std::vector<Pair> facts;
      for (int atom : group)
        if (sas_of_[atom].first >= 0) facts.push_back(sas_of_[atom]);
      fd_.mutexes.push_back(std::move(facts));
    }
    // Initial state: closed world, "none" by default.
    fd_.init.resize(chosen.size());
    for (std::size_t v = 0; v < chosen.size(); ++v)
      fd_.init[v] = static_cast<int>(chosen[v].size());
    for (int atom = 0; atom < static_cast<int>(g_.in_init.size()); ++atom)
      if (g_.in_init[atom] && sas_of_[atom].first >= 0)
        fd_.init[sas_of_[atom].first] = sas_of_[atom].second;

    std::vector<CondDict> goal;
    if (!translate_conditions(g_.goal, goal)) {
      reason = "goal violates a mutex";
      return false;
    }
    if (goal.size() != 1)
      throw UnsupportedError(
          "a negative goal on a variable with more than two values is not supported");
    fd_.goal = goal[0];
    for (std::size_t o = 0; o < g_.operators.size(); ++o) {
      if ((o & 255) == 0) check_limits();
      translate_operator(g_.operators[o]);
    }
    return true;
  }

  FdTask& fd() { return fd_; }
  long long num_mutex_groups() const { return num_groups_; }

 private:
  void check_limits() {
    const LimitHit hit = limits_.check();
    if (hit == LimitHit::Time) throw Error(ExitCode::OutOfTime, "translation: time limit reached");
    if (hit == LimitHit::Memory)
      throw Error(ExitCode::OutOfMemory, "translation: memory limit reached");
  }

  // Fast Downward sorts atoms by predicate name, then argument names.
  bool atom_less(int a, int b) const {
    const int pa = g_.atoms.pred(a), pb = g_.atoms.pred(b);
    if (pa != pb) return task_.predicate_names[pa] < task_.predicate_names[pb];
    const int* x = g_.atoms.args(a);
    const int* y = g_.atoms.args(b);
    for (int i = 0; i < g_.atoms.arity_of(pa); ++i)
      if (x[i] != y[i]) return task_.object_names[x[i]] < task_.object_names[y[i]];
    return false;
  }

  void sort_group(std::vector<int>& group) const {
    std::sort(group.begin(), group.end(), [&](int x, int y) { return atom_less(x, y); });
  }

  // Greedy cover: repeatedly the group with most uncovered atoms (ties: the last one
  // queued, as Fast Downward's queue), its atoms removed from all others; the atoms left
  // become binary variables.
  std::vector<std::vector<int>> choose_groups(const std::vector<std::vector<int>>& groups) {
    std::vector<std::vector<int>> live = groups;
    std::vector<std::vector<int>> groups_of(g_.atoms.size());
    std::size_t max_size = 0;
    for (std::size_t i = 0; i < live.size(); ++i) {
      for (int atom : live[i]) groups_of[atom].push_back(static_cast<int>(i));
      max_size = std::max(max_size, live[i].size());
    }
    std::vector<std::vector<int>> by_size(max_size + 1);
    for (std::size_t i = 0; i < live.size(); ++i)
      by_size[live[i].size()].push_back(static_cast<int>(i));
    std::vector<char> removed(g_.atoms.size(), 0);
    std::vector<std::size_t> size(live.size());
    for (std::size_t i = 0; i < live.size(); ++i) size[i] = live[i].size();
    std::vector<std::vector<int>> result;
    while (max_size > 1) {
      auto& bucket = by_size[max_size];
      if (bucket.empty()) {
        --max_size;
        continue;
      }
      const int candidate = bucket.back();
      bucket.pop_back();
      if (size[candidate] != max_size) {
        by_size[size[candidate]].push_back(candidate);
        continue;
      }
      std::vector<int> group;
      for (int atom : live[candidate])
        if (!removed[atom]) group.push_back(atom);
      for (int atom : group) {
        removed[atom] = 1;
        for (int other : groups_of[atom]) --size[other];
      }
      result.push_back(std::move(group));
    }
    for (int atom : g_.fluent_atoms)
      if (!removed[atom]) result.push_back({atom});
    // Atoms of the chosen groups that are not reachable stay in their group (as in FD).
    return result;
  }

  int range(int var) const { return static_cast<int>(fd_.values[var].size()); }

  // Fast Downward's translate_strips_conditions: false when the literals violate a mutex
  // or contradict; a negative literal on a many-valued variable is multiplied out.
  bool translate_conditions(const std::vector<int>& lits, std::vector<CondDict>& out) {
    out.clear();
    if (lits.empty()) {
      out.emplace_back();
      return true;
    }
    mutex_seen_.clear();
    for (int lit : lits) {
      if (lit_negated(lit)) continue;
      const int atom = lit_atom(lit);
      for (int m : mutex_of_[atom]) {
        for (const Pair& p : mutex_seen_)
          if (p.first == m && p.second != atom) return false;
        mutex_seen_.emplace_back(m, atom);
      }
    }
    struct VarValues {
      int var;
      std::vector<int> values;
    };
    std::vector<VarValues> cond;
    auto find = [&](int var) -> VarValues* {
      for (VarValues& vv : cond)
        if (vv.var == var) return &vv;
      return nullptr;
    };
    for (int lit : lits) {
      if (lit_negated(lit)) continue;
      const auto [var, val] = sas_of_[lit_atom(lit)];
      if (var < 0) continue;
      if (VarValues* vv = find(var)) {
        if (vv->values.size() != 1 || vv->values[0] != val) return false;
      } else {
        cond.push_back({var, {val}});
      }
    }
    for (int lit : lits) {
      if (!lit_negated(lit)) continue;
      const auto [var, val] = sas_of_[lit_atom(lit)];
      if (var < 0) continue;
      if (VarValues* vv = find(var)) {
        std::erase(vv->values, val);
        if (vv->values.empty()) return false;
      } else {
        VarValues nv{var, {}};
        for (int v = 0; v < range(var); ++v)
          if (v != val) nv.values.push_back(v);
        cond.push_back(std::move(nv));
      }
    }
    std::stable_sort(cond.begin(), cond.end(), [](const VarValues& a, const VarValues& b) {
      return a.values.size() < b.values.size();
    });
    out.emplace_back();
    for (const VarValues& vv : cond) {
      if (vv.values.size() == 1) {
        for (CondDict& c : out) c.emplace_back(vv.var, vv.values[0]);
        continue;
      }
      std::vector<CondDict> next;
      for (const CondDict& c : out)
        for (int val : vv.values) {
          CondDict copy = c;
          copy.emplace_back(vv.var, val);
          next.push_back(std::move(copy));
        }
      out = std::move(next);
    }
    for (CondDict& c : out) std::sort(c.begin(), c.end());
    return true;
  }

  static const int* lookup(const CondDict& c, int var) {
    for (const Pair& p : c)
      if (p.first == var) return &p.second;
    return nullptr;
  }

  void translate_operator(const ground::Operator& op) {
    std::vector<CondDict> conditions;
    if (!translate_conditions(op.precondition, conditions)) return;
    std::vector<CondDict> invariants(1);
    if (op.snap == lifted::Snap::End && !translate_conditions(op.invariant, invariants)) return;
    for (const CondDict& invariant : invariants) {
      invariant_ = &invariant;
      for (const CondDict& condition : conditions) translate_operator_aux(op, condition);
    }
  }

  void translate_operator_aux(const ground::Operator& op, const CondDict& condition) {
    // var -> (value -> conditions), in order of first appearance
    std::vector<std::pair<int, std::vector<std::pair<int, std::vector<CondDict>>>>> effects;
    auto slot = [&](int var, int val) -> std::vector<CondDict>& {
      auto vit = std::find_if(effects.begin(), effects.end(),
                              [&](const auto& e) { return e.first == var; });
      if (vit == effects.end()) {
        effects.emplace_back(var, std::vector<std::pair<int, std::vector<CondDict>>>{});
        vit = effects.end() - 1;
      }
      auto& vals = vit->second;
      auto it =
          std::find_if(vals.begin(), vals.end(), [&](const auto& e) { return e.first == val; });
      if (it == vals.end()) {
        vals.emplace_back(val, std::vector<CondDict>{});
        it = vals.end() - 1;
      }
      return it->second;
    };
    std::vector<std::pair<int, std::vector<const std::vector<int>*>>>
        add_conds;  // var -> STRIPS conditions
    std::vector<CondDict> list;
    for (const ground::Effect& e : op.adds) {
      if (!translate_conditions(e.condition, list)) continue;
      const auto [var, val] = sas_of_[e.atom];
      if (var < 0) continue;
      auto& target = slot(var, val);
      target.insert(target.end(), list.begin(), list.end());
      auto it = std::find_if(add_conds.begin(), add_conds.end(),
                             [v = var](const auto& a) { return a.first == v; });
      if (it == add_conds.end()) {
        add_conds.emplace_back(var, std::vector<const std::vector<int>*>{});
        it = add_conds.end() - 1;
      }
      it->second.push_back(&e.condition);
    }
    std::vector<std::pair<int, std::vector<std::pair<int, std::vector<CondDict>>>>> dels;
    for (const ground::Effect& e : op.dels) {
      if (!translate_conditions(e.condition, list)) continue;
      const auto [var, val] = sas_of_[e.atom];
      if (var < 0) continue;
      auto vit =
          std::find_if(dels.begin(), dels.end(), [v = var](const auto& d) { return d.first == v; });
      if (vit == dels.end()) {
        dels.emplace_back(var, std::vector<std::pair<int, std::vector<CondDict>>>{});
        vit = dels.end() - 1;
      }
      auto it = std::find_if(vit->second.begin(), vit->second.end(),
                             [v = val](const auto& d) { return d.first == v; });
      if (it == vit->second.end()) {
        vit->second.emplace_back(val, std::vector<CondDict>{});
        it = vit->second.end() - 1;
      }
      it->second.insert(it->second.end(), list.begin(), list.end());
    }
    for (auto& [var, by_val] : dels) {
      std::vector<const std::vector<int>*> adds_here;
      for (auto& a : add_conds)
        if (a.first == var) adds_here = a.second;
      std::vector<CondDict> no_add;
      if (!negate_conditions(adds_here, no_add)) continue;  // some add always fires
      const int none = range(var) - 1;
      for (auto& [val, conds] : by_val)
        for (CondDict cond : conds) {
          if (const int* v = lookup(cond, var)) {
            if (*v != val) continue;
          } else {
            cond.emplace_back(var, val);
            std::sort(cond.begin(), cond.end());
          }
          for (const CondDict& extra : no_add) {
            CondDict merged = cond;
            bool ok = true;
            for (const Pair& p : extra) {
              if (const int* v = lookup(merged, p.first)) {
                if (*v != p.second) {
                  ok = false;
                  break;
                }
              } else {
                merged.push_back(p);
              }
            }
            if (!ok) continue;
            std::sort(merged.begin(), merged.end());
            slot(var, none).push_back(std::move(merged));
          }
        }
    }
    build_operator(op, condition, effects);
  }

  // The negation of "some add effect on this variable fires" (a DNF of conditions), in
  // finite-domain form; false when an add effect is unconditional.
  bool negate_conditions(const std::vector<const std::vector<int>*>& conds,
                         std::vector<CondDict>& out) {
    out.clear();
    for (const auto* c : conds)
      if (c->empty()) return false;
    std::vector<std::size_t> choice(conds.size(), 0);
    std::vector<CondDict> part;
    std::vector<int> lits;
    while (true) {
      lits.clear();
      for (std::size_t i = 0; i < conds.size(); ++i) lits.push_back((*conds[i])[choice[i]] ^ 1);
      std::sort(lits.begin(), lits.end());
      lits.erase(std::unique(lits.begin(), lits.end()), lits.end());
      bool contradiction = false;
      for (std::size_t i = 0; i + 1 < lits.size(); ++i)
        if ((lits[i] ^ 1) == lits[i + 1]) contradiction = true;
      if (!contradiction && translate_conditions(lits, part))
        out.insert(out.end(), part.begin(), part.end());
      std::size_t i = 0;
      while (i < conds.size() && ++choice[i] == conds[i]->size()) choice[i++] = 0;
      if (i == conds.size()) break;
      if (out.size() > 100000)
        throw UnsupportedError("conditional effects too complex to translate");
    }
    return !out.empty();
  }

  void build_operator(
      const ground::Operator& op, const CondDict& condition_in,
      std::vector<std::pair<int, std::vector<std::pair<int, std::vector<CondDict>>>>>& effects) {
    CondDict condition = condition_in;
    const CondDict prevail_and_pre = condition_in;
    FdOperator out;
    for (auto& [var, by_val] : effects) {
      const int* orig = lookup(condition, var);
      const int pre = orig ? *orig : -1;
      bool added = false;
      for (auto& [post, conds] : by_val) {
        if (pre == post) continue;
        std::vector<CondDict> lists = conds;
        if (range(var) == 2) {
          const Pair dual{var, 1 - post};
          bool any_empty = false;
          for (CondDict& c : lists) {
            std::erase(c, dual);
            any_empty = any_empty || c.empty();
          }
          if (any_empty) lists = {CondDict{}};
        }
        for (const CondDict& c : lists) {
          CondDict filtered;
          bool contradicts = false;
          for (const Pair& p : c) {
            if (const int* v = lookup(prevail_and_pre, p.first)) {
              if (*v != p.second) {
                contradicts = true;
                break;
              }
            } else {
              filtered.push_back(p);
            }
          }
          if (contradicts) continue;
          out.pre_post.push_back(PrePost{var, pre, post, std::move(filtered)});
          added = true;
        }
      }
      if (added) std::erase_if(condition, [v = var](const Pair& p) { return p.first == v; });
    }
    if (out.pre_post.empty() && op.snap == lifted::Snap::None) {
      ++noop_operators_;
      return;
    }
    out.snap = op.snap;
    out.instance = op.instance;
    out.duration = op.duration;
    if (op.snap == lifted::Snap::End) out.invariant = *invariant_;
    out.name = op.name;
    out.prevail = std::move(condition);
    out.cost = op.cost;
    out.static_true = op.static_true;
    out.static_false = op.static_false;
    fd_.operators.push_back(std::move(out));
  }

  const lifted::Task& task_;
  ground::Grounding& g_;
  ResourceLimits& limits_;
  FdTask fd_;
  std::vector<std::vector<int>> sort_key_;
  std::vector<std::vector<int>> mutex_of_;
  std::vector<Pair> sas_of_;
  std::vector<Pair> mutex_seen_;
  const CondDict* invariant_ = nullptr;  // of the end snap being translated
  long long num_groups_ = 0;

 public:
  long long noop_operators_ = 0;
};

// Fast Downward's filter_unreachable_propositions: values not reachable in their domain
// transition graph are removed, variables left with one value disappear, operators that
// need a removed value are dropped. Returns false when the goal becomes impossible.
// The constant values are remembered: `constant_atoms` gets the ground atoms of constant
// "Atom" values, and each operator the atoms its dropped conditions relied on.
bool remove_unreachable_values(FdTask& t, std::vector<int>& constant_atoms) {
  const int n = static_cast<int>(t.values.size());
  std::vector<std::vector<std::vector<int>>> arcs(n);
  std::vector<std::vector<char>> reach(n);
  for (int v = 0; v < n; ++v) {
    arcs[v].resize(t.values[v].size());
    reach[v].assign(t.values[v].size(), 0);
  }
  for (const FdOperator& op : t.operators)
    for (const PrePost& pp : op.pre_post) {
      if (pp.pre == -1)
        reach[pp.var][pp.post] = 1;
      else
        arcs[pp.var][pp.pre].push_back(pp.post);
    }
  constexpr int kFalse = -3, kTrue = -2;  // distinct from -1 ("no precondition")
  std::vector<int> new_var(n, -1);
  std::vector<std::vector<int>> new_val(n);
  FdTask out;
  for (int v = 0; v < n; ++v) {
    std::vector<char>& r = reach[v];
    if (t.keep[v]) {
      std::fill(r.begin(), r.end(), 1);
    } else {
      r[t.init[v]] = 1;
      std::vector<int> stack;
      for (std::size_t i = 0; i < r.size(); ++i)
        if (r[i]) stack.push_back(static_cast<int>(i));
      while (!stack.empty()) {
        const int x = stack.back();
        stack.pop_back();
        for (int y : arcs[v][x])
          if (!r[y]) {
            r[y] = 1;
            stack.push_back(y);
          }
      }
    }
    const int count = static_cast<int>(std::count(r.begin(), r.end(), 1));
    new_val[v].assign(r.size(), kFalse);
    if (count == 1) {
      new_val[v][t.init[v]] = kTrue;
      const std::string& name = t.values[v][t.init[v]];
      if (name.rfind("Atom ", 0) == 0) constant_atoms.push_back(t.value_atom[v][t.init[v]]);
      continue;
    }
    new_var[v] = static_cast<int>(out.values.size());
    std::vector<std::string> names;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (r[i]) {
        new_val[v][i] = static_cast<int>(names.size());
        names.push_back(t.values[v][i]);
      }
    out.values.push_back(std::move(names));
    std::vector<int> atoms;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (r[i]) atoms.push_back(t.value_atom[v][i]);
    out.value_atom.push_back(std::move(atoms));
    out.keep.push_back(t.keep[v]);
    out.init.push_back(new_val[v][t.init[v]]);
  }
  // Translates pairs in place; false when one is always false. A condition on a constant
  // value is dropped and, for an operator, remembered as the atom it relied on.
  auto translate = [&](CondDict& pairs, FdOperator* relying) {
    CondDict result;
    for (const Pair& p : pairs) {
      const int val = new_val[p.first][p.second];
      if (val == kFalse) return false;
      if (val != kTrue) {
        result.emplace_back(new_var[p.first], val);
      } else if (relying != nullptr) {
        const std::string& name = t.values[p.first][p.second];
        const int atom = t.value_atom[p.first][p.second];
        if (name.rfind("Atom ", 0) == 0)
          relying->static_true.push_back(atom);
        else if (name.rfind("NegatedAtom ", 0) == 0)
          relying->static_false.push_back(value_name_to_pddl("Atom " + name.substr(12)));
      }
    }
    pairs = std::move(result);
    return true;
  };
  for (auto& group : t.mutexes) {
    std::vector<Pair> facts;
    for (const Pair& p : group) {
      const int val = new_val[p.first][p.second];
      if (val >= 0) facts.emplace_back(new_var[p.first], val);
    }
    if (facts.size() >= 2) out.mutexes.push_back(std::move(facts));
  }
  out.goal = t.goal;
  if (!translate(out.goal, nullptr)) return false;
  for (FdOperator& op : t.operators) {
    if (!translate(op.prevail, &op)) continue;
    if (!translate(op.invariant, &op)) continue;  // an over-all on an unreachable value
    std::vector<PrePost> kept;
    bool impossible = false;
    for (PrePost& pp : op.pre_post) {
      const int post = new_val[pp.var][pp.post];
      const int pre = pp.pre == -1 ? -1 : new_val[pp.var][pp.pre];
      if (pre == kFalse) {
        impossible = true;
        break;
      }
      if (pre == kTrue) {
        CondDict constant{{pp.var, pp.pre}};
        translate(constant, &op);
      }
      if (!translate(pp.cond, &op)) continue;       // effect can never fire
      if (pre == kTrue || post == kTrue) continue;  // changes nothing
      kept.push_back(PrePost{new_var[pp.var], pre, post, std::move(pp.cond)});
    }
    if (impossible || (kept.empty() && op.snap == lifted::Snap::None)) continue;
    op.pre_post = std::move(kept);
    out.operators.push_back(std::move(op));
  }
  t = std::move(out);
  return true;
}

// Fast Downward's causal-graph relevance: only variables that are the goal's ancestors in
// the causal graph are kept (and the kept-static ones); operators left without effects go.
// The atoms of the dropped variables go to `irrelevant_atoms`.
// The snaps of a durative action count as one operator here: what its start, its end or its
// over-all condition reads is a source of what either of them changes (a variable read only
// by an over-all condition is relevant when the action is).
void remove_irrelevant_variables(FdTask& t, std::vector<std::string>& irrelevant_atoms) {
  const int n = static_cast<int>(t.values.size());
  std::vector<std::vector<int>> preds(n);
  std::unordered_map<int, std::vector<int>> instance_sources;
  for (const FdOperator& op : t.operators) {
    std::vector<int> sources;
    for (const Pair& p : op.prevail) sources.push_back(p.first);
    for (const PrePost& pp : op.pre_post)
      if (pp.pre != -1) sources.push_back(pp.var);
    for (const Pair& p : op.invariant) sources.push_back(p.first);
    if (op.snap != lifted::Snap::None) {
      auto& all = instance_sources[op.instance];
      all.insert(all.end(), sources.begin(), sources.end());
      continue;
    }
    for (const PrePost& pp : op.pre_post) {
      for (int s : sources)
        if (s != pp.var) preds[pp.var].push_back(s);
      for (const Pair& c : pp.cond)
        if (c.first != pp.var) preds[pp.var].push_back(c.first);
    }
  }
  for (const FdOperator& op : t.operators) {
    if (op.snap == lifted::Snap::None) continue;
    const std::vector<int>& sources = instance_sources[op.instance];
    for (const PrePost& pp : op.pre_post) {
      for (int s : sources)
        if (s != pp.var) preds[pp.var].push_back(s);
      for (const Pair& c : pp.cond)
        if (c.first != pp.var) preds[pp.var].push_back(c.first);
    }
  }
  std::vector<char> necessary(n, 0);
  std::vector<int> stack;
  for (const Pair& g : t.goal) stack.push_back(g.first);
  for (int v = 0; v < n; ++v)
    if (t.keep[v]) stack.push_back(v);
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (necessary[v]) continue;
    necessary[v] = 1;
    for (int p : preds[v])
      if (!necessary[p]) stack.push_back(p);
  }
  std::vector<int> new_var(n, -1);
  FdTask out;
  for (int v = 0; v < n; ++v) {
    if (!necessary[v]) {
      for (const std::string& name : t.values[v])
        if (name.rfind("Atom ", 0) == 0) irrelevant_atoms.push_back(value_name_to_pddl(name));
      continue;
    }
    new_var[v] = static_cast<int>(out.values.size());
    out.values.push_back(std::move(t.values[v]));
    out.value_atom.push_back(std::move(t.value_atom[v]));
    out.keep.push_back(t.keep[v]);
    out.init.push_back(t.init[v]);
  }
  auto remap = [&](const CondDict& pairs) {
    CondDict result;
    for (const Pair& p : pairs)
      if (new_var[p.first] >= 0) result.emplace_back(new_var[p.first], p.second);
    return result;
  };
  out.goal = remap(t.goal);
  for (const auto& group : t.mutexes) {
    std::vector<Pair> facts = remap(group);
    bool several_vars = false;
    for (const Pair& p : facts) several_vars = several_vars || p.first != facts[0].first;
    if (!facts.empty() && several_vars) out.mutexes.push_back(std::move(facts));
  }
  // A durative action stays when one of its snaps still changes something.
  std::unordered_map<int, char> live;
  for (const FdOperator& op : t.operators)
    if (op.snap != lifted::Snap::None)
      for (const PrePost& pp : op.pre_post)
        if (new_var[pp.var] >= 0) live[op.instance] = 1;
  for (FdOperator& op : t.operators) {
    std::vector<PrePost> kept;
    for (PrePost& pp : op.pre_post)
      if (new_var[pp.var] >= 0)
        kept.push_back(PrePost{new_var[pp.var], pp.pre, pp.post, remap(pp.cond)});
    if (kept.empty() && (op.snap == lifted::Snap::None || !live.count(op.instance))) continue;
    op.pre_post = std::move(kept);
    op.prevail = remap(op.prevail);
    op.invariant = remap(op.invariant);
    out.operators.push_back(std::move(op));
  }
  t = std::move(out);
}

// A durative action needs both its snaps: one whose start or end was simplified away (its
// condition can never hold) goes whole.
void drop_unpaired_snaps(FdTask& t) {
  std::unordered_map<int, int> has;  // instance -> 1 start, 2 end
  for (const FdOperator& op : t.operators)
    if (op.snap != lifted::Snap::None) has[op.instance] |= op.snap == lifted::Snap::Start ? 1 : 2;
  std::erase_if(t.operators, [&](const FdOperator& op) {
    return op.snap != lifted::Snap::None && has[op.instance] != 3;
  });
}

// `static_index`: ground atom id -> index into the task's static_atoms (-1: none).
Task to_task(FdTask& t, bool use_metric, const std::vector<int>& static_index,
             std::vector<std::string>& static_false_atoms,
             std::vector<detail::SnapOperator>& snaps) {
  std::unordered_map<std::string, int> false_index;
  for (std::size_t i = 0; i < static_false_atoms.size(); ++i)
    false_index.emplace(static_false_atoms[i], static_cast<int>(i));
  Task task;
  task.use_metric = use_metric;
  for (std::size_t v = 0; v < t.values.size(); ++v)
    task.variables.push_back(Variable{fmt::format("var{}", v), -1, std::move(t.values[v])});
  for (auto& group : t.mutexes) {
    MutexGroup mg;
    for (const Pair& p : group) mg.facts.push_back(Fact{p.first, p.second});
    task.mutex_groups.push_back(std::move(mg));
  }
  task.initial_state = t.init;
  for (const Pair& p : t.goal) task.goal.push_back(Fact{p.first, p.second});
  std::sort(task.goal.begin(), task.goal.end());
  task.operators.reserve(t.operators.size());
  for (FdOperator& op : t.operators) {
    Operator o;
    o.name = std::move(op.name);
    o.cost = op.cost;
    for (int atom : op.static_true)
      if (static_index[atom] >= 0) o.static_true.push_back(static_index[atom]);
    for (const std::string& atom : op.static_false) {
      auto [it, fresh] = false_index.emplace(atom, static_cast<int>(static_false_atoms.size()));
      if (fresh) static_false_atoms.push_back(atom);
      o.static_false.push_back(it->second);
    }
    for (auto* list : {&o.static_true, &o.static_false}) {
      std::sort(list->begin(), list->end());
      list->erase(std::unique(list->begin(), list->end()), list->end());
    }
    for (const Pair& p : op.prevail) o.preconditions.push_back(Fact{p.first, p.second});
    for (const PrePost& pp : op.pre_post) {
      if (pp.pre != -1 && std::none_of(o.preconditions.begin(), o.preconditions.end(),
                                       [&](const Fact& f) { return f.var == pp.var; }))
        o.preconditions.push_back(Fact{pp.var, pp.pre});
      Effect e;
      e.var = pp.var;
      e.value = pp.post;
      for (const Pair& c : pp.cond) e.conditions.push_back(Fact{c.first, c.second});
      o.effects.push_back(std::move(e));
    }
    std::sort(o.preconditions.begin(), o.preconditions.end());
    std::stable_sort(o.effects.begin(), o.effects.end(), [](const Effect& a, const Effect& b) {
      if (a.var != b.var) return a.var < b.var;
      return a.conditions < b.conditions;
    });
    task.operators.push_back(std::move(o));
    detail::SnapOperator& snap = snaps.emplace_back();
    snap.snap = op.snap;
    snap.instance = op.instance;
    snap.duration = op.duration;
    for (const Pair& p : op.invariant) snap.over_all.push_back(Fact{p.first, p.second});
  }
  return task;
}

}  // namespace

TranslationResult translate(const pddl::Domain& domain, const pddl::Problem& problem,
                            const TranslateOptions& options, ResourceLimits& limits) {
  if (!domain.durative_actions.empty()) {
    const pddl::DurativeAction& first = domain.durative_actions.front();
    const SourceLocation where{domain.file, first.location.line, first.location.column};
    throw UnsupportedError(render_diagnostic(
        where, fmt::format("durative action '{}': this reads classical tasks only (mars check, "
                           "translate, validate and plan read durative actions)",
                           first.name)));
  }
  Timer timer;
  const lifted::Task lifted = lifted::normalize(domain, problem, options);
  return detail::translate_lifted(lifted, timer.seconds(), limits).result;
}

namespace detail {

LiftedTranslation translate_lifted(const lifted::Task& lifted, double normalize_seconds,
                                   ResourceLimits& limits) {
  LiftedTranslation out;
  TranslationResult& result = out.result;
  Timer timer;
  auto phase = [&](const char* name) {
    result.figures.phases.push_back(PhaseTime{name, timer.seconds()});
    timer.reset();
  };
  auto unsolvable = [&](const std::string& reason) {
    result.task = trivial_task(false);
    result.proven_unsolvable = true;
    result.unsolvable_reason = reason;
    result.figures.variables = 1;
    out.snaps.assign(result.task.operators.size(), {});
    return out;
  };

  result.figures.phases.push_back(PhaseTime{"normalize", normalize_seconds});
  ground::Grounding g = ground::ground(lifted, limits);
  result.figures.reachable_atoms = static_cast<long long>(g.fluent_atoms.size());
  result.figures.reachable_actions = g.reachable_actions;
  phase("ground");
  if (!g.goal_reachable) return unsolvable("no relaxed solution");

  invariants::Result inv = invariants::find_mutex_groups(lifted, g, limits);
  result.figures.invariant_candidates = inv.candidates;
  result.figures.invariants = static_cast<long long>(inv.invariants.size());
  phase("invariants");

  Translator translator(lifted, g, limits);
  std::string reason;
  if (!translator.build(inv.groups, reason)) return unsolvable(reason);
  FdTask& fd = translator.fd();
  result.figures.contradictory_actions = g.contradictory_actions;
  result.figures.noop_operators = translator.noop_operators_;
  phase("variables+operators");
  verbose(
      "translate: {} ground operators ({} with contradictory preconditions dropped), {} SAS+ "
      "operators before simplification",
      g.operators.size(), g.contradictory_actions, fd.operators.size());

  std::vector<int> constant_atoms;
  if (!remove_unreachable_values(fd, constant_atoms))
    return unsolvable("simplified to a trivially false goal");
  verbose("translate: {} operators after removing unreachable values", fd.operators.size());
  std::vector<std::string> irrelevant_atoms;
  remove_irrelevant_variables(fd, irrelevant_atoms);
  drop_unpaired_snaps(fd);
  // Static atoms compiled away: those of static predicates, and the values that turned out
  // constant; operators refer to them by index.
  std::vector<std::string> static_atoms;
  std::vector<int> static_index(g.atoms.size(), -1);
  auto add_static = [&](int id) {
    if (id < 0 || static_index[id] >= 0) return;
    static_index[id] = static_cast<int>(static_atoms.size());
    static_atoms.push_back(ground::atom_pddl_name(lifted, g.atoms, id));
  };
  std::vector<int> args;
  for (const lifted::Atom& atom : lifted.init) {
    if (lifted.is_fluent[atom.pred] || lifted.is_type_predicate[atom.pred]) continue;
    args.clear();
    for (const lifted::Term& t : atom.args) args.push_back(t.id);
    add_static(g.atoms.find(atom.pred, args.data()));
  }
  for (int id : constant_atoms) add_static(id);
  std::vector<std::string> static_false_atoms;
  if (fd.goal.empty()) {
    result.task = trivial_task(true);
    out.snaps.assign(result.task.operators.size(), {});
  } else {
    result.task = to_task(fd, lifted.use_metric, static_index, static_false_atoms, out.snaps);
  }
  out.instance_name = std::move(g.instance_name);
  result.task.static_atoms = std::move(static_atoms);
  result.task.static_false_atoms = std::move(static_false_atoms);
  result.task.irrelevant_atoms = std::move(irrelevant_atoms);
  for (std::size_t p = 1; p < lifted.predicate_names.size(); ++p)
    if (!lifted.is_fluent[p] && !lifted.is_type_predicate[p])
      result.task.static_predicates.push_back(lifted.predicate_names[p]);
  validate(result.task);
  phase("simplify");
  result.figures.operators = result.task.num_operators();
  result.figures.variables = result.task.num_variables();
  result.figures.mutex_groups = static_cast<long long>(result.task.mutex_groups.size());
  return out;
}

}  // namespace detail

}  // namespace mars::sas
