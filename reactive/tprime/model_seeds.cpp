#include "reactive/tprime/model_seeds.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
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

// The seed of `values` at `step`, against the plan's state there.
ModelSeed seed_of(int step, std::vector<int> values, const std::vector<int>& plan_state, double p,
                  int label, bool second) {
  ModelSeed seed;
  seed.step = step;
  int changed = 0;
  for (std::size_t v = 0; v < values.size(); ++v) {
    if (values[v] == plan_state[v]) continue;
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
                         ResourceLimits& limits, std::shared_ptr<const GroundModel> ground)
    : model_(std::move(model)),
      ground_(ground ? std::move(ground)
                     : std::make_shared<const GroundModel>(*model_, pddl, limits)) {
  // From the plan task's own initial state: after a recovery or a delay the plan starts where
  // the world is, not at the problem's initial state (the atoms no variable holds stay the
  // problem's).
  AtomState state = ground_->initial_state();
  TaskProjection(plan_task, *ground_).write(plan_task.initial_state, state);
  plan_states_.push_back(state);
  std::vector<AtomChange> changes;
  for (std::size_t i = 0; i < plan.operators.size(); ++i) {
    const std::string action = planner::pddl_action(plan_task.operators[plan.operators[i]].name);
    const std::vector<int>* branches = ground_->action(action);
    const int branch = branches ? ground_->applicable(*branches, state) : -1;
    if (branch < 0)
      throw InputError::in_file(
          pddl.problem_file,
          fmt::format("step {} of the plan, {}, does not run on this PDDL, so the failure "
                      "model cannot be grounded along the plan",
                      i + 1, action));
    actions_.push_back(*branches);
    changes.clear();
    ground_->apply(branch, state, changes);
    plan_states_.push_back(state);
  }
  const std::vector<char> deleted = ground_->deleted_by_events();
  std::vector<char> relied_on(plan_task.static_atoms.size(), 0);
  for (const sas::Operator& op : plan_task.operators)
    for (int i : op.static_true) relied_on[i] = 1;
  for (std::size_t i = 0; i < plan_task.static_atoms.size(); ++i) {
    const int atom = ground_->atom_id(plan_task.static_atoms[i]);
    if (atom >= 0 && deleted[atom] && relied_on[i]) static_atoms_.push_back(static_cast<int>(i));
  }
}

namespace {

// The seeding of one T': the model's events at every step, each run on to where it shows.
class Seeding {
 public:
  Seeding(const TransitionSystem& ts, const std::vector<std::vector<int>>& plan_states,
          const GroundModel& ground, const std::vector<AtomState>& pddl_states,
          const std::vector<std::vector<int>>& actions, ModelSeeds& out)
      : ts_(ts),
        plan_states_(plan_states),
        ground_(ground),
        pddl_states_(pddl_states),
        actions_(actions),
        projection_(ts.task(), ground),
        out_(out),
        n_(ts.plan_length()) {
    by_schema_.resize(ground.model().events.size());
    for (std::size_t k = 0; k < ground.events().size(); ++k)
      by_schema_[ground.events()[k].schema].push_back(static_cast<int>(k));
    // In a team, an agent's T' holds the failures that show at its own steps (the end of
    // the plan is the lead's, the first of the team).
    own_.assign(n_ + 1, 1);
    if (!ts.options.team.empty()) {
      std::vector<char> mine(ts.task().num_operators(), 0);
      for (int op : agent_operators(ts.task(), ts.options.agent, ts.options.team)) mine[op] = 1;
      for (int i = 0; i < n_; ++i) own_[i] = mine[ts.plan.operators[i]];
      own_[n_] = ts.options.agent == ts.options.team.front();
    }
  }

  bool own(int step) const { return own_[step] != 0; }

  // Each schema that fires at a tick happens to one of its instances whose result the
  // world allows, drawn uniformly (reactive/control/failure_injector.h).
  std::vector<Allowed> allowed(AtomState& state, const std::vector<int>& values) {
    std::vector<Allowed> found;
    const FailureModel& model = ground_.model();
    for (std::size_t s = 0; s < by_schema_.size(); ++s) {
      const double p = model.events[s].probability;
      if (p <= 0) continue;
      const std::size_t first = found.size();
      for (int k : by_schema_[s]) {
        const int branch = ground_.applicable(ground_.events()[k].branches, state);
        if (branch < 0) continue;
        ++work_;
        scratch_.clear();
        ground_.apply(branch, state, scratch_);
        const Projection r = projection_.project(values, state, scratch_);
        GroundModel::undo(state, scratch_);
        if (r.kind == Projection::Kind::Outside || r.kind == Projection::Kind::MutexBroken) {
          ++refused_;
          continue;
        }
        found.push_back({branch, k, 0});
      }
      for (std::size_t k = first; k < found.size(); ++k)
        found[k].probability = p / static_cast<double>(found.size() - first);
    }
    return found;
  }

  // The plan runs on from step `step` while its next action applies, in the SAS+ state (the
  // monitor's check) and in the PDDL (the world's); returns the step it stops at (n: the
  // plan ended). The PDDL changes go to `trail`.
  int run_on(AtomState& state, std::vector<int>& values, int step,
             std::vector<AtomChange>& trail) const {
    for (; step < n_; ++step) {
      const int op = ts_.plan.operators[step];
      if (!planner::is_applicable(ts_.task(), values, op)) break;
      const int branch = ground_.applicable(actions_[step], state);
      if (branch < 0) break;
      ground_.apply(branch, state, trail);
      values = planner::successor(ts_.task(), values, op);
    }
    return step;
  }

  // A failure of probability `p` that shows at `step` in `values`; `broken`: T' cannot
  // hold it.
  void failure(int step, std::vector<int>& values, bool broken, double p, const std::string& label,
               bool second) {
    FailureFigures& f = out_.figures;
    const int at = std::min(step, n_ - 1);  // the plan's end counts as its last step
    if (!own(step) || (pairs_only_ && !second)) return;
    if (second) {
      f.pair_mass += p;
      if (broken || single_at_.count({at, values}) || taken_.count({at, values})) return;
      if (const auto it = pair_at_.find({at, values}); it != pair_at_.end()) {
        pairs_[it->second].probability += p;
        return;
      }
      pair_at_.emplace(std::make_pair(at, values), pairs_.size());
      pairs_.push_back(seed_of(at, values, plan_states_[at], p, label_of(label), true));
      return;
    }
    f.mass += p;
    if (broken) {
      f.outside += p;
      return;
    }
    if (const auto it = single_at_.find({at, values}); it != single_at_.end()) {
      singles_[it->second].probability += p;  // another event, the same state
      return;
    }
    single_at_.emplace(std::make_pair(at, values), singles_.size());
    singles_.push_back(seed_of(at, values, plan_states_[at], p, label_of(label), false));
  }

  // The events of step i: each alone, and with a second one (before the first shows, or
  // at the tick after it shows, before the agent has acted). With `pairs_only` the single
  // events are walked again for their pairs only (recorded by an earlier pass).
  void step(int i, long long pair_budget, bool pairs_only = false) {
    AtomState state = pddl_states_[i];
    const std::vector<int>& base = plan_states_[i];
    long long pairs_met = 0;
    pairs_only_ = pairs_only;
    for (const Allowed& a : allowed(state, base)) {
      if (pairs_only && work_ >= work_cap_) break;
      std::vector<AtomChange> trail;
      ground_.apply(a.branch, state, trail);
      Projection r = projection_.project(base, state, trail);
      const std::string first = event_label(a.instance, i);
      if (r.kind == Projection::Kind::Inside && satisfies(r.values, ts_.kernels[i])) {
        if (own(i) && !pairs_only) out_.figures.harmless += a.probability;
        // Two events of one tick, neither a failure alone.
        if (pair_budget > 0)
          second_events(state, r.values, i, a.probability, first, pairs_met, false);
        GroundModel::undo(state, trail);
        continue;
      }
      const bool broken = r.kind == Projection::Kind::BrokenStatic;
      std::vector<int> values = r.values;
      // Where it shows: the plan runs on from s_i while its next action applies (in the
      // SAS+ state, the monitor's check, and in the PDDL, the world's); a second event may
      // come on the way, or at the tick after it shows.
      for (int k = i;; ++k) {
        const int op = k < n_ ? ts_.plan.operators[k] : -1;
        const int branch = op >= 0 && planner::is_applicable(ts_.task(), values, op)
                               ? ground_.applicable(actions_[k], state)
                               : -1;
        if (branch < 0) {
          failure(k, values, broken, a.probability, first, false);
          if (pair_budget > 0 && !broken)
            second_events(state, values, k, a.probability, first, pairs_met, true);
          break;
        }
        if (pair_budget > 0 && !broken)
          second_events(state, values, k, a.probability, first, pairs_met, false);
        ground_.apply(branch, state, trail);
        values = planner::successor(ts_.task(), values, op);
      }
      GroundModel::undo(state, trail);
    }
  }

  // The second round: T' holds the first round's seeds, their recoveries and costs. Events
  // while the agent follows the recovery from `first` and the plan after it (the agent's
  // queue, `queue`): each runs on along the queue to where it shows. `met` counts what was
  // looked at, up to `cap`.
  void while_recovering(const ModelSeed& first, const std::vector<int>& queue, int recovery_length,
                        int rejoin, long long& met, long long cap) {
    AtomState state = pddl_states_[first.step];
    projection_.write(first.state, state);
    std::vector<int> values = first.state;
    std::vector<AtomChange> trail;
    const std::string label = out_.labels[first.label];  // a copy: labels grow below
    for (std::size_t t = 0; t + 1 < queue.size(); ++t) {
      const int branch = ground_.applicable(branches_of(queue[t]), state);
      if (branch < 0 || !planner::is_applicable(ts_.task(), values, queue[t])) break;
      ground_.apply(branch, state, trail);
      values = planner::successor(ts_.task(), values, queue[t]);
      for (const Allowed& b : allowed(state, values)) {
        if (++met > cap) return;
        std::vector<AtomChange> second;
        ground_.apply(b.branch, state, second);
        const Projection r = projection_.project(values, state, second);
        std::vector<int> after = r.values;
        std::size_t u = t + 1;
        for (; u < queue.size(); ++u) {
          const int next = ground_.applicable(branches_of(queue[u]), state);
          if (next < 0 || !planner::is_applicable(ts_.task(), after, queue[u])) break;
          ground_.apply(next, state, second);
          after = planner::successor(ts_.task(), after, queue[u]);
        }
        GroundModel::undo(state, second);
        if (u == queue.size() && planner::satisfies_goal(ts_.task(), after)) continue;  // harmless
        // Where it shows: a recovery action is the agent's own; a plan step, its owner's.
        const int u_step = static_cast<int>(u) - recovery_length + rejoin;
        const bool mine = static_cast<int>(u) < recovery_length || own(std::min(u_step, n_));
        if (!mine) continue;
        failure_while_recovering(first.step, after, r.kind == Projection::Kind::BrokenStatic,
                                 first.probability * b.probability,
                                 label + " " + event_label(b.instance, first.step));
      }
    }
    GroundModel::undo(state, trail);
  }

  // Seeds already in `seeds` (the first round's) are not made again.
  void take_existing(const ModelSeeds& seeds) {
    for (std::size_t k = 0; k < seeds.labels.size(); ++k)
      label_index_.emplace(seeds.labels[k], static_cast<int>(k));
    for (const ModelSeed& seed : seeds.seeds) taken_.insert({seed.step, seed.state});
  }

  long long refused() const { return refused_; }
  // Event instances applied so far (what the seeding cost), and where a pass stops.
  long long work() const { return work_; }
  void cap_work(long long cap) { work_cap_ = cap; }
  std::vector<ModelSeed>& singles() { return singles_; }
  // The pairs, but for those that make the state of a single event's seed there.
  std::vector<ModelSeed>& pairs() {
    std::erase_if(pairs_, [&](const ModelSeed& p) { return single_at_.count({p.step, p.state}); });
    return pairs_;
  }

 private:
  std::string event_label(int instance, int step) const {
    return fmt::format("{}@{}", ground_.events()[instance].action, step);
  }

  int label_of(const std::string& text) {
    auto [it, fresh] = label_index_.emplace(text, static_cast<int>(out_.labels.size()));
    if (fresh) out_.labels.push_back(text);
    return it->second;
  }

  void failure_while_recovering(int step, std::vector<int>& values, bool broken, double p,
                                const std::string& label) {
    out_.figures.pair_mass += p;
    // A plan state T' holds already (the agent's queue runs into a step's state again).
    if (broken || taken_.count({step, values}) || values == plan_states_[step]) return;
    if (const auto it = pair_at_.find({step, values}); it != pair_at_.end()) {
      pairs_[it->second].probability += p;
      return;
    }
    pair_at_.emplace(std::make_pair(step, values), pairs_.size());
    pairs_.push_back(seed_of(step, values, plan_states_[step], p, label_of(label), true));
  }

  // The ground actions of operator `op` of T''s task.
  const std::vector<int>& branches_of(int op) {
    auto [it, fresh] = branches_.emplace(op, nullptr);
    if (fresh) it->second = ground_.action(planner::pddl_action(ts_.task().operators[op].name));
    static const std::vector<int> none;
    return it->second ? *it->second : none;
  }

  // A second event at step k in `state` / `values` (the first one's result, not shown yet
  // unless `shown`): where the pair shows. Shown already, the pair is what the agent
  // observes at the next tick, before it acts.
  void second_events(AtomState& state, const std::vector<int>& values, int k, double p1,
                     const std::string& first, long long& met, bool shown) {
    if (met >= kMaxPairsMetPerStep || work_ >= work_cap_) return;
    for (const Allowed& b : allowed(state, values)) {
      if (++met > kMaxPairsMetPerStep) return;
      std::vector<AtomChange> trail;
      ground_.apply(b.branch, state, trail);
      const Projection r = projection_.project(values, state, trail);
      const std::string label = first + " " + event_label(b.instance, k);
      std::vector<int> after = r.values;
      const bool broken = r.kind == Projection::Kind::BrokenStatic;
      if (shown) {
        if (!(r.kind == Projection::Kind::Inside && satisfies(after, ts_.kernels[k])))
          failure(k, after, broken, p1 * b.probability, label, true);
      } else if (!(r.kind == Projection::Kind::Inside && satisfies(after, ts_.kernels[k]))) {
        const int shows = run_on(state, after, k, trail);
        failure(shows, after, broken, p1 * b.probability, label, true);
      }
      GroundModel::undo(state, trail);
    }
  }

  const TransitionSystem& ts_;
  const std::vector<std::vector<int>>& plan_states_;
  const GroundModel& ground_;
  const std::vector<AtomState>& pddl_states_;
  const std::vector<std::vector<int>>& actions_;
  const TaskProjection projection_;
  ModelSeeds& out_;
  const int n_;
  std::vector<std::vector<int>> by_schema_;
  std::vector<char> own_;
  std::vector<AtomChange> scratch_;
  long long refused_ = 0;
  long long work_ = 0;
  long long work_cap_ = std::numeric_limits<long long>::max();
  bool pairs_only_ = false;
  std::unordered_map<std::string, int> label_index_;
  std::vector<ModelSeed> singles_, pairs_;
  std::map<std::pair<int, std::vector<int>>, std::size_t> single_at_, pair_at_;
  std::set<std::pair<int, std::vector<int>>> taken_;
  std::unordered_map<int, const std::vector<int>*> branches_;
};

}  // namespace

ModelSeeds ModelSeeder::seeds(const TransitionSystem& ts,
                              const std::vector<std::vector<int>>& plan_states,
                              bool with_pairs) const {
  const FailureModel& model = *model_;
  const int n = ts.plan_length();
  ModelSeeds out;
  out.no_effect.assign(n, 0);
  FailureFigures& f = out.figures;
  f.model = true;
  f.path = model.path;
  f.event_instances = static_cast<int>(ground_->events().size());
  Seeding seeding(ts, plan_states, *ground_, plan_states_, actions_, out);
  const TaskProjection projection(ts.task(), *ground_);
  for (int i = 0; i < n; ++i) {
    if (projection.values_of(plan_states_[i]) != plan_states[i]) {
      warning(
          "extend: the PDDL state before step {} does not read as the plan's state s_{}; "
          "the failure model seeds nothing there",
          i + 1, i);
      continue;
    }
    const int op = ts.plan.operators[i];
    if (seeding.own(i)) {
      const double no_effect = model.no_effect_of(schema_of(ts.task().operators[op].name));
      out.no_effect[i] = no_effect;
      f.no_effect_mass += no_effect;
      f.mass += no_effect;
      f.covered += no_effect;  // tried again: s_i is on the plan, in T'
    }
    seeding.step(i, with_pairs ? ts.options.failure_pairs : 0);
  }
  out.work = seeding.work();
  std::vector<ModelSeed>& singles = seeding.singles();
  std::vector<ModelSeed>& pairs = seeding.pairs();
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
  if (seeding.refused() > 0)
    verbose(
        "extend: {} event instances not seeded: their result breaks the task's mutex groups "
        "or leaves the task (the simulated world never draws them)",
        seeding.refused());
  out.seeds = std::move(singles);
  out.seeds.insert(out.seeds.end(), pairs.begin(), pairs.end());
  return out;
}

long long ModelSeeder::pair_seeds(const TransitionSystem& ts,
                                  const std::vector<std::vector<int>>& plan_states,
                                  ModelSeeds& seeds, long long work) const {
  long long budget = ts.options.failure_pairs;
  for (const ModelSeed& s : seeds.seeds) budget -= s.second;
  if (budget <= 0 || work <= 0) return 0;
  Seeding seeding(ts, plan_states, *ground_, plan_states_, actions_, seeds);
  seeding.take_existing(seeds);
  seeding.cap_work(work);
  // The steps in plan order: the nearest failures first, as the plan runs.
  const TaskProjection projection(ts.task(), *ground_);
  for (int i = 0; i < ts.plan_length() && seeding.work() < work; ++i)
    if (projection.values_of(plan_states_[i]) == plan_states[i])
      seeding.step(i, ts.options.failure_pairs, true);
  std::vector<ModelSeed>& more = seeding.pairs();
  std::stable_sort(more.begin(), more.end(), [](const ModelSeed& a, const ModelSeed& b) {
    return a.probability > b.probability;
  });
  if (static_cast<long long>(more.size()) > budget) more.resize(static_cast<std::size_t>(budget));
  for (const ModelSeed& s : more) seeds.figures.pair_seeded += s.probability;
  seeds.figures.pair_seeds += static_cast<long long>(more.size());
  seeds.seeds.insert(seeds.seeds.end(), more.begin(), more.end());
  seeds.work += seeding.work();
  return seeding.work();
}

int ModelSeeder::recovery_seeds(const TransitionSystem& ts,
                                const std::vector<std::vector<int>>& plan_states, ModelSeeds& seeds,
                                long long work) const {
  long long budget = ts.options.failure_pairs;
  for (const ModelSeed& s : seeds.seeds) budget -= s.second;
  if (budget <= 0 || work == 0) return 0;
  Seeding seeding(ts, plan_states, *ground_, plan_states_, actions_, seeds);
  seeding.take_existing(seeds);
  if (work > 0) seeding.cap_work(work);
  // The most likely first failures first, until enough second events were looked at.
  const long long cap = std::max<long long>(20000, 40 * budget);
  long long met = 0;
  const int n = ts.plan_length();
  for (std::size_t k = 0;
       k < seeds.seeds.size() && met <= cap && (work < 0 || seeding.work() < work); ++k) {
    const ModelSeed& first = seeds.seeds[k];
    if (first.second) continue;
    const int id = ts.find(first.state);
    if (id < 0 || ts.cost_to_go[id] == kNoPath) continue;
    std::vector<int> queue;
    for (int s = id; ts.next_op[s] >= 0; s = ts.next_state[s]) queue.push_back(ts.next_op[s]);
    const int recovery_length = static_cast<int>(queue.size());
    const int rejoin = ts.rejoin_step[id];
    for (int i = rejoin; i < n; ++i) queue.push_back(ts.plan.operators[i]);
    seeding.while_recovering(first, queue, recovery_length, rejoin, met, cap);
  }
  std::vector<ModelSeed>& more = seeding.pairs();
  std::stable_sort(more.begin(), more.end(), [](const ModelSeed& a, const ModelSeed& b) {
    return a.probability > b.probability;
  });
  if (static_cast<long long>(more.size()) > budget) more.resize(static_cast<std::size_t>(budget));
  for (const ModelSeed& s : more) seeds.figures.pair_seeded += s.probability;
  seeds.figures.pair_seeds += static_cast<long long>(more.size());
  seeds.seeds.insert(seeds.seeds.end(), more.begin(), more.end());
  seeds.work += seeding.work();
  return static_cast<int>(more.size());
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
