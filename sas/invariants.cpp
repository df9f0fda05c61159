#include "sas/invariants.h"

#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <map>
#include <set>

#include "core/error.h"

namespace mars::sas::invariants {
namespace {

using ground::lit_of;

constexpr long long kMaxCandidates = 100000;

class Finder {
 public:
  Finder(const lifted::Task& task, ground::Grounding& g, ResourceLimits& limits)
      : task_(task), g_(g), limits_(limits) {
    const int P = g_.num_predicates;
    adders_.resize(P);
    for (std::size_t o = 0; o < g_.operators.size(); ++o) {
      const ground::Operator& op = g_.operators[o];
      int last_pred = -1;
      for (const ground::Effect& e : op.adds) {
        const int pred = g_.atoms.pred(e.atom);
        if (pred == last_pred) continue;
        last_pred = pred;
        if (adders_[pred].empty() || adders_[pred].back() != static_cast<int>(o))
          adders_[pred].push_back(static_cast<int>(o));
      }
    }
    for (auto& list : adders_) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    starts_of_.resize(g_.instance_name.size());
    for (std::size_t o = 0; o < g_.operators.size(); ++o)
      if (g_.operators[o].snap == lifted::Snap::Start)
        starts_of_[g_.operators[o].instance].push_back(static_cast<int>(o));
  }

  Result run() {
    Result result;
    std::deque<Invariant> queue;
    for (int p = 1; p < g_.num_predicates; ++p) {
      if (!task_.is_fluent[p]) continue;
      const int n = task_.predicate_arity[p];
      for (int omitted = -1; omitted < n; ++omitted) {
        Part part{p, {}, omitted};
        for (int i = 0; i < n; ++i)
          if (i != omitted) part.order.push_back(i);
        enqueue(queue, Invariant{{part}});
      }
    }
    while (!queue.empty()) {
      check_limits();
      Invariant inv = std::move(queue.front());
      queue.pop_front();
      ++result.candidates;
      if (balanced(inv, queue)) result.invariants.push_back(std::move(inv));
    }
    for (const Invariant& inv : result.invariants) instantiate(inv, result.groups);
    return result;
  }

 private:
  void check_limits() {
    const LimitHit hit = limits_.check();
    if (hit == LimitHit::Time) throw Error(ExitCode::OutOfTime, "translation: time limit reached");
    if (hit == LimitHit::Memory)
      throw Error(ExitCode::OutOfMemory, "translation: memory limit reached");
  }

  void enqueue(std::deque<Invariant>& queue, Invariant inv) {
    std::sort(inv.parts.begin(), inv.parts.end());
    std::vector<int> key;
    for (const Part& part : inv.parts) {
      key.push_back(part.pred);
      key.push_back(part.omitted);
      key.insert(key.end(), part.order.begin(), part.order.end());
      key.push_back(-2);
    }
    if (!seen_.insert(key).second) return;
    if (static_cast<long long>(seen_.size()) > kMaxCandidates) return;
    queue.push_back(std::move(inv));
  }

  const Part* part_of(const Invariant& inv, int pred) const {
    for (const Part& part : inv.parts)
      if (part.pred == pred) return &part;
    return nullptr;
  }

  // The invariant parameters of a ground atom, written into `key`.
  void key_of(const Part& part, int atom, std::vector<int>& key) const {
    key.clear();
    const int* args = g_.atoms.args(atom);
    for (int pos : part.order) key.push_back(args[pos]);
  }

  static bool holds_in(const std::vector<int>& sorted_lits, int lit) {
    return std::binary_search(sorted_lits.begin(), sorted_lits.end(), lit);
  }

  static bool subset_of(const std::vector<int>& lits, const std::vector<int>& a,
                        const std::vector<int>& b) {
    for (int l : lits)
      if (!holds_in(a, l) && !holds_in(b, l)) return false;
    return true;
  }

  static bool consistent(const std::vector<int>& a, const std::vector<int>& b,
                         const std::vector<int>& c) {
    for (const auto* x : {&a, &b, &c})
      for (int l : *x)
        if (holds_in(a, l ^ 1) || holds_in(b, l ^ 1) || holds_in(c, l ^ 1)) return false;
    return true;
  }

  struct Touch {
    std::vector<int> key;
    int atom;
    const ground::Effect* effect;
  };

  bool balanced(const Invariant& inv, std::deque<Invariant>& queue) {
    std::vector<int> ops;
    for (const Part& part : inv.parts) {
      const auto& list = adders_[part.pred];
      ops.insert(ops.end(), list.begin(), list.end());
    }
    std::sort(ops.begin(), ops.end());
    ops.erase(std::unique(ops.begin(), ops.end()), ops.end());
    std::vector<Touch> adds, dels;
    for (int o : ops) {
      const ground::Operator& op = g_.operators[o];
      adds.clear();
      dels.clear();
      for (const ground::Effect& e : op.adds) {
        const Part* part = part_of(inv, g_.atoms.pred(e.atom));
        if (!part) continue;
        // Adding an atom known to be true changes nothing.
        const int lit = lit_of(e.atom, false);
        if (holds_in(op.precondition, lit) || holds_in(e.condition, lit)) continue;
        Touch t{{}, e.atom, &e};
        key_of(*part, e.atom, t.key);
        adds.push_back(std::move(t));
      }
      if (adds.empty()) continue;
      for (const ground::Effect& e : op.dels) {
        const Part* part = part_of(inv, g_.atoms.pred(e.atom));
        if (!part) continue;
        Touch t{{}, e.atom, &e};
        key_of(*part, e.atom, t.key);
        dels.push_back(std::move(t));
      }
      // Too heavy: two different atoms of one instance may be added together.
      for (std::size_t i = 0; i < adds.size(); ++i)
        for (std::size_t j = i + 1; j < adds.size(); ++j)
          if (adds[i].atom != adds[j].atom && adds[i].key == adds[j].key &&
              consistent(op.precondition, adds[i].effect->condition, adds[j].effect->condition))
            return false;
      for (const Touch& add : adds) {
        bool ok = false;
        for (const Touch& del : dels) {
          if (del.atom == add.atom || del.key != add.key) continue;
          const int was_true = lit_of(del.atom, false);
          if (!holds_in(op.precondition, was_true) && !holds_in(add.effect->condition, was_true))
            continue;
          if (!subset_of(del.effect->condition, op.precondition, add.effect->condition)) continue;
          ok = true;
          break;
        }
        if (!ok && op.snap == lifted::Snap::End) ok = borrowed(inv, op, add.key);
        if (!ok) {
          refine(inv, op, *add.effect, queue);
          return false;
        }
      }
    }
    return true;
  }

  // A durative action whose start takes an atom of the instance `key` away (an atom its
  // start requires and deletes, adding none of the instance) holds that atom's place until
  // its end: counting each running action as an atom of the instances it took one from
  // keeps the count at most one, so the end may add one back without deleting one
  // (navigate: at start (not (at ?r ?from)), at end (at ?r ?to)). Every start of the
  // instance must take one, for the end cannot tell which of them began it.
  bool borrowed(const Invariant& inv, const ground::Operator& end, const std::vector<int>& key) {
    const std::vector<int>& starts = starts_of_[end.instance];
    std::vector<int> other;
    for (int s : starts) {
      const ground::Operator& start = g_.operators[s];
      bool takes = false;
      for (const ground::Effect& e : start.dels) {
        const Part* part = part_of(inv, g_.atoms.pred(e.atom));
        if (!part || !e.condition.empty()) continue;
        key_of(*part, e.atom, other);
        if (other == key && holds_in(start.precondition, lit_of(e.atom, false))) takes = true;
      }
      if (!takes) return false;
      for (const ground::Effect& e : start.adds) {
        const Part* part = part_of(inv, g_.atoms.pred(e.atom));
        if (!part) continue;
        key_of(*part, e.atom, other);
        if (other == key) return false;
      }
    }
    return !starts.empty();
  }

  // New candidates: the invariant plus a part for a predicate the action deletes, matched
  // so that the deleted atom falls into the instance of the unbalanced added atom. For the
  // end of a durative action, the deletes of its start count too (see `borrowed`).
  void refine(const Invariant& inv, const ground::Operator& op, const ground::Effect& add,
              std::deque<Invariant>& queue) {
    const lifted::ActionBranch& branch = task_.actions[op.branch];
    const lifted::Literal& add_lit = branch.effects[add.lifted].literal;
    const Part* part = part_of(inv, add_lit.atom.pred);
    std::vector<lifted::Term> params;
    for (int pos : part->order) params.push_back(add_lit.atom.args[pos]);
    std::vector<const lifted::Effect*> effects;
    for (const lifted::Effect& eff : branch.effects) effects.push_back(&eff);
    if (branch.snap == lifted::Snap::End)
      for (int b : task_.durative[branch.durative].start_branches)
        for (const lifted::Effect& eff : task_.actions[b].effects) effects.push_back(&eff);
    for (const lifted::Effect* effp : effects) {
      const lifted::Effect& eff = *effp;
      if (!eff.literal.negated) continue;
      const lifted::Atom& del = eff.literal.atom;
      if (part_of(inv, del.pred)) continue;
      const int n = static_cast<int>(del.args.size());
      if (n < static_cast<int>(params.size()) || n > static_cast<int>(params.size()) + 1) continue;
      std::vector<int> order(params.size(), -1);
      std::vector<char> used(n, 0);
      match_positions(inv, del, params, 0, order, used, queue);
    }
  }

  void match_positions(const Invariant& inv, const lifted::Atom& del,
                       const std::vector<lifted::Term>& params, std::size_t i,
                       std::vector<int>& order, std::vector<char>& used,
                       std::deque<Invariant>& queue) {
    const int n = static_cast<int>(del.args.size());
    if (i == params.size()) {
      int omitted = -1;
      for (int pos = 0; pos < n; ++pos)
        if (!used[pos]) omitted = pos;
      Invariant refined = inv;
      refined.parts.push_back(Part{del.pred, order, omitted});
      enqueue(queue, std::move(refined));
      return;
    }
    for (int pos = 0; pos < n; ++pos) {
      if (used[pos] || !(del.args[pos] == params[i])) continue;
      used[pos] = 1;
      order[i] = pos;
      match_positions(inv, del, params, i + 1, order, used, queue);
      used[pos] = 0;
    }
  }

  void instantiate(const Invariant& inv, std::vector<std::vector<int>>& out) {
    std::map<std::vector<int>, std::vector<int>> groups;  // key -> atoms
    std::vector<int> key;
    for (int atom : g_.fluent_atoms) {
      const Part* part = part_of(inv, g_.atoms.pred(atom));
      if (!part) continue;
      key_of(*part, atom, key);
      groups[key].push_back(atom);
    }
    for (auto& [k, atoms] : groups) {
      int in_init = 0;
      for (int atom : atoms) in_init += g_.in_init[atom] ? 1 : 0;
      if (in_init != 1) continue;
      // Parts without a counted argument name one atom per instance, reachable or not.
      for (const Part& part : inv.parts) {
        if (part.omitted != -1) continue;
        std::vector<int> args(part.order.size() + 1, 0);
        for (std::size_t i = 0; i < part.order.size(); ++i) args[part.order[i]] = k[i];
        bool inserted = false;
        const int id = g_.atoms.insert(part.pred, args.data(), inserted);
        if (inserted) g_.in_init.push_back(0);
        if (std::find(atoms.begin(), atoms.end(), id) == atoms.end()) atoms.push_back(id);
      }
      out.push_back(std::move(atoms));
    }
  }

  const lifted::Task& task_;
  ground::Grounding& g_;
  ResourceLimits& limits_;
  std::vector<std::vector<int>> adders_;
  std::vector<std::vector<int>> starts_of_;  // instance -> its start snap operators
  std::set<std::vector<int>> seen_;
};

}  // namespace

Result find_mutex_groups(const lifted::Task& task, ground::Grounding& grounding,
                         ResourceLimits& limits) {
  return Finder(task, grounding, limits).run();
}

}  // namespace mars::sas::invariants
