#include "reactive/tprime/model_seeds.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "core/error.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/agents/agents.h"
#include "reactive/failures/task_projection.h"

namespace mars::reactive {

namespace {

// Pairs of events met at one step at most: the pairs grow with the square of the events
// that apply, and only the most likely are seeded anyway.
constexpr long long kMaxPairsMetPerStep = 20000;

// An event instance whose result the world allows (reactive/failures/task_projection.h:
// a state of the task, or one that only breaks a static atom), with its probability.
struct Allowed {
  int branch = 0;
  int instance = 0;
  double probability = 0;
};

class StepSeeder {
 public:
  StepSeeder(const GroundModel& ground, const TaskProjection& projection,
             const std::vector<std::vector<int>>& by_schema)
      : ground_(ground), projection_(projection), by_schema_(by_schema) {}

  // Each schema of the model that fires at a tick happens to one of its instances whose
  // result the world allows, drawn uniformly (reactive/control/failure_injector.h).
  std::vector<Allowed> allowed(AtomState& state, const std::vector<int>& base) {
    std::vector<Allowed> out;
    const FailureModel& model = ground_.model();
    for (std::size_t s = 0; s < by_schema_.size(); ++s) {
      const double p = model.events[s].probability;
      if (p <= 0) continue;
      const std::size_t first = out.size();
      for (int k : by_schema_[s]) {
        const int branch = ground_.applicable(ground_.events()[k].branches, state);
        if (branch < 0) continue;
        changes_.clear();
        ground_.apply(branch, state, changes_);
        const Projection r = projection_.project(base, state, changes_);
        GroundModel::undo(state, changes_);
        if (r.kind == Projection::Kind::Outside || r.kind == Projection::Kind::MutexBroken) {
          ++refused_;
          continue;
        }
        out.push_back({branch, k, 0});
      }
      for (std::size_t k = first; k < out.size(); ++k)
        out[k].probability = p / static_cast<double>(out.size() - first);
    }
    return out;
  }
  long long refused() const { return refused_; }

 private:
  const GroundModel& ground_;
  const TaskProjection& projection_;
  const std::vector<std::vector<int>>& by_schema_;
  std::vector<AtomChange> changes_;
  long long refused_ = 0;
};

// The seed of `values`, changed from `base`.
ModelSeed seed_of(int step, std::vector<int> values, const std::vector<int>& base, double p,
                  int label, bool second) {
  ModelSeed seed;
  seed.step = step;
  int changed = 0;
  for (std::size_t v = 0; v < values.size(); ++v) {
    if (values[v] == base[v]) continue;
    if (changed++ == 0) {
      seed.var = static_cast<int>(v);
      seed.value = values[v];
    }
  }
  seed.changed_var = changed == 1 ? seed.var : -1;
  seed.state = std::move(values);
  seed.probability = p;
  seed.label = label;
  seed.second = second;
  return seed;
}

}  // namespace

ModelSeeder::~ModelSeeder() = default;

ModelSeeder::ModelSeeder(const sas::Task& plan_task, const planner::Plan& plan,
                         const sas::PddlText& pddl, std::shared_ptr<const FailureModel> model,
                         ResourceLimits& limits)
    : model_(std::move(model)), ground_(*model_, pddl, limits) {
  AtomState state = ground_.initial_state();
  plan_states_.push_back(state);
  std::vector<AtomChange> changes;
  for (std::size_t i = 0; i < plan.operators.size(); ++i) {
    const std::string action = planner::pddl_action(plan_task.operators[plan.operators[i]].name);
    const std::vector<int>* branches = ground_.action(action);
    const int branch = branches ? ground_.applicable(*branches, state) : -1;
    if (branch < 0)
      throw InputError::in_file(
          pddl.problem_file,
          fmt::format("step {} of the plan, {}, does not run on this PDDL, so the failure "
                      "model cannot be grounded along the plan",
                      i + 1, action));
    changes.clear();
    ground_.apply(branch, state, changes);
    plan_states_.push_back(state);
  }
  const std::vector<char> deleted = ground_.deleted_by_events();
  std::vector<char> relied_on(plan_task.static_atoms.size(), 0);
  for (const sas::Operator& op : plan_task.operators)
    for (int i : op.static_true) relied_on[i] = 1;
  for (std::size_t i = 0; i < plan_task.static_atoms.size(); ++i) {
    const int atom = ground_.atom_id(plan_task.static_atoms[i]);
    if (atom >= 0 && deleted[atom] && relied_on[i]) static_atoms_.push_back(static_cast<int>(i));
  }
}

ModelSeeds ModelSeeder::seeds(const TransitionSystem& ts,
                              const std::vector<std::vector<int>>& plan_states) const {
  const FailureModel& model = *model_;
  const int n = ts.plan_length();
  ModelSeeds out;
  out.no_effect.assign(n, 0);
  FailureFigures& f = out.figures;
  f.model = true;
  f.path = model.path;
  f.event_instances = static_cast<int>(ground_.events().size());
  const TaskProjection projection(ts.task, ground_);
  std::vector<std::vector<int>> by_schema(model.events.size());
  for (std::size_t k = 0; k < ground_.events().size(); ++k)
    by_schema[ground_.events()[k].schema].push_back(static_cast<int>(k));
  StepSeeder step_seeder(ground_, projection, by_schema);
  // In a team, an agent's T' covers the failures of its own steps.
  std::vector<char> own(ts.task.num_operators(), 1);
  if (!ts.options.team.empty()) {
    own.assign(ts.task.num_operators(), 0);
    for (int op : agent_operators(ts.task, ts.options.agent, ts.options.team)) own[op] = 1;
  }
  std::unordered_map<std::string, int> label_index;
  auto label = [&](const std::string& text) {
    auto [it, fresh] = label_index.emplace(text, static_cast<int>(out.labels.size()));
    if (fresh) out.labels.push_back(text);
    return it->second;
  };
  std::vector<ModelSeed> singles, pairs;
  std::vector<AtomChange> first_changes, second_changes, both;
  for (int i = 0; i < n; ++i) {
    const int op = ts.plan.operators[i];
    if (!own[op]) continue;
    const std::vector<int>& base = plan_states[i];
    AtomState state = plan_states_[i];
    if (projection.values_of(state) != base) {
      warning(
          "extend: the PDDL state before step {} does not read as the plan's state s_{}; "
          "the failure model seeds nothing there",
          i + 1, i);
      continue;
    }
    const double no_effect = model.no_effect_of(schema_of(ts.task.operators[op].name));
    out.no_effect[i] = no_effect;
    f.no_effect_mass += no_effect;
    f.mass += no_effect;
    f.covered += no_effect;  // tried again: s_i is on the plan, in T'
    const std::vector<Allowed> firsts = step_seeder.allowed(state, base);
    std::map<std::vector<int>, std::size_t> single_at, pair_at;  // this step's seeds by state
    long long pairs_met = 0;
    for (const Allowed& a : firsts) {
      first_changes.clear();
      ground_.apply(a.branch, state, first_changes);
      const Projection r = projection.project(base, state, first_changes);
      const std::string& first_action = ground_.events()[a.instance].action;
      const bool harmless =
          r.kind == Projection::Kind::Inside && satisfies(r.values, ts.kernels[i]);
      if (harmless) {
        f.harmless += a.probability;
      } else {
        f.mass += a.probability;
        if (r.kind == Projection::Kind::BrokenStatic) {
          f.outside += a.probability;
        } else if (const auto it = single_at.find(r.values); it != single_at.end()) {
          singles[it->second].probability += a.probability;  // another event, the same state
        } else {
          single_at.emplace(r.values, singles.size());
          singles.push_back(seed_of(i, r.values, base, a.probability, label(first_action), false));
        }
      }
      // Then a second event, before the agent has acted (from a state T' can hold).
      if (ts.options.failure_pairs > 0 && r.kind == Projection::Kind::Inside &&
          pairs_met < kMaxPairsMetPerStep) {
        for (const Allowed& b : step_seeder.allowed(state, r.values)) {
          ++pairs_met;
          second_changes.clear();
          ground_.apply(b.branch, state, second_changes);
          both = first_changes;
          both.insert(both.end(), second_changes.begin(), second_changes.end());
          const Projection r2 = projection.project(base, state, both);
          GroundModel::undo(state, second_changes);
          const double p = a.probability * b.probability;
          if (r2.kind == Projection::Kind::Inside && satisfies(r2.values, ts.kernels[i])) continue;
          f.pair_mass += p;
          if (r2.kind != Projection::Kind::Inside || single_at.count(r2.values)) continue;
          if (const auto it = pair_at.find(r2.values); it != pair_at.end()) {
            pairs[it->second].probability += p;
          } else {
            pair_at.emplace(r2.values, pairs.size());
            pairs.push_back(seed_of(i, r2.values, base, p,
                                    label(first_action + " " + ground_.events()[b.instance].action),
                                    true));
          }
        }
      }
      GroundModel::undo(state, first_changes);
    }
    // A pair met before the single seed of the same state: the single seed has it.
    std::erase_if(pairs,
                  [&](const ModelSeed& s) { return s.step == i && single_at.count(s.state); });
  }
  const auto more_likely = [](const ModelSeed& a, const ModelSeed& b) {
    return a.probability > b.probability;
  };
  std::stable_sort(singles.begin(), singles.end(), more_likely);
  std::stable_sort(pairs.begin(), pairs.end(), more_likely);
  if (static_cast<long long>(pairs.size()) > ts.options.failure_pairs)
    pairs.resize(static_cast<std::size_t>(ts.options.failure_pairs));
  f.single_seeds = static_cast<long long>(singles.size());
  f.pair_seeds = static_cast<long long>(pairs.size());
  for (const ModelSeed& s : pairs) f.pair_seeded += s.probability;
  if (step_seeder.refused() > 0)
    verbose(
        "extend: {} event instances not seeded: their result breaks the task's mutex groups "
        "or leaves the task (the simulated world never draws them)",
        step_seeder.refused());
  out.seeds = std::move(singles);
  out.seeds.insert(out.seeds.end(), pairs.begin(), pairs.end());
  return out;
}

void record_model_seeds(TransitionSystem& ts, const ModelSeeds* seeds) {
  const int count = ts.num_states();
  std::vector<int> event(count, -1);
  std::vector<long long> ppt(count, 0);
  std::vector<double> best(count, 0);
  if (seeds) {
    ts.seed_labels = seeds->labels;
    for (const ModelSeed& s : seeds->seeds) {
      const int id = ts.find(s.state);
      // Never tried (a budget ran out), or met first at another step: no seed of this one.
      if (id < 0 || ts.step[id] != s.step) continue;
      ppt[id] += std::llround(s.probability * 1e12);
      if (s.probability > best[id]) {
        best[id] = s.probability;
        event[id] = s.label;
      }
    }
  }
  ts.seed_event.assign(std::move(event));
  ts.seed_ppt.assign(std::move(ppt));
}

void finish_failure_figures(TransitionSystem& ts, const ModelSeeds& seeds) {
  FailureFigures f = seeds.figures;
  for (const ModelSeed& s : seeds.seeds) {
    const int id = ts.find(s.state);
    if (id < 0 || ts.cost_to_go[id] == kNoPath) continue;
    (s.second ? f.pair_covered : f.covered) += s.probability;
  }
  for (std::size_t i = 0; i < seeds.no_effect.size() && i < ts.figures.steps.size(); ++i)
    if (ts.figures.steps[i].no_effect.connected > 0) f.no_effect_around += seeds.no_effect[i];
  ts.figures.failures = f;
}

}  // namespace mars::reactive
