// Grounding: the Datalog-style relaxed exploration reaches exactly the actions and atoms
// that a brute-force grounding (every parameter tuple by type, naive fixpoint) reaches,
// and every benchmark problem translates with Fast Downward's operator and variable counts.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <set>

#include "sas/ground.h"
#include "sas/lifted.h"
#include "sas_helpers.h"
#include "tests/support/test_support.h"

using namespace mars;

namespace {

using GroundAtom = std::vector<int>;  // pred, args...

// Naive relaxed reachability: all parameter tuples, repeated until nothing changes.
struct BruteForce {
  std::set<GroundAtom> atoms;
  std::set<GroundAtom> actions;  // branch, args...
};

bool tuple_limit_ok(const sas::lifted::Task& task) {
  for (const auto& branch : task.actions) {
    double n = 1;
    for (int v : branch.params)
      n *= static_cast<double>(task.type_objects[branch.var_type[v]].size());
    if (n > 200000) return false;
  }
  return true;
}

BruteForce brute_force(const sas::lifted::Task& task) {
  BruteForce out;
  for (const auto& atom : task.init) {
    GroundAtom a{atom.pred};
    for (const auto& t : atom.args) a.push_back(t.id);
    out.atoms.insert(a);
  }
  auto value = [](const sas::lifted::Term& t, const std::vector<int>& b) {
    return t.var ? b[t.id] : t.id;
  };
  auto holds = [&](const std::vector<sas::lifted::Literal>& lits, const std::vector<int>& b) {
    for (const auto& lit : lits) {
      if (lit.atom.pred == sas::lifted::kEquality) {
        const bool eq = value(lit.atom.args[0], b) == value(lit.atom.args[1], b);
        if (eq == lit.negated) return false;
        continue;
      }
      if (lit.negated) continue;  // relaxed: negative conditions ignored
      GroundAtom a{lit.atom.pred};
      for (const auto& t : lit.atom.args) a.push_back(value(t, b));
      if (!out.atoms.count(a)) return false;
    }
    return true;
  };
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t b = 0; b < task.actions.size(); ++b) {
      const auto& branch = task.actions[b];
      std::vector<int> binding(branch.var_type.size(), -1);
      std::function<void(std::size_t, const std::vector<int>&, const std::function<void()>&)> each;
      each = [&](std::size_t i, const std::vector<int>& vars, const std::function<void()>& body) {
        if (i == vars.size()) return body();
        for (int obj : task.type_objects[branch.var_type[vars[i]]]) {
          binding[vars[i]] = obj;
          each(i + 1, vars, body);
        }
        binding[vars[i]] = -1;
      };
      each(0, branch.params, [&] {
        if (!holds(branch.precondition, binding)) return;
        GroundAtom act{static_cast<int>(b)};
        for (int v : branch.params) act.push_back(binding[v]);
        if (out.actions.insert(act).second) changed = true;
        for (const auto& effect : branch.effects) {
          if (effect.literal.negated) continue;
          each(0, effect.vars, [&] {
            if (!holds(effect.condition.literals, binding)) return;
            GroundAtom a{effect.literal.atom.pred};
            for (const auto& t : effect.literal.atom.args) a.push_back(value(t, binding));
            if (out.atoms.insert(a).second) changed = true;
          });
        }
      });
    }
  }
  return out;
}

}  // namespace

TEST_CASE("relaxed exploration matches a brute-force grounding on small problems",
          "[sas][ground][benchmarks]") {
  auto instances = test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmark folder absent: brute-force comparison skipped");
    return;
  }
  int compared = 0;
  for (const auto& inst : instances) {
    if (inst.problem_name != "p01" && inst.problem_name != "p02") continue;
    INFO(inst.domain_name << " " << inst.problem_name);
    pddl::ParsedTask parsed = pddl::load_task(inst.domain.string(), inst.problem.string());
    const sas::lifted::Task lifted = sas::lifted::normalize(parsed.domain, parsed.problem, {});
    if (!tuple_limit_ok(lifted)) continue;
    ResourceLimits limits;
    const sas::ground::Grounding g = sas::ground::ground(lifted, limits);
    std::set<GroundAtom> atoms, actions;
    for (int id = 0; id < g.atoms.size(); ++id) {
      const int pred = g.atoms.pred(id);
      GroundAtom a{pred < g.num_predicates ? pred : pred - g.num_predicates};
      const int* args = g.atoms.args(id);
      a.insert(a.end(), args, args + g.atoms.arity_of(pred));
      (pred < g.num_predicates ? atoms : actions).insert(a);
    }
    const BruteForce brute = brute_force(lifted);
    CHECK(actions.size() == brute.actions.size());
    CHECK(actions == brute.actions);
    CHECK(atoms == brute.atoms);
    CHECK(g.reachable_actions == static_cast<long long>(brute.actions.size()));
    ++compared;
  }
  CHECK(compared >= 15);
}

// miconic-fulladl: Fast Downward compiles its universal preconditions into axioms (derived
// variables) and keeps operators whose preconditions are unsatisfiable, or whose effects
// can never fire, through those axioms; mars has no axioms, expands the quantifiers over
// the objects and drops such operators. There the check is that mars keeps no more
// operators than Fast Downward and at least 60% of them (see bench/README.md).
static bool uses_axioms_in_fd(const std::string& domain) { return domain == "miconic-fulladl"; }

TEST_CASE("every benchmark problem translates with FD's operator and variable counts",
          "[sas][translate][benchmarks][reference]") {
  auto instances = test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmark folder absent: skipped");
    return;
  }
  auto reference = test::reference_rows();
  if (!reference) WARN("reference/fd-lama-first.tsv absent: counts not compared");
  int compared = 0;
  for (const auto& inst : instances) {
    INFO(inst.domain_name << " " << inst.problem_name);
    const sas::TranslationResult result = test::translate_files(inst.domain, inst.problem);
    sas::validate(result.task);
    if (!reference) continue;
    auto it = reference->find({inst.domain_name, inst.problem_name});
    if (it == reference->end()) continue;
    const int ops = result.task.num_operators(), vars = result.task.num_variables();
    const test::ReferenceRow& fd = it->second;
    INFO("mars " << ops << " operators, " << vars << " variables; FD " << fd.sas_operators << ", "
                 << fd.sas_variables);
    CHECK(vars <= fd.sas_variables * 1.10);
    if (uses_axioms_in_fd(inst.domain_name)) {
      CHECK(ops <= fd.sas_operators);
      CHECK(ops >= 0.6 * fd.sas_operators);
    } else {
      CHECK(std::abs(ops - fd.sas_operators) <= 0.02 * fd.sas_operators);
    }
    ++compared;
  }
  if (reference) CHECK(compared >= 100);
}
