// Agents and execution-execution coordination on the team problem (problems/mars/team.pddl)
// and on benchmark domains with several agents: the team a task implies, the schedule and
// monitor parameters of a plan, help between agents (`assist`), and every answer executed
// on the PDDL from the observed state.
#include "reactive/agents/team.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.h"
#include "core/file_io.h"
#include "parser/parser.h"
#include "planner/plan.h"
#include "reactive/execution/replanning.h"
#include "reactive/observation/observed_state.h"
#include "reactive/observation/reground.h"
#include "reactive/team/assist.h"
#include "reactive/team/schedule.h"
#include "reactive/team/team_json.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

std::filesystem::path mars_file(const std::string& name) { return test::source_dir() / name; }
const std::vector<std::string> kTeam = {"rover-a", "rover-b", "lander-l"};

int var_of(const sas::Task& task, const std::string& atom) {
  for (int v = 0; v < task.num_variables(); ++v)
    for (const std::string& value : task.variables[v].values)
      if (sas::value_name_to_pddl(value) == atom) return v;
  return -1;
}

std::string action(const sas::Task& task, int op) {
  return planner::pddl_action(task.operators[op].name);
}

// Actions (PDDL) executed on the PDDL from the observed state.
validate::ValidationReport valid_in_world(const sas::PddlText& pddl,
                                          const std::vector<std::string>& true_atoms,
                                          const std::vector<std::string>& actions) {
  const pddl::ParsedTask task = pddl::load_task_text(
      pddl.domain, pddl.domain_file, problem_from_state(pddl, true_atoms), "observed.pddl");
  std::string plan;
  for (const std::string& a : actions) plan += a + "\n";
  return validate::validate_plan_text(task.domain, task.problem, plan, "continuation.plan");
}

// The team problem planned, and each agent's T' built on its own plan file's options.
struct TeamFixture {
  test::Planned planned;
  Team team;
  std::vector<TransitionSystem> systems;  // one per agent, in kTeam order
  std::vector<std::unique_ptr<RepairContext>> contexts;

  TeamFixture() {
    auto p = test::plan_pddl(mars_file("domains/mars/domain.pddl"),
                             mars_file("problems/mars/team.pddl"));
    REQUIRE(p);
    planned = std::move(*p);
    team = make_team(planned.task, resolve_agents({kTeam, {}}, planned.pddl, planned.task));
    systems.reserve(kTeam.size());
    for (const std::string& agent : kTeam) {
      ExtendOptions options;
      options.agent = agent;
      options.team = kTeam;
      systems.push_back(extend(planned.task, planned.plan, options, planned.pddl));
    }
    for (const TransitionSystem& ts : systems)
      contexts.push_back(std::make_unique<RepairContext>(ts));
  }

  Observation observe(int agent, const std::string& state_file) const {
    const std::string path = mars_file(state_file).string();
    return contexts[agent]->observations().read(read_state_json_file(path), path);
  }
};

}  // namespace

TEST_CASE("the team problem: agents, shared variables, schedule and monitors", "[reactive][team]") {
  auto planned =
      test::plan_pddl(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/team.pddl"));
  REQUIRE(planned);
  const sas::Task& task = planned->task;
  // By type: the rovers, in the problem's order; by name: as given.
  CHECK(resolve_agents({{}, {"rover"}}, planned->pddl, task) ==
        std::vector<std::string>{"rover-a", "rover-b"});
  const Team team = make_team(task, resolve_agents({kTeam, {}}, planned->pddl, task));
  for (int op = 0; op < task.num_operators(); ++op) {
    const std::string name = task.operators[op].name;
    INFO(name);
    if (name.rfind("block-path", 0) == 0) CHECK(team.owner[op] == -1);  // the storm is nobody
    if (name.rfind("relocate", 0) == 0) CHECK(team.owner[op] == 2);
    // The acting agent is the first agent argument: a rover's message to the lander is the rover's.
    if (name.rfind("communicate", 0) == 0)
      CHECK(team.owner[op] == (name.find("rover-a") != std::string::npos ? 0 : 1));
  }
  CHECK(team.unowned_operators().size() == 7);  // the storm's block-path, one per road
  // Shared: what both rovers can change, the lander's place every rover reads; private:
  // where a rover is and its store.
  const int rock_sent = var_of(task, "(communicated-rock-data w1)");
  const int lander = var_of(task, "(at-lander lander-l w5)");
  const int rover_a_at = var_of(task, "(at rover-a w2)");
  const int store_a = var_of(task, "(empty rover-a-store)");
  REQUIRE(rock_sent >= 0);
  REQUIRE(lander >= 0);
  CHECK(team.touched_by[rock_sent] == std::vector<int>{0, 1});
  CHECK(team.touched_by[lander] == std::vector<int>{0, 1, 2});
  CHECK_FALSE(team.is_shared(rover_a_at));
  CHECK_FALSE(team.is_shared(store_a));

  // The plan: rover A's three steps and rover B's two run side by side.
  const std::vector<int>& plan = planned->plan.operators;
  const Schedule schedule = schedule_plan(task, plan);
  std::vector<int> a_times, b_times;
  for (std::size_t i = 0; i < plan.size(); ++i)
    (team.owner[plan[i]] == 0 ? a_times : b_times).push_back(schedule.time[i]);
  CHECK(a_times == std::vector<int>{0, 1, 2});
  CHECK(b_times == std::vector<int>{0, 1});
  CHECK(schedule.makespan == 3);
  // Rover A's navigation needs the road w2-w1 from the start to its step: a monitor
  // parameter <(path w2 w1), 0, 0> on a shared variable, produced by the initial state.
  bool road_monitor = false;
  for (const CausalLink& link : schedule.links) {
    const MonitorParameter m = monitor_of(schedule, link);
    if (fact_atom(task, m.fact) != "(path w2 w1)") continue;
    road_monitor = true;
    CHECK(m.producer == kInitialState);
    CHECK(m.from == 0);
    CHECK(m.to == schedule.time[m.consumer]);
    CHECK(team.owner[plan[m.consumer]] == 0);
  }
  CHECK(road_monitor);
  // Every interval is well formed: produced before it is consumed.
  for (const CausalLink& link : schedule.links)
    CHECK(monitor_of(schedule, link).from <= monitor_of(schedule, link).to);
}

TEST_CASE("the road of rover A blocked: rover B's help is found and reaches every goal",
          "[reactive][team]") {
  TeamFixture t;
  const Observation seen = t.observe(0, "problems/mars/team-blocked.json");
  RepairQuery query;
  query.observation = seen;
  const RepairAnswer alone = repair(*t.contexts[0], query);
  CHECK(alone.status == RepairStatus::NeedsHelp);
  REQUIRE(alone.help.size() == 1);
  CHECK(alone.help[0].atom == "(communicated-rock-data w1)");

  AssistRequest request{"rover-a", {alone.help[0].atom}};
  std::vector<HelperInput> helpers = {
      {t.contexts[1].get(), t.observe(1, "problems/mars/team-blocked.json"), "b"},
      {t.contexts[2].get(), t.observe(2, "problems/mars/team-blocked.json"), "l"}};
  ResourceLimits limits(std::nullopt, std::nullopt);
  const AssistAnswer answer = assist(request, helpers, {}, limits);
  REQUIRE(answer.status == AssistStatus::Helped);
  CHECK(answer.helpers[answer.chosen].agent == "rover-b");
  CHECK(answer.helpers[1].verdict == HelpVerdict::Cannot);  // the lander cannot send data
  for (int op : answer.helpers[0].path) CHECK(t.team.owner[op] == 1);
  const auto report = valid_in_world(t.planned.pddl, seen.true_atoms, answer.continuation);
  INFO((report.issues.empty() ? std::string() : report.issues[0].message));
  CHECK(report.valid);

  // "never": nobody will, and the team's replan from the observed state is valid.
  AssistOptions never;
  never.policy = Policy::Never;
  const AssistAnswer replanned = assist_then_replan(request, helpers, never, limits);
  CHECK(replanned.helpers[0].verdict == HelpVerdict::WillNot);
  REQUIRE(replanned.status == AssistStatus::Replanned);
  CHECK(valid_in_world(t.planned.pddl, seen.true_atoms, replanned.replan_actions).valid);
  CHECK(assist(request, helpers, never, limits).status == AssistStatus::NeedsReplan);
}

TEST_CASE("the lander moved out of sight too: nobody helps alone, the team replans",
          "[reactive][team]") {
  TeamFixture t;
  const std::string state = "problems/mars/team-blocked-moved.json";
  const Observation seen = t.observe(0, state);
  AssistRequest request{"rover-a", {"(communicated-rock-data w1)"}};
  std::vector<HelperInput> helpers = {{t.contexts[1].get(), t.observe(1, state), "b"},
                                      {t.contexts[2].get(), t.observe(2, state), "l"}};
  AssistOptions options;
  ResourceLimits limits(std::nullopt, std::nullopt);
  const AssistAnswer answer = assist_then_replan(request, helpers, options, limits);
  CHECK(answer.helpers[0].verdict == HelpVerdict::Cannot);
  CHECK(answer.helpers[1].verdict == HelpVerdict::Cannot);
  REQUIRE(answer.status == AssistStatus::Replanned);
  // The new plan uses the lander and rover B, never the storm, and holds in the world.
  const auto uses = [&](const std::string& prefix) {
    return std::any_of(answer.replan_actions.begin(), answer.replan_actions.end(),
                       [&](const std::string& a) { return a.rfind(prefix, 0) == 0; });
  };
  CHECK(uses("(relocate lander-l"));
  CHECK_FALSE(uses("(block-path"));
  CHECK(valid_in_world(t.planned.pddl, seen.true_atoms, answer.replan_actions).valid);
}

TEST_CASE("an agent's T' covers its own steps, with its own actions", "[reactive][team]") {
  TeamFixture t;
  for (int a = 0; a < 3; ++a) {
    const TransitionSystem& ts = t.systems[a];
    const std::vector<int>& plan = ts.plan.operators;
    for (std::size_t i = 0; i < ts.figures.steps.size(); ++i) {
      const auto& step = ts.figures.steps[i];
      if (t.team.owner[plan[i]] != a) CHECK(step.no_effect.seeds + step.exogenous.seeds == 0);
    }
    for (int s = 0; s < ts.num_states(); ++s)
      if (ts.next_op[s] >= 0 && static_cast<StateKind>(ts.kind[s]) != StateKind::Plan)
        CHECK(t.team.owner[ts.next_op[s]] == a);
  }
}

TEST_CASE("assist refuses requests the team cannot take", "[reactive][team]") {
  TeamFixture t;
  const std::string state = "problems/mars/team-blocked.json";
  std::vector<HelperInput> helpers = {{t.contexts[1].get(), t.observe(1, state), "b"}};
  ResourceLimits limits(std::nullopt, std::nullopt);
  auto code_of = [&](const AssistRequest& r, std::vector<HelperInput> h) {
    try {
      assist(r, h, {}, limits);
    } catch (const Error& e) {
      return e.code();
    }
    return ExitCode::Success;
  };
  // Rover A's position is its own: nobody shares it.
  CHECK(code_of({"rover-a", {"(at rover-a w1)"}}, helpers) == ExitCode::BadInput);
  CHECK(code_of({"rover-a", {"(frob w1)"}}, helpers) == ExitCode::BadInput);
  CHECK(code_of({"rover-c", {"(communicated-rock-data w1)"}}, helpers) == ExitCode::BadUsage);
  CHECK(code_of({"rover-b", {"(communicated-rock-data w1)"}}, helpers) == ExitCode::BadUsage);
  // A T' of another task: the helpers' answers could not be merged.
  auto other =
      test::plan_pddl(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/p03.pddl"));
  REQUIRE(other);
  ExtendOptions options;
  options.agent = "rover-b";
  options.team = kTeam;
  const TransitionSystem foreign = extend(other->task, other->plan, options, other->pddl);
  const RepairContext foreign_context(foreign);
  helpers.push_back(
      {&foreign_context, observation_of_state(foreign.task().initial_state), "p03.mars"});
  CHECK(code_of({"rover-a", {"(communicated-rock-data w1)"}}, helpers) == ExitCode::BadInput);
}

TEST_CASE("benchmark teams: the projected plans, run together by the schedule, reach the goal",
          "[reactive][team][benchmarks]") {
  if (!test::benchmarks_dir()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  // Typed domains by their agent types; untyped ones by their type predicates.
  const std::vector<std::pair<std::string, std::vector<std::string>>> domains = {
      {"rovers", {"rover"}},
      {"satellite", {"satellite"}},
      {"transport", {"vehicle"}},
      {"logistics00", {"truck", "airplane"}},
      {"depot", {"truck", "hoist"}}};
  std::mt19937 random(7);
  int checked = 0, parallel = 0;
  for (const test::BenchmarkInstance& inst : test::benchmark_instances()) {
    const auto it = std::find_if(domains.begin(), domains.end(),
                                 [&](const auto& d) { return d.first == inst.domain_name; });
    if (it == domains.end() || inst.problem_name > "p04") continue;
    INFO(inst.domain_name << "/" << inst.problem_name);
    const auto planned = test::plan_pddl(inst.domain, inst.problem, 10);
    if (!planned) continue;
    const Team team =
        make_team(planned->task, resolve_agents({{}, {it->second}}, planned->pddl, planned->task));
    const std::vector<int>& plan = planned->plan.operators;
    const Schedule schedule = schedule_plan(planned->task, plan);
    CHECK(team.agents.size() >= 1);
    CHECK(schedule.makespan <= static_cast<int>(plan.size()));
    if (schedule.makespan < static_cast<int>(plan.size())) ++parallel;
    // Any order within a time step: plan order, reversed, shuffled.
    for (int variant = 0; variant < 3; ++variant) {
      std::vector<int> ops = linearize(schedule, plan, variant == 1);
      if (variant == 2) {
        std::vector<int> index(plan.size());
        for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<int>(i);
        std::shuffle(index.begin(), index.end(), random);
        std::stable_sort(index.begin(), index.end(),
                         [&](int a, int b) { return schedule.time[a] < schedule.time[b]; });
        ops.clear();
        for (int i : index) ops.push_back(plan[i]);
      }
      std::vector<std::string> actions;
      for (int op : ops) actions.push_back(action(planned->task, op));
      const pddl::ParsedTask parsed =
          pddl::load_task_text(planned->pddl.domain, planned->pddl.domain_file,
                               planned->pddl.problem, planned->pddl.problem_file);
      std::string text;
      for (const std::string& a : actions) text += a + "\n";
      const auto report =
          validate::validate_plan_text(parsed.domain, parsed.problem, text, "team.plan");
      INFO("variant " << variant);
      CHECK(report.valid);
    }
    ++checked;
  }
  CHECK(checked >= 16);   // 5 domains, p01..p04
  CHECK(parallel >= 10);  // agents' steps do run side by side
}

TEST_CASE("mars plan --agents, extend, repair and assist chain in a script",
          "[reactive][team][cli]") {
  test::TempDir dir;
  const std::string domain = mars_file("domains/mars/domain.pddl").string();
  const std::string problem = mars_file("problems/mars/team.pddl").string();
  const std::string state = mars_file("problems/mars/team-blocked.json").string();
  auto r = test::run_mars({"-q", "plan", domain, problem, "--agents", "rover-a,rover-b,lander-l",
                           "--team-dir", dir.path().string(), "-o", (dir / "plan.json").string()});
  REQUIRE(r.exit_code == 0);
  const auto summary = nlohmann::json::parse(r.out);
  CHECK(summary["makespan"] == 3);
  for (const std::string& agent : kTeam) {
    r = test::run_mars({"-q", "extend", (dir / (agent + ".json")).string(), "-o",
                        (dir / (agent + ".mars")).string()});
    REQUIRE(r.exit_code == 0);
  }
  r = test::run_mars({"-q", "repair", (dir / "rover-a.mars").string(), "--state", state});
  CHECK(r.exit_code == 12);
  test::write_text(dir / "need.json", r.out);
  r = test::run_mars({"-q", "assist", "--helper", (dir / "rover-b.mars").string(), "--helper",
                      (dir / "lander-l.mars").string(), "--state", state, "--request",
                      (dir / "need.json").string(), "--write-problem",
                      (dir / "observed.pddl").string()});
  REQUIRE(r.exit_code == 0);
  const auto answer = nlohmann::json::parse(r.out);
  CHECK(answer["chosen"] == "rover-b");
  std::string plan;
  for (const auto& a : answer["continuation"]) plan += a.get<std::string>() + "\n";
  test::write_text(dir / "continuation.plan", plan);
  r = test::run_mars({"-q", "validate", domain, (dir / "observed.pddl").string(),
                      (dir / "continuation.plan").string()});
  CHECK(r.exit_code == 0);
  // Policy never: nobody helps, exit 12, and the answer says replanning is needed.
  r = test::run_mars({"-q", "assist", "--helper", (dir / "rover-b.mars").string(), "--state", state,
                      "--request", (dir / "need.json").string(), "--policy", "never"});
  CHECK(r.exit_code == 12);
  CHECK(nlohmann::json::parse(r.out)["status"] == "needs-replan");
  // Bad agents: exit 36 with the name.
  r = test::run_mars({"agents", domain, problem, "--agents", "rover-z"});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Catch::Contains("'rover-z' is no object"));
  r = test::run_mars({"agents", domain, problem, "--agent-type", "camera"});
  CHECK(r.exit_code == 36);
  r = test::run_mars({"-q", "agents", domain, problem, "--agent-type", "rover,lander"});
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.out)["agents"].size() == 3);
}

TEST_CASE("CoDMAP MA-PDDL: the agents are the :agent objects, every action has its agent",
          "[reactive][team][benchmarks]") {
  const auto root = test::benchmarks_dir();
  const auto ma = root ? root->parent_path() / "benchmarks-ma" : std::filesystem::path();
  if (!root || !std::filesystem::is_directory(ma)) {
    WARN("benchmarks-ma not found next to the benchmarks: skipped");
    return;
  }
  int checked = 0;
  for (const char* domain : {"rovers", "satellites", "logistics00", "depot"}) {
    for (const char* problem : {"p01", "p02"}) {
      INFO(domain << " " << problem);
      const auto planned = test::plan_pddl(ma / domain / "domain.pddl",
                                           ma / domain / (std::string(problem) + ".pddl"), 30);
      REQUIRE(planned);
      // No --agents and no --agent-type: the types of the actions' :agent parameters.
      const Team team = make_team(planned->task, resolve_agents({}, planned->pddl, planned->task));
      CHECK(team.agents.size() >= 2);
      CHECK(team.unowned_operators().empty());
      const Schedule schedule = schedule_plan(planned->task, planned->plan.operators);
      std::string text;
      for (int op : linearize(schedule, planned->plan.operators, true))
        text += action(planned->task, op) + "\n";
      const pddl::ParsedTask parsed =
          pddl::load_task_text(planned->pddl.domain, planned->pddl.domain_file,
                               planned->pddl.problem, planned->pddl.problem_file);
      CHECK(validate::validate_plan_text(parsed.domain, parsed.problem, text, "team.plan").valid);
      ++checked;
    }
  }
  CHECK(checked == 8);
}
