// Failure models (docs/failure-models.md): T' seeded from the states a domain's events make,
// repair naming the event, and bad models refused with the place and the reason.
#include <algorithm>
#include <catch2/catch.hpp>
#include <limits>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/file_io.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "reactive/execution/agent_plan.h"
#include "reactive/failures/ground_model.h"
#include "reactive/repair/answer_json.h"
#include "reactive/tprime/seed_events.h"
#include "reactive/tprime/ts_binary.h"
#include "reactive/tprime/ts_file.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"
#include "validate/execution.h"

using namespace mars;
using namespace mars::reactive;

namespace {

std::filesystem::path mars_file(const std::string& name) { return test::source_dir() / name; }

std::shared_ptr<const FailureModel> model_at(const std::filesystem::path& path,
                                             const sas::PddlText& pddl) {
  ResourceLimits limits(std::nullopt, std::nullopt);
  return std::make_shared<const FailureModel>(load_failure_model(path.string(), pddl, limits));
}

// The message of the InputError that reading `model_text` (written beside `events_text`,
// when given, as events.pddl) against the Mars example throws; "" when it reads.
std::string refusal(const std::string& model_text, const std::string& events_text = "") {
  test::TempDir dir;
  test::write_text(dir / "model.json", model_text);
  if (!events_text.empty()) test::write_text(dir / "events.pddl", events_text);
  const auto domain = mars_file("domains/mars/domain.pddl");
  const auto problem = mars_file("problems/mars/paper.pddl");
  const sas::PddlText pddl{domain.string(), problem.string(), read_file(domain.string()),
                           read_file(problem.string())};
  try {
    model_at(dir / "model.json", pddl);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string model_with(const std::string& members) {
  return R"({"format": "mars-failures", "version": 1, )" + members + "}";
}

int differing_variables(const std::vector<int>& a, const std::vector<int>& b) {
  int n = 0;
  for (std::size_t v = 0; v < a.size(); ++v) n += a[v] != b[v];
  return n;
}

}  // namespace

TEST_CASE("the Mars model's storm seeds the paper's blocked path, and T' repairs it by lookup",
          "[reactive][failures]") {
  const auto planned =
      test::plan_pddl(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/paper.pddl"));
  REQUIRE(planned);
  ExtendOptions options;
  options.agent = "rover-a";
  options.failures = model_at(mars_file("domains/mars/failures.json"), planned->pddl);
  const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);

  // The paper's s_5: s_0 without (path w2 w1), as problems/mars/blocked.json gives it.
  const ObservationReader reader(ts.task(), ts.pddl);
  const Observation blocked = reader.read(
      read_state_json_file(mars_file("problems/mars/blocked.json").string()), "blocked.json");
  REQUIRE_FALSE(blocked.outside());
  const int id = ts.find(blocked.state);
  REQUIRE(id >= 0);
  CHECK(ts.kind_of(id) == StateKind::Exogenous);
  const auto why = explain_state(ts, id, 0);
  REQUIRE(why);
  CHECK(why->events == std::vector<std::string>{"(block-path dust-storm w2 w1)"});
  CHECK(why->step == 0);
  // 0.06 per tick for the storm, shared by the six paths it can block at s_0.
  CHECK(why->probability == Approx(0.01).epsilon(1e-6));
  CHECK_FALSE(explain_state(ts, id, 1));  // not what an event does to s_1

  const RepairContext context(ts);
  RepairQuery query;
  query.observation = blocked;
  const RepairAnswer answer = repair(context, query);
  CHECK(answer.status == RepairStatus::Repaired);
  CHECK(answer.expanded == 0);  // by lookup, no search
  CHECK(test::recovery_actions(ts, answer) ==
        std::vector<std::string>{"(navigate rover-a w2 w3)", "(navigate rover-a w3 w1)"});
  CHECK(answer.resume_step == 1);
  REQUIRE(answer.event);
  const nlohmann::json json = answer_to_json(ts, query, answer);
  CHECK(json["located"]["event"]["actions"][0] == "(block-path dust-storm w2 w1)");
  CHECK(test::check_in_world(ts, blocked, answer).valid);

  // The lander relocated out of sight before the report is a failure rover A cannot fix
  // alone: T' holds it, without a recovery, so it claims less than all of the mass.
  const FailureFigures& f = ts.figures.failures;
  CHECK(f.model);
  CHECK(f.mass > 0);
  CHECK(f.coverage() > 0.5);
  CHECK(f.coverage() < 1);
  CHECK(f.covered < f.mass);
  CHECK(f.harmless > 0);  // blocking a path the plan does not take
  // Of the states one event makes, only the lander gone out of sight is without recovery
  // (two events may block both paths to the rock).
  int unrecoverable = 0;
  for (int s = 0; s < ts.num_states(); ++s) {
    const auto events = explain_state(ts, s, std::nullopt);
    if (!events || events->events.size() != 1 || ts.cost_to_go[s] != kNoPath) continue;
    ++unrecoverable;
    CHECK(events->events[0] == "(relocate lander-l w2 w4)");
  }
  CHECK(unrecoverable > 0);
}

TEST_CASE("a failure model's seeds and figures survive ts.json and the binary T'",
          "[reactive][failures]") {
  const auto planned =
      test::plan_pddl(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/paper.pddl"));
  REQUIRE(planned);
  ExtendOptions options;
  options.agent = "rover-a";
  options.failures = model_at(mars_file("domains/mars/failures.json"), planned->pddl);
  const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
  test::TempDir dir;
  write_ts_file((dir / "ts.json").string(), ts);
  write_file_atomically((dir / "ts.mars").string(), ts_to_binary(ts));
  for (const char* name : {"ts.json", "ts.mars"}) {
    INFO(name);
    const TransitionSystem back = read_ts_file((dir / name).string());
    REQUIRE(back.num_states() == ts.num_states());
    CHECK(back.seed_labels == ts.seed_labels);
    CHECK(std::equal(back.seed_event.span().begin(), back.seed_event.span().end(),
                     ts.seed_event.span().begin()));
    CHECK(std::equal(back.seed_ppt.span().begin(), back.seed_ppt.span().end(),
                     ts.seed_ppt.span().begin()));
    CHECK(back.figures.failures.mass == Approx(ts.figures.failures.mass));
    CHECK(back.figures.failures.coverage() == Approx(ts.figures.failures.coverage()));
    CHECK(back.figures.failures.path == ts.figures.failures.path);
    CHECK(back.figures.failures.single_seeds == ts.figures.failures.single_seeds);
    CHECK(back.options.failure_pairs == ts.options.failure_pairs);
  }
}

TEST_CASE(
    "a logistics00 event that moves a truck and its package seeds both changes, and "
    "repair from them holds in the PDDL",
    "[reactive][failures][benchmarks]") {
  const auto benchmarks = test::benchmarks_dir();
  if (!benchmarks) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const auto domain = *benchmarks / "logistics00" / "domain.pddl";
  const auto problem = *benchmarks / "logistics00" / "p01.pddl";
  const auto planned = test::plan_pddl(domain, problem);
  REQUIRE(planned);
  ExtendOptions options;
  options.failures = model_at(mars_file("domains/logistics00/failures.json"), planned->pddl);
  const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);

  // The world the event makes, at the PDDL level with the validator's semantics: the plan's
  // actions up to the step the event happened at, the event as an action of the domain with
  // the model's events added, then the plan's actions up to where the failure shows.
  const pddl::ParsedTask parsed =
      pddl::load_task_text(planned->pddl.domain, planned->pddl.domain_file, planned->pddl.problem,
                           planned->pddl.problem_file);
  const pddl::Domain with_events = options.failures->with_events(parsed.domain);
  auto world_after = [&](const EventExplanation& why) {
    validate::Execution world(with_events, parsed.problem);
    auto apply = [&](const std::string& action) {
      std::size_t pos = 0;
      const pddl::AtomText a = pddl::read_atom(action, pos, "action");
      REQUIRE_FALSE(world.apply({a.name, a.args, 0, 0}, 1));
    };
    auto plan_step = [&](int i) {
      apply(planner::pddl_action(ts.task().operators[ts.plan.operators[i]].name));
    };
    for (int i = 0; i < why.at_steps[0]; ++i) plan_step(i);
    apply(why.events[0]);
    for (int i = why.at_steps[0]; i < why.step; ++i) plan_step(i);
    return world.true_atoms();
  };

  const ObservationReader reader(ts.task(), ts.pddl);
  int misroutes = 0, both_changed = 0;
  for (int id = 0; id < ts.num_states(); ++id) {
    const auto why = explain_state(ts, id, std::nullopt);
    if (!why || why->events.size() != 1 || why->events[0].rfind("(misroute ", 0) != 0) continue;
    INFO(why->events[0] << " at step " << why->at_steps[0] << ", shows at step " << why->step);
    ++misroutes;
    const std::vector<int> state = ts.state(id);
    // The truck's variable and the package's (one alone when the plan's own state has one
    // of them where the event put it).
    const int changed = differing_variables(state, ts.state(ts.plan_state_ids[why->step]));
    CHECK(changed >= 1);
    CHECK(changed <= 2);
    both_changed += changed == 2;
    const Observation seen = reader.read(atoms_as_observed(world_after(*why)), "world");
    REQUIRE_FALSE(seen.outside());
    CHECK(seen.state == state);  // the seed is the world the event makes, as observed
    const RepairContext context(ts);
    RepairQuery query;
    query.observation = seen;
    const RepairAnswer answer = repair(context, query);
    REQUIRE(back_on_plan(answer));
    CHECK(answer.status == RepairStatus::Repaired);
    const validate::ValidationReport report = test::check_in_world(ts, seen, answer);
    CHECK(report.valid);
  }
  CHECK(both_changed > 0);
  CHECK(misroutes > 0);
  CHECK(ts.figures.failures.single_seeds > 0);
  CHECK(ts.figures.failures.pair_seeds > 0);
}

TEST_CASE(
    "a plan that starts where the world is (a recovery, a delay) is seeded from its own "
    "initial state",
    "[reactive][failures]") {
  // Simulate rebases a plan on the world's state and keeps the problem's PDDL: the model
  // must be grounded along the plan from the task's initial state, not the problem's.
  const auto planned =
      test::plan_pddl(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/paper.pddl"));
  REQUIRE(planned);
  REQUIRE(planned->plan.operators.size() > 2);
  sas::Task later = planned->task;
  planner::Plan rest;
  for (std::size_t i = 0; i < planned->plan.operators.size(); ++i) {
    if (i < 2) {
      later.initial_state =
          planner::successor(later, later.initial_state, planned->plan.operators[i]);
      continue;
    }
    rest.operators.push_back(planned->plan.operators[i]);
    rest.cost += later.operators[planned->plan.operators[i]].cost;
  }
  ExtendOptions options;
  options.agent = "rover-a";
  options.failures = model_at(mars_file("domains/mars/failures.json"), planned->pddl);
  const TransitionSystem ts = extend(later, rest, options, planned->pddl);
  CHECK(ts.state(ts.plan_state_ids[0]) == later.initial_state);
  CHECK(ts.figures.failures.mass > 0);
  CHECK(ts.figures.failures.single_seeds > 0);
  // Every seed an event makes differs from the plan state it happened at.
  int seeded = 0;
  for (int id = 0; id < ts.num_states(); ++id) {
    const auto why = explain_state(ts, id, std::nullopt);
    if (!why) continue;
    ++seeded;
    CHECK(ts.state(id) != ts.state(ts.plan_state_ids[why->step]));
  }
  CHECK(seeded > 0);
}

TEST_CASE(
    "a failure model grounded once serves the T' of a later plan on the same PDDL, as if "
    "grounded again",
    "[reactive][failures]") {
  // A party keeps the model grounded on its problem from one T' to the next (a recovery
  // keeps the problem's PDDL and starts where the world is): the T's must be those that a
  // grounding of their own gives.
  const auto planned =
      test::plan_pddl(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/paper.pddl"));
  REQUIRE(planned);
  REQUIRE(planned->plan.operators.size() > 2);
  sas::Task later = planned->task;
  planner::Plan rest;
  for (std::size_t i = 0; i < planned->plan.operators.size(); ++i) {
    if (i < 2) {
      later.initial_state =
          planner::successor(later, later.initial_state, planned->plan.operators[i]);
      continue;
    }
    rest.operators.push_back(planned->plan.operators[i]);
    rest.cost += later.operators[planned->plan.operators[i]].cost;
  }
  ExtendOptions own;
  own.agent = "rover-a";
  own.failures = model_at(mars_file("domains/mars/failures.json"), planned->pddl);
  ExtendOptions kept = own;
  ResourceLimits limits(std::nullopt, std::nullopt);
  kept.grounded_failures =
      std::make_shared<const GroundModel>(*own.failures, planned->pddl, limits);
  const std::vector<std::pair<const sas::Task*, const planner::Plan*>> plans = {
      {&planned->task, &planned->plan}, {&later, &rest}};
  for (const auto& [task, plan] : plans) {
    INFO("plan of " << plan->operators.size() << " steps");
    const TransitionSystem a = extend(*task, *plan, own, planned->pddl);
    const TransitionSystem b = extend(*task, *plan, kept, planned->pddl);
    CHECK(b.state(b.plan_state_ids[0]) == task->initial_state);
    REQUIRE(a.num_states() == b.num_states());
    CHECK(a.figures.failures.single_seeds > 0);
    CHECK(a.figures.failures.single_seeds == b.figures.failures.single_seeds);
    CHECK(a.figures.failures.mass == Approx(b.figures.failures.mass));
    CHECK(a.seed_labels == b.seed_labels);
    for (int id = 0; id < a.num_states(); ++id) CHECK(a.state(id) == b.state(id));
  }
}

TEST_CASE("a T' within a work budget holds the most likely failures first",
          "[reactive][failures][benchmarks]") {
  const auto benchmarks = test::benchmarks_dir();
  if (!benchmarks) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const auto planned = test::plan_pddl(*benchmarks / "satellite" / "domain.pddl",
                                       *benchmarks / "satellite" / "p05.pddl");
  REQUIRE(planned);
  ExtendOptions all;
  all.failures = model_at(mars_file("domains/satellite/failures.json"), planned->pddl);
  const TransitionSystem full = extend(planned->task, planned->plan, all, planned->pddl);
  CHECK_FALSE(full.figures.work_budget_hit);
  // The seeds of one event each: those the budget kept are at least as likely as those it
  // left out.
  auto single_seeds = [](const TransitionSystem& ts) {
    std::map<std::string, long long> out;
    for (int id = 0; id < ts.num_states(); ++id) {
      const int e = ts.seed_event[id];
      if (e < 0) continue;
      // "(event args)@step", and a second event after a space for a pair
      const std::string& label = ts.seed_labels[e];
      if (label.find(")@") != label.rfind(")@")) continue;
      out[label] = std::max(out[label], ts.seed_ppt[id]);
    }
    return out;
  };
  const auto every = single_seeds(full);
  // The smallest budget (doubling from 500) under which T' holds some of the seeds.
  ExtendOptions budgeted = all;
  std::map<std::string, long long> kept;
  std::optional<TransitionSystem> part;
  for (budgeted.work_budget = 500; budgeted.work_budget < full.figures.work && kept.empty();
       budgeted.work_budget *= 2) {
    part.emplace(extend(planned->task, planned->plan, budgeted, planned->pddl));
    kept = single_seeds(*part);
  }
  REQUIRE(!kept.empty());
  INFO("work budget " << budgeted.work_budget / 2 << " of " << full.figures.work);
  CHECK(part->figures.work_budget_hit);
  CHECK(part->num_states() < full.num_states());
  CHECK(part->figures.work < full.figures.work);
  long long least_kept = std::numeric_limits<long long>::max(), most_left = 0;
  for (const auto& [label, ppt] : kept) least_kept = std::min(least_kept, ppt);
  for (const auto& [label, ppt] : every)
    if (!kept.count(label)) most_left = std::max(most_left, ppt);
  CHECK(every.size() > kept.size());
  CHECK(most_left <= least_kept);
}

TEST_CASE("bad failure models are refused with the place and the reason", "[reactive][failures]") {
  // A probability outside [0, 1]: the key, located in the model file.
  std::string e = refusal(model_with(R"("events": {"block-path": {"probability": 1.5}})"));
  CHECK_THAT(e, Catch::Contains("model.json:1:"));
  CHECK_THAT(e, Catch::Contains("events.block-path.probability"));
  CHECK_THAT(e, Catch::Contains("[0, 1]"));
  e = refusal(model_with(R"("no_effect": {"default": -0.1})"));
  CHECK_THAT(e, Catch::Contains("no_effect.default"));
  e = refusal(model_with(R"("events": {"block-path": {"rate": -1}})"));
  CHECK_THAT(e, Catch::Contains("events.block-path.rate"));
  e = refusal(model_with(R"("events": {"block-path": {"probability": 0.1, "rate": 1}})"));
  CHECK_THAT(e, Catch::Contains("either"));
  // Names the domain does not have.
  e = refusal(model_with(R"("events": {"meteor": {"probability": 0.1}})"));
  CHECK_THAT(e, Catch::Contains("events.meteor"));
  CHECK_THAT(e, Catch::Contains("no action 'meteor'"));
  e = refusal(model_with(R"("no_effect": {"navigte": 0.1})"));
  CHECK_THAT(e, Catch::Contains("no_effect.navigte"));
  e = refusal(model_with(R"("events": {"block-path": {"probability": 0.1}},
                            "no_effect": {"block-path": 0.1})"));
  CHECK_THAT(e, Catch::Contains("is an event"));
  e = refusal(model_with(R"("evnets": {})"));
  CHECK_THAT(e, Catch::Contains("evnets"));

  // An unknown predicate in an event schema: the events file, line and column.
  const std::string events_head =
      "(define (domain mars-events)\n  (:requirements :strips :typing)\n";
  e = refusal(
      model_with(R"("events_file": "events.pddl", "events": {"gust": {"probability": 0.1}})"),
      events_head +
          "  (:action gust :parameters (?s - store)\n"
          "    :precondition (emptyy ?s) :effect (full ?s)))\n");
  CHECK_THAT(e, Catch::Contains("events.pddl:4:"));
  CHECK_THAT(e, Catch::Contains("emptyy"));
  // A schema that can never apply: the schema, located.
  e = refusal(
      model_with(R"("events_file": "events.pddl", "events": {"gust": {"probability": 0.1}})"),
      events_head +
          "  (:action gust :parameters (?s - store)\n"
          "    :precondition (and (empty ?s) (not (empty ?s))) :effect (full ?s)))\n");
  CHECK_THAT(e, Catch::Contains("events.pddl:3:"));
  CHECK_THAT(e, Catch::Contains("can never apply"));
  // A schema without a probability, one named like a domain action, a predicate declared.
  e = refusal(model_with(R"("events_file": "events.pddl")"),
              events_head + "  (:action gust :parameters (?s - store) :effect (full ?s)))\n");
  CHECK_THAT(e, Catch::Contains("events.pddl:3:"));
  CHECK_THAT(e, Catch::Contains("no probability"));
  e = refusal(
      model_with(R"("events_file": "events.pddl", "events": {"drop": {"probability": 0.1}})"),
      events_head + "  (:action drop :parameters (?s - store) :effect (full ?s)))\n");
  CHECK_THAT(e, Catch::Contains("events.pddl:3:"));
  CHECK_THAT(e, Catch::Contains("name of an action of the domain"));
  e = refusal(model_with(R"("events_file": "events.pddl")"),
              events_head + "  (:predicates (windy))\n)\n");
  CHECK_THAT(e, Catch::Contains("events.pddl:3:"));
  CHECK_THAT(e, Catch::Contains("declare the predicates in the domain"));
  // A good model reads.
  CHECK(refusal(model_with(
            R"("events": {"block-path": {"probability": 0.1}}, "no_effect": {"default": 0.05})")) ==
        "");
}

TEST_CASE("mars extend --failures refuses a bad model with exit 31 and writes nothing",
          "[reactive][failures][cli]") {
  test::TempDir dir;
  const auto domain = mars_file("domains/mars/domain.pddl").string();
  const auto problem = mars_file("problems/mars/paper.pddl").string();
  REQUIRE(test::run_mars({"-q", "plan", domain, problem, "-o", (dir / "plan.json").string()})
              .exit_code == 0);
  test::write_text(dir / "bad.json", model_with(R"("events": {"block-path": {"probability": 2}})"));
  const test::CommandOutput bad =
      test::run_mars({"extend", (dir / "plan.json").string(), "--failures",
                      (dir / "bad.json").string(), "-o", (dir / "ts.mars").string()});
  CHECK(bad.exit_code == 31);
  CHECK_THAT(bad.err, Catch::Contains("events.block-path.probability"));
  CHECK_FALSE(std::filesystem::exists(dir / "ts.mars"));

  const test::CommandOutput good = test::run_mars(
      {"extend", (dir / "plan.json").string(), "--agent", "rover-a", "--failures",
       mars_file("domains/mars/failures.json").string(), "-o", (dir / "ts.mars").string()});
  REQUIRE(good.exit_code == 0);
  CHECK_THAT(good.err, Catch::Contains("T' answers"));
  const test::CommandOutput answer =
      test::run_mars({"repair", (dir / "ts.mars").string(), "--state",
                      mars_file("problems/mars/blocked.json").string()});
  CHECK(answer.exit_code == 0);
  const nlohmann::json json = nlohmann::json::parse(answer.out);
  CHECK(json["status"] == "repaired");
  CHECK(json["located"]["event"]["actions"][0] == "(block-path dust-storm w2 w1)");
}

TEST_CASE("mars simulate --failures-world-only: the model's world, T' seeded without it",
          "[reactive][failures][cli]") {
  test::TempDir dir;
  const auto domain = mars_file("domains/mars/domain.pddl").string();
  const auto problem = mars_file("problems/mars/paper.pddl").string();
  const auto model = mars_file("domains/mars/failures.json").string();
  const test::CommandOutput alone =
      test::run_mars({"-q", "simulate", domain, problem, "--failures-world-only"});
  CHECK(alone.exit_code == 36);
  CHECK_THAT(alone.err, Catch::Contains("needs --failures"));

  // The world is the model's either way: the first seed with an event of the model has it
  // with --failures-world-only as well (the agents' T' then follow today's seeding, which
  // the run's figures do not show; bench/failures.py --sim-large compares the two).
  bool compared = false;
  for (int seed = 1; seed <= 30 && !compared; ++seed) {
    auto events_of = [&](bool world_only) {
      const auto path = dir / (std::to_string(seed) + (world_only ? "-world.jsonl" : ".jsonl"));
      std::vector<std::string> args = {
          "-q",       "simulate",   domain, problem,  "--agents",
          "rover-a",  "--failures", model,  "--seed", std::to_string(seed),
          "--events", path.string()};
      if (world_only) args.push_back("--failures-world-only");
      const test::CommandOutput run = test::run_mars(args);
      // 0: goal reached; 12: the run ended without it (a failure nobody could fix).
      REQUIRE((run.exit_code == 0 || run.exit_code == 12));
      return read_file(path.string());
    };
    const std::string with_model = events_of(false);
    const auto first = with_model.find("\"cause\":\"event (");
    if (first == std::string::npos) continue;
    const std::string cause = with_model.substr(first, with_model.find('"', first + 10) - first);
    const std::string world_only = events_of(true);
    CHECK_THAT(world_only, Catch::Contains(cause));
    compared = true;
  }
  CHECK(compared);
}
