// The reactive layer on the order a team really runs (issue 29): a step done late by the
// world counts as done for every party, a state where other agents are ahead is measured
// against the kernels of the steps still to run, and a help request names the broken link.
// Every answer with actions is executed on the PDDL from the observed state.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "planner/plan.h"
#include "reactive/observation/observation.h"
#include "reactive/observation/reground.h"
#include "reactive/repair/repair.h"
#include "reactive/team/assist.h"
#include "reactive/team/schedule.h"
#include "reactive/tprime/rejoins.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"
#include "validate/execution.h"
#include "validate/validator.h"

using namespace mars;
using namespace mars::reactive;
using nlohmann::json;

namespace {

#define BENCHMARKS_OR_SKIP(root)                                    \
  const auto root = test::benchmarks_dir();                         \
  if (!root) {                                                      \
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped"); \
    return;                                                         \
  }

// The plan's steps as PDDL actions ("(navigate rover-a w2 w1)").
std::vector<std::string> actions_of(const test::Planned& p) {
  std::vector<std::string> out;
  for (int op : p.plan.operators) out.push_back(planner::pddl_action(p.task.operators[op].name));
  return out;
}

int index_of(const std::vector<std::string>& actions, const std::string& action) {
  const auto it = std::find(actions.begin(), actions.end(), action);
  return it == actions.end() ? -1 : static_cast<int>(it - actions.begin());
}

// The world (true atoms) after `steps` of `actions` run on the PDDL from its initial state,
// in the order given.
std::vector<std::string> world_after(const std::filesystem::path& domain,
                                     const std::filesystem::path& problem,
                                     const std::vector<std::string>& actions,
                                     const std::vector<int>& steps) {
  const pddl::ParsedTask parsed = pddl::load_task(domain.string(), problem.string());
  validate::Execution world(parsed.domain, parsed.problem);
  int number = 0;
  for (int step : steps) {
    std::size_t pos = 0;
    const pddl::AtomText atom = pddl::read_atom(actions[step], pos, "action");
    const auto issue = world.apply({atom.name, atom.args, 0, 0}, ++number);
    REQUIRE_FALSE(issue.has_value());
  }
  return world.true_atoms();
}

std::vector<std::string> replaced(std::vector<std::string> atoms, const std::string& from,
                                  const std::string& to) {
  const auto it = std::find(atoms.begin(), atoms.end(), from);
  REQUIRE(it != atoms.end());
  *it = to;
  return atoms;
}

}  // namespace

TEST_CASE("Rejoins: the done steps first, then the rest in plan order, with their kernels",
          "[reactive][partial-order]") {
  const auto planned = test::plan_pddl(test::source_dir() / "domains/mars/domain.pddl",
                                       test::source_dir() / "problems/mars/team.pddl");
  REQUIRE(planned);
  ExtendOptions options;
  options.agent = "rover-a";
  options.team = {"rover-a", "rover-b", "lander-l"};
  const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
  const int n = ts.plan_length();
  REQUIRE(n >= 3);
  // The first steps done: T''s own kernels.
  const Rejoins prefix = Rejoins::of_done(ts, std::vector<char>(n, 0));
  CHECK(prefix.total_order());
  CHECK(prefix.kernels() == ts.kernels);
  // The last step done before the others: a valid order only if nothing it follows is left.
  const std::vector<std::string> actions = actions_of(*planned);
  std::vector<char> done(n, 0);
  int ahead = -1;
  const Schedule schedule = schedule_plan(ts.task(), ts.plan.operators, {});
  for (int i = n - 1; i > 0 && ahead < 0; --i)
    if (schedule.after[i].empty()) ahead = i;
  if (ahead < 0) {
    WARN("every step of this plan follows another: nothing can run ahead");
    return;
  }
  done[ahead] = 1;
  const Rejoins r = Rejoins::of_done(ts, done);
  CHECK_FALSE(r.total_order());
  CHECK(r.first() == 1);
  CHECK(r.step_at(0) == ahead);
  CHECK(r.position_of(ahead) == -1);
  // Its kernel at the first position is the goal regressed through the other steps: the
  // state after the step that ran ahead satisfies it.
  const auto states =
      planner::execute(ts.task(), ts.task().initial_state, {ts.plan.operators[ahead]});
  CHECK(satisfies(states.back(), r.kernel(r.first())));
  CHECK(r.suffix_cost(r.first()) ==
        ts.suffix_cost[0] - ts.task().operators[ts.plan.operators[ahead]].cost);
  // A step done alone that cannot run from the start does not fit the plan's order.
  int late = -1;
  for (int i = n - 1; i >= 0 && late < 0; --i)
    if (!planner::is_applicable(ts.task(), ts.task().initial_state, ts.plan.operators[i])) late = i;
  REQUIRE(late >= 0);
  std::vector<char> bad(n, 0);
  bad[late] = 1;
  CHECK_THROWS_AS(Rejoins::of_done(ts, bad), UsageError);
}

TEST_CASE("a state where another agent is ahead is on the plan of the steps still to run",
          "[reactive][partial-order]") {
  const auto domain = test::source_dir() / "domains/mars/domain.pddl";
  const auto problem = test::source_dir() / "problems/mars/team.pddl";
  const auto planned = test::plan_pddl(domain, problem);
  REQUIRE(planned);
  const std::vector<std::string> actions = actions_of(*planned);
  ExtendOptions options;
  options.agent = "rover-a";
  options.team = {"rover-a", "rover-b", "lander-l"};
  const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
  const RepairContext ctx(ts);
  // Rover B's steps run first (it is ahead); rover A has done nothing yet.
  std::vector<int> b_steps;
  for (int i = 0; i < ts.plan_length(); ++i)
    if (actions[i].find("rover-b") != std::string::npos) b_steps.push_back(i);
  REQUIRE_FALSE(b_steps.empty());
  REQUIRE(b_steps.front() > 0);  // rover A's steps come first in the plan's order
  const std::vector<std::string> world = world_after(domain, problem, actions, b_steps);
  RepairQuery query;
  query.observation = ctx.observations().read(test::observed(world), "the team's world");
  query.infer_done = false;
  // The plan's total order knows no such state: no kernel K_i holds.
  const RepairAnswer total = repair(ctx, query);
  CHECK(total.on_plan_step == -1);
  // Told which steps are done: on the plan, the rest is rover A's steps.
  query.done.assign(ts.plan_length(), 0);
  for (int i : b_steps) query.done[i] = 1;
  const RepairAnswer told = repair(ctx, query);
  CHECK(told.status == RepairStatus::OnPlan);
  std::vector<int> rest;
  for (int i = 0; i < ts.plan_length(); ++i)
    if (!query.done[i]) rest.push_back(i);
  CHECK(told.rest_steps == rest);
  const auto checked = test::check_in_world(ts, query.observation, told);
  INFO(checked.to_text());
  CHECK(checked.valid);
  // Not told: the steps the state shows done are found.
  RepairQuery untold;
  untold.observation = query.observation;
  const RepairAnswer found = repair(ctx, untold);
  CHECK(found.status == RepairStatus::OnPlan);
  CHECK(found.done_inferred == b_steps);
  CHECK(found.rest_steps == rest);
  // And with a failure on top (a storm blew rover A to w3), one repair away, not needs-help.
  const std::vector<std::string> blown = replaced(world, "(at rover-a w2)", "(at rover-a w3)");
  query.observation = ctx.observations().read(test::observed(blown), "the team's world");
  const RepairAnswer around = repair(ctx, query);
  CHECK(back_on_plan(around));
  CHECK_FALSE(around.recovery.empty());
  const auto around_checked = test::check_in_world(ts, query.observation, around);
  INFO(around_checked.to_text());
  CHECK(around_checked.valid);
}

TEST_CASE(
    "logistics00 p05: a package that arrives a tick after its unload did nothing deadlocks "
    "nobody",
    "[reactive][partial-order][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  test::TempDir dir;
  const std::string domain = (*root / "logistics00/domain.pddl").string();
  const std::string problem = (*root / "logistics00/p05.pddl").string();
  // The unload has no effect, and the package is at the airport a tick later anyway.
  const std::string scenario = (dir / "late.json").string();
  test::write_text(scenario,
                   R"x({"events":[{"tick":3,"no_effect":"(unload-truck obj11 tru1 apt1)"},)x"
                   R"x({"tick":4,"remove":"(in obj11 tru1)"},)x"
                   R"x({"tick":4,"set":"(at obj11 apt1)","value":true}]})x");
  for (const char* strategy : {"paper", "replan"}) {
    const std::string events = (dir / (std::string(strategy) + ".jsonl")).string();
    const auto run = test::run_mars_within(
        {"simulate", domain, problem, "--agent-type", "truck,airplane", "--scenario", scenario,
         "--strategy", strategy, "--max-ticks", "80", "--events", events},
        std::chrono::seconds(120));
    INFO(strategy << ": " << run.err);
    REQUIRE(run.exit_code == 0);
    const json summary = json::parse(run.out);
    CHECK(summary["status"] == "goal-reached");
    CHECK(summary["ticks"].get<int>() < 40);
    // The world the run logged reaches the goal, replayed apart from the simulator.
    const auto replay = test::run_mars({"validate", domain, problem, "--events", events});
    INFO(replay.out << replay.err);
    CHECK(replay.exit_code == 0);
  }
}

TEST_CASE("logistics00 p05: the airplane asks for the broken link, and the truck gives it",
          "[reactive][partial-order][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto domain = *root / "logistics00/domain.pddl";
  const auto problem = *root / "logistics00/p05.pddl";
  const auto planned = test::plan_pddl(domain, problem);
  REQUIRE(planned);
  const std::vector<std::string> actions = actions_of(*planned);
  // Where truck 2 has brought obj22 to the airport, and the airplane is to load it there.
  const int unload = index_of(actions, "(unload-truck obj22 tru2 apt2)");
  const int load = index_of(actions, "(load-airplane obj22 apn1 apt2)");
  REQUIRE(unload >= 0);
  REQUIRE(load > unload);
  std::vector<int> prefix;
  for (int i = 0; i <= unload; ++i) prefix.push_back(i);
  // obj22 is back at pos2 (dropped where it came from).
  const std::vector<std::string> world =
      replaced(world_after(domain, problem, actions, prefix), "(at obj22 apt2)", "(at obj22 pos2)");
  const std::vector<std::string> team = {"tru1", "tru2", "tru3", "apn1"};
  ExtendOptions options;
  options.agent = "apn1";
  options.team = team;
  const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
  const RepairContext ctx(ts);
  RepairQuery query;
  query.observation = ctx.observations().read(test::observed(world), "the team's world");
  query.at_step = unload + 1;
  const RepairAnswer answer = repair(ctx, query);
  CHECK(answer.status == RepairStatus::NeedsHelp);
  // The fluent the airplane's next step needs, and who can make it true.
  REQUIRE(answer.help.size() == 1);
  CHECK(answer.help[0].atom == "(at obj22 apt2)");
  CHECK_THAT(answer.help[0].action, Catch::Contains("tru2"));
  // The same when the step is not given: the state is a seed of T' at that step.
  RepairQuery untold;
  untold.observation = query.observation;
  const RepairAnswer again = repair(ctx, untold);
  REQUIRE(again.help.size() == 1);
  CHECK(again.help[0].atom == "(at obj22 apt2)");
}

TEST_CASE(
    "logistics00 p05: a helper whose help is its own next step, the team ahead of the plan's "
    "order, gets back onto the steps still to run when told which are done",
    "[reactive][partial-order][team][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto domain = *root / "logistics00/domain.pddl";
  const auto problem = *root / "logistics00/p05.pddl";
  const auto planned = test::plan_pddl(domain, problem);
  REQUIRE(planned);
  const std::vector<std::string> actions = actions_of(*planned);
  const std::vector<std::string> team = {"tru1", "tru2", "tru3", "apn1"};
  ExtendOptions options;
  options.team = team;
  options.agent = "tru3";
  const TransitionSystem helper_ts = extend(planned->task, planned->plan, options, planned->pddl);
  const RepairContext helper(helper_ts);
  const int n = helper_ts.plan_length();
  // tru3's first load is not done; every step before it is, and so is every later step of
  // the other agents that the plan's order lets run before it (they are ahead, some so far
  // that what their first steps made true was used since: the state alone does not show
  // which steps ran).
  int load = -1;
  for (int i = 0; i < n && load < 0; ++i)
    if (actions[i].rfind("(load-truck ", 0) == 0 && actions[i].find(" tru3 ") != std::string::npos)
      load = i;
  REQUIRE(load >= 0);
  std::vector<char> done(n, 0);
  for (int i = 0; i < load; ++i) done[i] = 1;
  int ahead = -1;
  for (int j = load + 1; j < n; ++j) {
    if (actions[j].find("tru3") != std::string::npos) continue;
    std::vector<char> candidate = done;
    candidate[j] = 1;
    try {
      (void)Rejoins::of_done(helper_ts, candidate);
      if (ahead < 0) ahead = j;
      done = candidate;
    } catch (const UsageError&) {
    }
  }
  REQUIRE(ahead > load);
  INFO("done: " << std::count(done.begin(), done.end(), 1) << " of " << n << ", load " << load);
  std::vector<int> steps;
  for (int i = 0; i < n; ++i)
    if (done[i]) steps.push_back(i);
  const std::vector<std::string> world = world_after(domain, problem, actions, steps);
  // The load's add: what another agent asks tru3 for.
  std::size_t pos = 0;
  const pddl::AtomText step = pddl::read_atom(actions[load], pos, "action");
  const std::string fluent = "(in " + step.args[0] + " tru3)";
  const std::string asker = actions[ahead].find("apn1") != std::string::npos ? "apn1" : "tru1";

  AssistRequest request;
  request.from = asker;
  request.fluents = {fluent};
  request.done = done;
  const std::vector<HelperInput> helpers = {
      {&helper, helper.observations().read(test::observed(world), "the team's world"), "tru3"}};
  ResourceLimits limits(std::nullopt, std::nullopt);
  const AssistAnswer answer = assist(request, helpers, {}, limits);
  REQUIRE(answer.status == AssistStatus::Helped);
  const HelperAnswer& h = answer.helpers[answer.chosen];
  // Its path is the load, and its way back is the steps still to run: nothing in front.
  REQUIRE(h.path.size() == 1);
  CHECK(planner::pddl_action(helper_ts.task().operators[h.path[0]].name) == actions[load]);
  REQUIRE(h.back);
  CHECK(h.back->status == RepairStatus::OnPlan);
  CHECK(answer.complete);
  // The continuation (the help, then every step not done) reaches the goal on the PDDL.
  const pddl::ParsedTask observed_task =
      pddl::load_task_text(planned->pddl.domain, planned->pddl.domain_file,
                           problem_from_state(planned->pddl, world), "observed.pddl");
  std::string plan;
  for (const std::string& a : answer.continuation) plan += a + "\n";
  const auto report =
      validate::validate_plan_text(observed_task.domain, observed_task.problem, plan, "help.plan");
  INFO((report.issues.empty() ? std::string() : report.issues[0].message));
  CHECK(report.valid);
  CHECK(answer.continuation.size() == static_cast<std::size_t>(n - steps.size()));
}
