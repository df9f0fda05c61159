#include "validate/temporal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.h"
#include "validate/compiled.h"
#include "validate/evaluator.h"
#include "validate/step_check.h"
#include "validate/world.h"

namespace mars::validate {
namespace {

enum class Snap { Start, End, Instant };

// A plan step with its action found and its arguments bound.
struct Step {
  const PlanStep* text = nullptr;
  StepTiming timing;
  int number = 0;  // 1-based, in the plan file's order
  bool durative = false;
  int action = -1;  // index into the durative or the instantaneous actions
  Binding binding;
  double time = 0;
  double duration = 0;
  bool duration_given = false;
};

struct Event {
  double time = 0;
  int step = 0;
  Snap snap = Snap::Instant;
};

// VAL's ownership of the atoms one happening's actions read and change (VAL's
// Ownership.cpp): an atom read by one action may not be added or deleted by another, and one
// added by one may not be deleted by another. `owner` -1: read by several.
class Ownership {
 public:
  enum class Use { Pre, Add, Del, AddPre, DelPre };
  struct Conflict {
    int atom = -1;
    int owner = -1;  // the other action (-1: several read it)
    Use use = Use::Pre;
  };

  // A condition's atom (all conditions are marked before any effect).
  bool pre(int action, int atom) {
    auto [it, fresh] = uses_.try_emplace(atom, action, Use::Pre);
    if (fresh) return true;
    auto& [owner, use] = it->second;
    if (use == Use::Pre) {
      if (owner != action) owner = -1;
      return true;
    }
    if (owner == action) return true;
    return conflict(atom, owner, use);
  }
  bool add(int action, int atom) {
    auto [it, fresh] = uses_.try_emplace(atom, action, Use::Add);
    if (fresh) return true;
    auto& [owner, use] = it->second;
    if (owner != action && use != Use::Add) return conflict(atom, owner, use);
    switch (use) {
      case Use::Pre:
        use = Use::AddPre;
        return true;
      case Use::Del:
      case Use::Add:
        return true;
      default:  // an action that reads, deletes, then adds an atom (VAL says so too)
        return conflict(atom, owner, use);
    }
  }
  bool del(int action, int atom) {
    auto [it, fresh] = uses_.try_emplace(atom, action, Use::Del);
    if (fresh) return true;
    auto& [owner, use] = it->second;
    if (owner != action && use != Use::Del) return conflict(atom, owner, use);
    if (use == Use::Pre) use = Use::DelPre;
    return true;
  }
  const Conflict& last_conflict() const { return conflict_; }

 private:
  bool conflict(int atom, int owner, Use use) {
    conflict_ = {atom, owner, use};
    return false;
  }
  std::unordered_map<int, std::pair<int, Use>> uses_;
  Conflict conflict_;
};

const char* use_text(Ownership::Use use) {
  switch (use) {
    case Ownership::Use::Pre:
      return "requires";
    case Ownership::Use::Add:
    case Ownership::Use::AddPre:
      return "adds";
    case Ownership::Use::Del:
    case Ownership::Use::DelPre:
      return "deletes";
  }
  return "uses";
}

bool same_number(double a, double b, double tolerance) { return std::abs(a - b) <= tolerance; }

class TemporalRun {
 public:
  TemporalRun(const pddl::Domain& domain, const pddl::Problem& problem, const ParsedPlan& plan,
              double epsilon)
      : domain_(domain), plan_(plan), epsilon_(epsilon), world_(domain, problem), eval_(world_) {
    for (const auto& a : domain.actions) {
      names_.emplace(a.name, std::pair{false, static_cast<int>(instants_.size())});
      all_names_.push_back(a.name);
      instants_.push_back(compile_action(world_, a, domain.file));
    }
    for (const auto& a : domain.durative_actions) {
      names_.emplace(a.name, std::pair{true, static_cast<int>(duratives_.size())});
      all_names_.push_back(a.name);
      duratives_.push_back(compile_durative_action(world_, a, domain.file));
    }
    if (problem.goal) goal_ = compile_goal(world_, *problem.goal, problem.file, goal_slots_);
    report_.temporal = true;
    report_.epsilon = epsilon;
    report_.plan_file = plan.file;
    report_.plan_length = static_cast<int>(plan.steps.size());
    report_.unit_cost = !problem.metric || pddl::is_total_time(problem.metric->expression);
    report_.reported_cost = plan.reported_cost;
    report_.reported_makespan = plan.reported_makespan;
  }

  ValidationReport run() {
    if (resolve_steps() && execute()) check_end();
    report_.valid = report_.issues.empty();
    return std::move(report_);
  }

 private:
  std::string where(const Step& s) const {
    return s.text->line > 0 ? fmt::format("step {} (line {})", s.number, s.text->line)
                            : fmt::format("step {}", s.number);
  }
  ValidationIssue& fail(IssueKind kind, const Step* step, std::optional<double> time,
                        std::string message, std::vector<std::string> reasons = {}) {
    ValidationIssue& issue = report_.issues.emplace_back();
    issue.kind = kind;
    if (step) {
      issue.step = step->number;
      issue.action = to_string(*step->text);
      issue.line = step->text->line;
    }
    issue.time = time;
    issue.message = std::move(message);
    issue.reasons = std::move(reasons);
    return issue;
  }

  // Names, arguments and types of every step, before anything runs (as VAL reads its plan).
  bool resolve_steps() {
    int untimed = 0;
    steps_.reserve(plan_.steps.size());
    std::vector<int> objects;
    for (std::size_t i = 0; i < plan_.steps.size(); ++i) {
      Step s;
      s.text = &plan_.steps[i];
      if (i < plan_.timing.size()) s.timing = plan_.timing[i];
      s.number = static_cast<int>(i) + 1;
      const auto found = names_.find(s.text->action);
      if (found == names_.end()) {
        fail(IssueKind::UnknownAction, &s, s.timing.time,
             fmt::format("{}: {}: the domain has no action '{}'{}", where(s), to_string(*s.text),
                         s.text->action, suggestion(s.text->action, all_names_)));
        return false;
      }
      s.durative = found->second.first;
      s.action = found->second.second;
      const auto& parameters =
          s.durative ? duratives_[s.action].parameters : instants_[s.action].parameters;
      const std::string& name = s.durative ? duratives_[s.action].name : instants_[s.action].name;
      const std::string sig =
          s.durative ? signature(name, pddl::all_parameters(domain_.durative_actions[s.action]))
                     : signature(name, pddl::all_parameters(domain_.actions[s.action]));
      if (auto misfit = check_arguments(
              world_, parameters, name, sig, *s.text, [&] { return where(s); }, objects)) {
        fail(misfit->first, &s, s.timing.time, std::move(misfit->second));
        return false;
      }
      s.binding.assign(s.durative ? duratives_[s.action].num_slots : instants_[s.action].num_slots,
                       -1);
      std::copy(objects.begin(), objects.end(), s.binding.begin());
      s.time = s.timing.time ? *s.timing.time : ++untimed;
      s.duration_given = s.timing.duration.has_value();
      s.duration = s.timing.duration.value_or(0);
      steps_.push_back(std::move(s));
    }
    for (std::size_t i = 0; i < steps_.size(); ++i) {
      const Step& s = steps_[i];
      if (s.durative) {
        events_.push_back({s.time, static_cast<int>(i), Snap::Start});
        events_.push_back({s.time + s.duration, static_cast<int>(i), Snap::End});
      } else {
        events_.push_back({s.time, static_cast<int>(i), Snap::Instant});
      }
    }
    std::stable_sort(events_.begin(), events_.end(),
                     [](const Event& a, const Event& b) { return a.time < b.time; });
    return true;
  }

  const CCondition* condition_of(const Event& e) const {
    const Step& s = steps_[e.step];
    if (e.snap == Snap::Instant) {
      const auto& pre = instants_[s.action].precondition;
      return pre ? &*pre : nullptr;
    }
    const CDurative& d = duratives_[s.action];
    return e.snap == Snap::Start ? &d.at_start : &d.at_end;
  }
  const CEffect* effect_of(const Event& e) const {
    const Step& s = steps_[e.step];
    if (e.snap == Snap::Instant) {
      const auto& eff = instants_[s.action].effect;
      return eff ? &*eff : nullptr;
    }
    const CDurative& d = duratives_[s.action];
    return e.snap == Snap::Start ? &d.start_effect : &d.end_effect;
  }
  std::string event_text(const Event& e) const {
    const Step& s = steps_[e.step];
    const std::string action = to_string(*s.text);
    switch (e.snap) {
      case Snap::Start:
        return fmt::format("the start of {} (step {})", action, s.number);
      case Snap::End:
        return fmt::format("the end of {} (step {})", action, s.number);
      case Snap::Instant:
        break;
    }
    return fmt::format("{} (step {})", action, s.number);
  }

  // The duration and the condition of one action of the happening at `time`.
  bool can_happen(const Event& e, double time) {
    Step& s = steps_[e.step];
    if (e.snap == Snap::Start) {
      const CDurative& d = duratives_[s.action];
      std::string undefined;
      const std::optional<double> expected = eval_.value(d.duration, s.binding, undefined);
      if (!expected) {
        fail(IssueKind::BadDuration, &s, time,
             fmt::format("{}: the duration of {} uses {}, which has no value in :init", where(s),
                         to_string(*s.text), undefined));
        return false;
      }
      // VAL: |given - expected| < tolerance.
      if (!s.duration_given || !(std::abs(s.duration - *expected) < epsilon_)) {
        fail(IssueKind::BadDuration, &s, time,
             s.duration_given
                 ? fmt::format("{}: {} has duration {}, but its duration is {} = {} (to within "
                               "epsilon {})",
                               where(s), to_string(*s.text), time_text(s.duration),
                               eval_.text(d.duration, s.binding), time_text(*expected),
                               time_text(epsilon_))
                 : fmt::format("{}: {} has no duration '[d]'; its duration is {} = {}", where(s),
                               to_string(*s.text), eval_.text(d.duration, s.binding),
                               time_text(*expected)));
        return false;
      }
    }
    const CCondition* c = condition_of(e);
    if (!c || eval_.holds(*c, state_, s.binding)) return true;
    std::vector<std::string> reasons;
    eval_.explain(*c, state_, s.binding, 0, reasons);
    const char* part = e.snap == Snap::Start ? "its at-start condition"
                       : e.snap == Snap::End ? "its at-end condition"
                                             : "its precondition";
    fail(IssueKind::NotApplicable, &s, time,
         fmt::format("{}: {} {} at {}: {} is false", where(s), to_string(*s.text),
                     e.snap == Snap::Start ? "cannot start"
                     : e.snap == Snap::End ? "cannot end"
                                           : "is not applicable",
                     time_text(time), part),
         std::move(reasons));
    return false;
  }

  // VAL's mutex check of a happening with several actions (the indices into events_).
  bool no_interference(std::size_t first, std::size_t last, double time) {
    Ownership own;
    std::vector<int> atoms;
    for (std::size_t k = first; k < last; ++k) {
      const CCondition* c = condition_of(events_[k]);
      if (!c) continue;
      atoms.clear();
      eval_.atoms_read(*c, steps_[events_[k].step].binding, atoms);
      for (int atom : atoms) own.pre(static_cast<int>(k), atom);
    }
    for (std::size_t k = first; k < last; ++k) {
      const CEffect* e = effect_of(events_[k]);
      if (!e) continue;
      const int me = static_cast<int>(k);
      int atom = -1;
      bool adding = false;
      const bool ok = eval_.walk_effects(
          *e, state_, steps_[events_[k].step].binding,
          [&](const std::vector<int>& read) {
            for (int a : read)
              if (!own.pre(me, a)) {
                atom = a;
                return false;
              }
            return true;
          },
          [&](bool add, int a) {
            atom = a;
            adding = add;
            return add ? own.add(me, a) : own.del(me, a);
          });
      if (ok) continue;
      const Ownership::Conflict& c = own.last_conflict();
      const Event& mine = events_[k];
      std::string other = c.owner >= 0 ? event_text(events_[c.owner])
                                       : std::string("other actions of this happening");
      const std::string atom_name = world_.atom_text(c.atom >= 0 ? c.atom : atom);
      fail(IssueKind::Mutex, &steps_[mine.step], time,
           fmt::format("{}: at {}, {} and {} interfere: {} {} {}, which {} {} (actions of one "
                       "happening must not change what another reads or changes: separate "
                       "them by at least epsilon {})",
                       where(steps_[mine.step]), time_text(time), event_text(mine), other,
                       event_text(mine), adding ? "adds" : "deletes", atom_name,
                       c.owner >= 0 ? event_text(events_[c.owner]) : "they", use_text(c.use),
                       time_text(epsilon_)));
      return false;
    }
    return true;
  }

  bool execute() {
    state_ = world_.initial_state();
    std::vector<char> active(steps_.size(), 0);
    std::vector<int> events_left(steps_.size(), 0);
    for (const Event& e : events_) ++events_left[e.step];
    const double together = epsilon_ / 10;  // VAL: happenings this close are one
    std::vector<EffectOutcome> outcomes;
    for (std::size_t first = 0; first < events_.size();) {
      const double time = events_[first].time;
      std::size_t last = first;
      while (last < events_.size() && events_[last].time <= time + together) ++last;
      // Over-all conditions start with their start's happening and stop before their end's.
      for (std::size_t k = first; k < last; ++k) {
        if (events_[k].snap == Snap::Start) active[events_[k].step] = 1;
        if (events_[k].snap == Snap::End) active[events_[k].step] = 0;
      }
      for (std::size_t k = first; k < last; ++k)
        if (!can_happen(events_[k], time)) return false;
      if (last - first > 1 && !no_interference(first, last, time)) return false;
      outcomes.assign(last - first, {});
      for (std::size_t k = first; k < last; ++k)
        if (const CEffect* e = effect_of(events_[k]))
          eval_.collect(*e, state_, steps_[events_[k].step].binding, outcomes[k - first]);
      state_.resize(world_.num_atoms(), 0);
      for (const EffectOutcome& o : outcomes)
        for (int atom : o.deletes) state_[atom] = 0;
      for (const EffectOutcome& o : outcomes)
        for (int atom : o.adds) state_[atom] = 1;
      report_.makespan = time;
      for (std::size_t k = first; k < last; ++k) {
        const Step& s = steps_[events_[k].step];
        const EffectOutcome& o = outcomes[k - first];
        if (!report_.unit_cost && !o.cost_errors.empty()) {
          fail(IssueKind::BadCost, &s, time,
               fmt::format("{}: {} increases total-cost by an undefined amount", where(s),
                           to_string(*s.text)),
               o.cost_errors);
          return false;
        }
        cost_ += o.cost;
        if (--events_left[events_[k].step] == 0) ++report_.steps_executed;
      }
      first = last;
      // VAL checks the running actions' over-all conditions between this happening and the
      // next one (none after the last).
      if (first == events_.size()) break;
      for (std::size_t i = 0; i < steps_.size(); ++i) {
        if (!active[i]) continue;
        Step& s = steps_[i];
        const CCondition& inv = duratives_[s.action].over_all;
        if (eval_.holds(inv, state_, s.binding)) continue;
        std::vector<std::string> reasons;
        eval_.explain(inv, state_, s.binding, 0, reasons);
        fail(IssueKind::InvariantFalse, &s, time,
             fmt::format("{}: the over-all condition of {} (running from {} to {}) is false after "
                         "the happening at {}",
                         where(s), to_string(*s.text), time_text(s.time),
                         time_text(s.time + s.duration), time_text(time)),
             std::move(reasons));
        return false;
      }
    }
    return true;
  }

  void check_end() {
    Binding binding(goal_slots_, -1);
    if (goal_ && !eval_.holds(*goal_, state_, binding)) {
      ValidationIssue& issue =
          fail(IssueKind::GoalNotReached, nullptr, report_.makespan,
               steps_.empty() ? std::string("the goal does not hold in the initial state (the "
                                            "plan is empty)")
                              : fmt::format("the goal does not hold at the end of the plan ({})",
                                            time_text(report_.makespan)));
      eval_.explain(*goal_, state_, binding, 0, issue.reasons);
    }
    report_.cost = report_.unit_cost ? report_.steps_executed : cost_;
    // `; cost = N` is the total-cost a problem with that metric asks for; temporal planners
    // write other figures there, so without it the line is not compared.
    if (!report_.unit_cost && report_.reported_cost &&
        !same_number(*report_.reported_cost, report_.cost,
                     1e-6 * std::max(1.0, std::abs(report_.cost)))) {
      fail(IssueKind::CostMismatch, nullptr, std::nullopt,
           fmt::format("the plan file states cost {}, but the plan costs {} (the sum of its "
                       "total-cost increases)",
                       *report_.reported_cost, report_.cost));
    }
    if (report_.reported_makespan &&
        !same_number(*report_.reported_makespan, report_.makespan, epsilon_ / 10)) {
      fail(IssueKind::MakespanMismatch, nullptr, std::nullopt,
           fmt::format("the plan file states makespan {}, but its last happening is at {}",
                       time_text(*report_.reported_makespan), time_text(report_.makespan)));
    }
  }

  const pddl::Domain& domain_;
  const ParsedPlan& plan_;
  double epsilon_;
  World world_;
  Evaluator eval_;
  std::vector<CAction> instants_;
  std::vector<CDurative> duratives_;
  std::unordered_map<std::string, std::pair<bool, int>> names_;  // -> (durative, index)
  std::vector<std::string> all_names_;
  std::optional<CCondition> goal_;
  int goal_slots_ = 0;
  std::vector<Step> steps_;
  std::vector<Event> events_;
  State state_;
  double cost_ = 0;
  ValidationReport report_;
};

}  // namespace

ValidationReport validate_temporal_plan(const pddl::Domain& domain, const pddl::Problem& problem,
                                        const ParsedPlan& plan, double epsilon) {
  if (!(epsilon > 0) || !std::isfinite(epsilon))
    throw UsageError(fmt::format("epsilon must be a number > 0, not {}", epsilon));
  return TemporalRun(domain, problem, plan, epsilon).run();
}

std::string time_text(double t) {
  const double scaled = t * 1000;
  if (std::abs(scaled - std::round(scaled)) < 1e-6) return fmt::format("{:.3f}", t);
  std::string out = fmt::format("{:.6f}", t);
  while (!out.empty() && out.back() == '0') out.pop_back();
  return out;
}

}  // namespace mars::validate
