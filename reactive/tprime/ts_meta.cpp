#include "reactive/tprime/ts_meta.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <type_traits>

#include "core/json_reader.h"
#include "sas/task_json.h"

namespace mars::reactive {
namespace {

using nlohmann::json;

const char* rejoin_name(Rejoin r) { return r == Rejoin::Next ? "next" : "any"; }
const char* match_name(Match m) { return m == Match::Exact ? "exact" : "kernel"; }
const char* events_name(Events e) { return e == Events::Kernel ? "kernel" : "preconditions"; }

json counts_to_json(const SeedCounts& c) {
  return {{"seeds", c.seeds},
          {"tried", c.tried},
          {"connected", c.connected},
          {"unconnected", c.unconnected},
          {"cut", c.cut}};
}

// A figure read back leniently: the member when it has the type of `fallback`, else
// `fallback` (figures are reports, not what repair relies on).
template <class T>
T figure(const json& j, const char* name, T fallback) {
  const auto it = j.find(name);
  if (it == j.end()) return fallback;
  if constexpr (std::is_same_v<T, bool>) {
    return it->is_boolean() ? it->get<bool>() : fallback;
  } else if constexpr (std::is_integral_v<T>) {
    return it->is_number_integer() ? it->get<T>() : fallback;
  } else {
    return it->is_number() ? it->get<T>() : fallback;
  }
}

SeedCounts counts_from_json(const json& j) {
  SeedCounts c;
  if (!j.is_object()) return c;
  c.seeds = figure(j, "seeds", 0);
  c.tried = figure(j, "tried", 0);
  c.connected = figure(j, "connected", 0);
  c.unconnected = figure(j, "unconnected", 0);
  c.cut = figure(j, "cut", 0);
  return c;
}

json failures_to_json(const FailureFigures& f) {
  return {{"model", f.path},
          {"event_instances", f.event_instances},
          {"mass", f.mass},
          {"covered", f.covered},
          {"coverage", f.coverage()},
          {"harmless", f.harmless},
          {"outside", f.outside},
          {"no_effect_mass", f.no_effect_mass},
          {"no_effect_around", f.no_effect_around},
          {"single_seeds", f.single_seeds},
          {"pair_seeds", f.pair_seeds},
          {"pair_mass", f.pair_mass},
          {"pair_seeded", f.pair_seeded},
          {"pair_covered", f.pair_covered}};
}

FailureFigures failures_from_json(const json& j) {
  FailureFigures f;
  if (!j.is_object()) return f;
  f.model = true;
  if (const auto it = j.find("model"); it != j.end() && it->is_string()) f.path = *it;
  f.event_instances = figure(j, "event_instances", 0);
  f.mass = figure(j, "mass", 0.0);
  f.covered = figure(j, "covered", 0.0);
  f.harmless = figure(j, "harmless", 0.0);
  f.outside = figure(j, "outside", 0.0);
  f.no_effect_mass = figure(j, "no_effect_mass", 0.0);
  f.no_effect_around = figure(j, "no_effect_around", 0.0);
  f.single_seeds = figure(j, "single_seeds", 0LL);
  f.pair_seeds = figure(j, "pair_seeds", 0LL);
  f.pair_mass = figure(j, "pair_mass", 0.0);
  f.pair_seeded = figure(j, "pair_seeded", 0.0);
  f.pair_covered = figure(j, "pair_covered", 0.0);
  return f;
}

}  // namespace

json ts_summary_to_json(const TransitionSystem& ts) {
  const ExtendFigures& f = ts.figures;
  // The model's file: from the options while extending, from the figures once read back.
  const std::string failures_path =
      ts.options.failures ? ts.options.failures->path : f.failures.path;
  json steps = json::array();
  for (const StepFigures& s : f.steps)
    steps.push_back(
        {{"no_effect", counts_to_json(s.no_effect)}, {"exogenous", counts_to_json(s.exogenous)}});
  json out = {{"options",
               {{"agent", ts.options.agent},
                {"team", ts.options.team},
                {"rejoin", rejoin_name(ts.options.rejoin)},
                {"match", match_name(ts.options.match)},
                {"seed_budget", ts.options.seed_budget},
                {"max_states", ts.options.max_states},
                {"first_situation", ts.options.first_situation},
                {"exogenous", ts.options.exogenous},
                {"events", events_name(ts.options.events)},
                {"static_events", static_events_name(ts.options.static_events)},
                {"exogenous_predicates", ts.options.exogenous_predicates},
                {"prune_unrecoverable", ts.options.prune_unrecoverable},
                {"failures", failures_path.empty() ? json() : json(failures_path)},
                {"failure_pairs", ts.options.failure_pairs}}},
              {"figures",
               {{"states", ts.num_states()},
                {"transitions", ts.num_transitions()},
                {"bytes_per_state", ts.bytes_per_state()},
                {"seeds_no_effect", f.seeds_no_effect},
                {"seeds_exogenous", f.seeds_exogenous},
                {"seeds_connected", f.seeds_connected},
                {"seeds_unconnected", f.seeds_unconnected},
                {"seeds_budget_hit", f.seeds_budget_hit},
                {"seeds_untried", f.seeds_untried},
                {"static_variables", f.static_variables},
                {"steps", std::move(steps)},
                {"expansions", f.expansions},
                {"states_pruned", f.states_pruned},
                {"transitions_pruned", f.transitions_pruned},
                {"state_budget_hit", f.state_budget_hit},
                {"time_limit_hit", f.time_limit_hit},
                {"memory_limit_hit", f.memory_limit_hit},
                {"seconds", f.seconds}}},
              {"plan", {{"operators", ts.plan.operators}, {"cost", ts.plan.cost}}},
              {"num_variables", ts.task().num_variables()},
              {"num_states", ts.num_states()}};
  if (f.failures.model) out["figures"]["failures"] = failures_to_json(f.failures);
  return out;
}

json ts_meta_to_json(const TransitionSystem& ts) {
  json kernels = json::array();
  for (const PartialState& kernel : ts.kernels) {
    json flat = json::array();
    for (const sas::Fact& f : kernel) {
      flat.push_back(f.var);
      flat.push_back(f.value);
    }
    kernels.push_back(std::move(flat));
  }
  json out = ts_summary_to_json(ts);
  out["plan_states"] = ts.plan_state_ids;
  out["kernels"] = std::move(kernels);
  out["task"] = sas::task_to_json(ts.task());
  out["source"] = sas::pddl_text_to_source(ts.pddl);
  out["seed_labels"] = ts.seed_labels;
  return out;
}

void ts_meta_from_json(const json& j, const JsonReader& in, TransitionSystem& ts) {
  in.object(j, "");
  ts.set_task(sas::task_from_json(in.member(j, "task", ""), in.file(), "task"));
  const sas::Task& task = ts.task();
  const long long ops = task.num_operators();

  const json& options = in.object(in.member(j, "options", ""), "options");
  ts.options.agent = in.string(in.member(options, "agent", "options"), "options.agent");
  if (const json* team = in.find(options, "team", "options")) {
    const json& names = in.array(*team, "options.team");
    for (std::size_t k = 0; k < names.size(); ++k)
      ts.options.team.push_back(in.string(names[k], fmt::format("options.team[{}]", k)));
  }
  const std::string rejoin = in.string(in.member(options, "rejoin", "options"), "options.rejoin");
  const std::string match = in.string(in.member(options, "match", "options"), "options.match");
  if (rejoin != "next" && rejoin != "any") in.fail("options.rejoin", "expected next or any");
  if (match != "kernel" && match != "exact") in.fail("options.match", "expected kernel or exact");
  ts.options.rejoin = rejoin == "next" ? Rejoin::Next : Rejoin::Any;
  ts.options.match = match == "exact" ? Match::Exact : Match::Kernel;
  if (const json* budget = in.find(options, "seed_budget", "options"))
    ts.options.seed_budget = in.integer64(*budget, "options.seed_budget");
  if (const json* states = in.find(options, "max_states", "options"))
    ts.options.max_states = in.integer64(*states, "options.max_states");
  if (const json* events = in.find(options, "events", "options")) {
    const std::string e = in.string(*events, "options.events");
    if (e != "preconditions" && e != "kernel")
      in.fail("options.events", "expected \"preconditions\" or \"kernel\"");
    ts.options.events = e == "kernel" ? Events::Kernel : Events::Preconditions;
  }
  if (const json* mode = in.find(options, "static_events", "options")) {
    const std::string m = in.string(*mode, "options.static_events");
    if (m != "off" && m != "relations" && m != "all")
      in.fail("options.static_events", "expected \"off\", \"relations\" or \"all\"");
    ts.options.static_events = parse_static_events(m);
  }
  if (const json* preds = in.find(options, "exogenous_predicates", "options")) {
    const json& list = in.array(*preds, "options.exogenous_predicates");
    for (std::size_t i = 0; i < list.size(); ++i)
      ts.options.exogenous_predicates.push_back(
          in.string(list[i], json_index("options.exogenous_predicates", i)));
  }
  if (const json* figures = in.find(j, "figures", ""); figures && figures->is_object()) {
    const json& f = *figures;  // figures only: read back leniently
    ts.figures.seeds_no_effect = figure(f, "seeds_no_effect", 0LL);
    ts.figures.seeds_exogenous = figure(f, "seeds_exogenous", 0LL);
    ts.figures.seeds_connected = figure(f, "seeds_connected", 0LL);
    ts.figures.seeds_unconnected = figure(f, "seeds_unconnected", 0LL);
    ts.figures.seeds_budget_hit = figure(f, "seeds_budget_hit", 0LL);
    ts.figures.seeds_untried = figure(f, "seeds_untried", 0LL);
    ts.figures.static_variables = figure(f, "static_variables", 0);
    ts.figures.expansions = figure(f, "expansions", 0LL);
    ts.figures.states_pruned = figure(f, "states_pruned", 0LL);
    ts.figures.transitions_pruned = figure(f, "transitions_pruned", 0LL);
    ts.figures.state_budget_hit = figure(f, "state_budget_hit", false);
    ts.figures.time_limit_hit = figure(f, "time_limit_hit", false);
    ts.figures.memory_limit_hit = figure(f, "memory_limit_hit", false);
    ts.figures.seconds = figure(f, "seconds", 0.0);
    if (f.contains("failures")) ts.figures.failures = failures_from_json(f["failures"]);
    if (f.contains("steps") && f["steps"].is_array())
      for (const json& s : f["steps"])
        if (s.is_object())
          ts.figures.steps.push_back({counts_from_json(s.value("no_effect", json())),
                                      counts_from_json(s.value("exogenous", json()))});
  }
  if (const json* source = in.find(j, "source", "")) ts.pddl = sas::pddl_text_from_source(*source);
  if (const json* pairs = in.find(options, "failure_pairs", "options"))
    ts.options.failure_pairs = in.integer64(*pairs, "options.failure_pairs");
  // The events of a failure model's seeds: the per-state field seed_event indexes them.
  const json& labels = in.array(in.member(j, "seed_labels", ""), "seed_labels");
  for (std::size_t k = 0; k < labels.size(); ++k)
    ts.seed_labels.push_back(in.string(labels[k], json_index("seed_labels", k)));

  const json& plan = in.object(in.member(j, "plan", ""), "plan");
  const json& plan_ops = in.array(in.member(plan, "operators", "plan"), "plan.operators");
  for (std::size_t i = 0; i < plan_ops.size(); ++i) {
    const std::string key = json_index("plan.operators", i);
    const int op = in.integer(plan_ops[i], key);
    if (op < 0 || op >= ops) in.fail(key, fmt::format("operator {} out of range", op));
    ts.plan.operators.push_back(op);
    ts.plan.cost += task.operators[op].cost;
  }
  try {
    planner::execute(task, task.initial_state, ts.plan.operators);
  } catch (const InputError& e) {
    in.fail("plan.operators", e.message());
  }
  const int n = ts.plan_length();
  ts.suffix_cost.assign(n + 1, 0);
  for (int i = n - 1; i >= 0; --i)
    ts.suffix_cost[i] = ts.suffix_cost[i + 1] + task.operators[ts.plan.operators[i]].cost;

  const int vars = task.num_variables();
  if (in.integer(in.member(j, "num_variables", ""), "num_variables") != vars)
    in.fail("num_variables", fmt::format("expected {}, the task's variable count", vars));
  const long long count = in.integer64(in.member(j, "num_states", ""), "num_states");
  if (count < n + 1) in.fail("num_states", "expected at least the plan length + 1");
  const json& plan_states = in.array(in.member(j, "plan_states", ""), "plan_states");
  if (static_cast<int>(plan_states.size()) != n + 1)
    in.fail("plan_states", fmt::format("expected {} entries", n + 1));
  for (std::size_t i = 0; i < plan_states.size(); ++i) {
    const std::string key = json_index("plan_states", i);
    const long long id = in.integer64(plan_states[i], key);
    if (id < 0 || id >= count) in.fail(key, "state id out of range");
    ts.plan_state_ids.push_back(static_cast<int>(id));
  }
  const json& kernels = in.array(in.member(j, "kernels", ""), "kernels");
  if (static_cast<int>(kernels.size()) != n + 1)
    in.fail("kernels", fmt::format("expected {} kernels", n + 1));
  for (int i = 0; i <= n; ++i) {
    const std::string key = json_index("kernels", i);
    const json& k = in.array(kernels[i], key);
    if (k.size() % 2 != 0) in.fail(key, "expected [var, value, ...]");
    PartialState kernel;
    for (std::size_t p = 0; p < k.size(); p += 2) {
      const int var = in.integer(k[p], json_index(key, p));
      const int value = in.integer(k[p + 1], json_index(key, p + 1));
      if (var < 0 || var >= vars || value < 0 || value >= task.variables[var].domain_size())
        in.fail(json_index(key, p), "fact out of range");
      if (!kernel.empty() && kernel.back().var >= var)
        in.fail(json_index(key, p), "facts must be sorted by variable, one per variable");
      kernel.push_back({var, value});
    }
    ts.kernels.push_back(std::move(kernel));
  }
}

}  // namespace mars::reactive
