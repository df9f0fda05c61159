// The execution architecture end to end (`simulate`): scripted and seeded failures on the
// team problem and on benchmark domains, recovered in the paper's order (T', online search,
// another agent, replanning), and runs that end with the goal true in the simulated world.
#include "reactive/control/simulate.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "reactive/agents/team.h"
#include "reactive/control/simulation.h"
#include "reactive/transport/bus.h"
#include "tests/support/test_support.h"
#include "validate/execution.h"

using namespace mars;
using namespace mars::reactive;

namespace {

std::filesystem::path mars_file(const std::string& name) { return test::source_dir() / name; }

sas::PddlText pddl_of(const std::filesystem::path& domain, const std::filesystem::path& problem) {
  return {domain.string(), problem.string(), read_file(domain.string()),
          read_file(problem.string())};
}

SimulateResult run(const sas::PddlText& pddl, SimulateOptions options,
                   std::vector<Message>* log = nullptr) {
  InProcessBus transport([&](const Message& m) {
    if (log) log->push_back(m);
  });
  ResourceLimits limits(std::nullopt, std::nullopt);
  return simulate(pddl, options, transport, limits);
}

std::vector<ScenarioEvent> scenario_of(const sas::PddlText& pddl, const std::string& name,
                                       int max_ticks) {
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  return read_scenario(mars_file("problems/mars/" + name).string(), parsed.domain, parsed.problem,
                       max_ticks);
}

// Who fixed each failure, in order.
std::vector<std::pair<std::string, FixedBy>> fixes_of(const SimulateResult& result) {
  std::vector<std::pair<std::string, FixedBy>> out;
  for (const FailureRecord& f : result.failures) out.emplace_back(f.agent, f.fixed_by);
  return out;
}

// The world a run's log says it made, replayed apart from Control: the problem's initial
// state, every event, and every action that ran and had its effect (the first
// "observation" of the same action after it says whether it had). True when the goal holds
// in it.
bool goal_holds_in_replay(const sas::PddlText& pddl, const std::vector<Message>& log) {
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  validate::Execution world(parsed.domain, parsed.problem);
  for (std::size_t k = 0; k < log.size(); ++k) {
    const Message& m = log[k];
    if (m.kind == MessageKind::Event && m.body.contains("atom"))
      world.set_atom(m.body["atom"], m.body["value"]);
    if (m.kind != MessageKind::Act) continue;
    // What became of the act: the first observation of the same action after it.
    bool no_effect = false;
    for (std::size_t j = k + 1; j < log.size(); ++j)
      if (log[j].kind == MessageKind::Observation && log[j].body.contains("effect") &&
          log[j].body["action"] == m.body["action"]) {
        no_effect = log[j].body["effect"] == "none";
        break;
      }
    if (no_effect) continue;
    std::size_t pos = 0;
    const std::string text = m.body["action"];
    const pddl::AtomText atom = pddl::read_atom(text, pos, "action");
    if (world.apply({atom.name, atom.args, 0, 0}, static_cast<int>(k))) return false;
  }
  return world.goal_holds();
}

}  // namespace

TEST_CASE("the team scenario: T', online search, another agent and replanning, in order",
          "[reactive][simulate]") {
  const auto pddl =
      pddl_of(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/team.pddl"));
  SimulateOptions options;
  options.parties.team = {"rover-a", "rover-b", "lander-l"};
  options.scenario = scenario_of(pddl, "team-scenario.json", options.max_ticks);
  std::vector<Message> log;
  const SimulateResult result = run(pddl, options, &log);
  CHECK(result.goal_reached);
  CHECK(goal_holds_in_replay(pddl, log));
  const auto seen = fixes_of(result);
  // Rover A's first move does nothing: it tries again; rover B is
  // blown to w3: from T', back to w4 (rover A moves on meanwhile); the lander moves away:
  // rover A, whose message needs it, asks the lander, who moves back; then the lander goes
  // where only w2 sees it, w5 is no landing site any more and a road w1-w2 opens that the
  // task has not: the world left the task, and rover A's planning agent replans.
  const std::vector<std::pair<std::string, FixedBy>> expected = {{"rover-a", FixedBy::Retry},
                                                                 {"rover-b", FixedBy::TPrime},
                                                                 {"rover-a", FixedBy::OtherAgent},
                                                                 {"rover-a", FixedBy::Replan}};
  CHECK(seen == expected);
  CHECK(result.plans_made == 2);
  // The lander's help went through the transport as a request and an answer.
  const auto count = [&](MessageKind kind) {
    return std::count_if(log.begin(), log.end(), [&](const Message& m) { return m.kind == kind; });
  };
  // Only the lander's actions can move the lander (relaxed reachability): rover B is not
  // asked.
  CHECK(count(MessageKind::HelpRequest) == 1);
  CHECK(count(MessageKind::HelpAnswer) == 1);
  for (const Message& m : log)
    if (m.kind == MessageKind::HelpRequest) CHECK(m.to == "lander-l");
  CHECK(count(MessageKind::NewPlan) == 2);
  // Parallel ticks: rover B moves while rover A is held.
  CHECK(result.ticks < 12);

  // The baseline replans at every failure and gets there too.
  options.parties.strategy = Strategy::Replan;
  const SimulateResult baseline = run(pddl, options);
  CHECK(baseline.goal_reached);
  for (const FailureRecord& f : baseline.failures) CHECK(f.fixed_by == FixedBy::Replan);
}

TEST_CASE("the Mars scenarios: each kind of failure meets its recovery", "[reactive][simulate]") {
  const auto domain = mars_file("domains/mars/domain.pddl");
  struct Case {
    std::string problem, scenario;
    std::vector<std::string> team;
    std::vector<std::pair<std::string, FixedBy>> expected;
  };
  const std::vector<std::string> team = {"rover-a", "rover-b", "lander-l"};
  const std::vector<Case> cases = {
      // An action that did nothing once: rover A's reactive planner tries it again.
      {"team.pddl", "failed-once.json", team, {{"rover-a", FixedBy::Retry}}},
      // The same move does nothing twice: tried again once, then gone around (via w3).
      {"paper.pddl",
       "failed-twice.json",
       {"rover-a"},
       {{"rover-a", FixedBy::Retry}, {"rover-a", FixedBy::TPrime}}},
      // The storm closes the road w2-w1: the detour through w3, from T'.
      {"paper.pddl", "blocked-path.json", {"rover-a"}, {{"rover-a", FixedBy::TPrime}}},
      // Rover A's store breaks: it cannot sample; rover B fetches the rock and sends it.
      {"team.pddl", "broken-store.json", team, {{"rover-a", FixedBy::OtherAgent}}},
      // The road closed and the lander gone to w6: nobody helps alone, the team replans.
      {"team.pddl", "unreachable-lander.json", team, {{"rover-a", FixedBy::Replan}}},
  };
  for (const Case& c : cases) {
    INFO(c.scenario);
    const auto pddl = pddl_of(domain, mars_file("problems/mars/" + c.problem));
    SimulateOptions options;
    options.parties.team = c.team;
    options.scenario = scenario_of(pddl, "scenarios/" + c.scenario, options.max_ticks);
    std::vector<Message> log;
    const SimulateResult result = run(pddl, options, &log);
    CHECK(result.goal_reached);
    CHECK(goal_holds_in_replay(pddl, log));
    CHECK(fixes_of(result) == c.expected);
    const auto recovery = std::find_if(
        log.begin(), log.end(), [](const Message& m) { return m.kind == MessageKind::Recovery; });
    if (c.scenario == "failed-twice.json") {
      std::vector<nlohmann::json> recoveries;
      for (const Message& m : log)
        if (m.kind == MessageKind::Recovery) recoveries.push_back(m.body);
      // The first time the plan is tried again as it is (no new plan: no recovery
      // message); the second time the move is gone around.
      REQUIRE(recoveries.size() == 1);
      CHECK(recoveries[0]["actions"].front() == "(navigate rover-a w2 w3)");
      std::vector<std::string> reasons;
      for (const Message& m : log)
        if (m.kind == MessageKind::TickDone && m.body.contains("failure"))
          reasons.push_back(m.body["failure"]["reason"]);
      REQUIRE(reasons.size() == 2);
      CHECK(reasons[0] == "tried again");
    }
    if (c.scenario == "blocked-path.json") {
      REQUIRE(recovery != log.end());
      CHECK(recovery->body["actions"].front() == "(navigate rover-a w2 w3)");
    }
    if (c.scenario == "broken-store.json") {
      REQUIRE(recovery != log.end());
      CHECK(recovery->body["helper"] == "rover-b");
      // Rover A's own sampling never runs: nothing was executed by it after the break.
      for (const Message& m : log)
        if (m.kind == MessageKind::Act)
          CHECK(m.body["action"] != "(sample-rock rover-a rover-a-store w1)");
    }
    if (c.scenario == "unreachable-lander.json") CHECK(result.plans_made == 2);
  }
}

TEST_CASE("one monitor for several executors runs the team scenario", "[reactive][simulate]") {
  const auto pddl =
      pddl_of(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/team.pddl"));
  SimulateOptions options;
  options.parties.team = {"rover-a", "rover-b", "lander-l"};
  options.parties.composition = Composition::OneMonitor;
  options.scenario = scenario_of(pddl, "team-scenario.json", options.max_ticks);
  std::vector<Message> log;
  const SimulateResult result = run(pddl, options, &log);
  CHECK(result.goal_reached);
  REQUIRE_FALSE(result.failures.empty());
  // The monitor sees every failure and its T' holds every agent's actions: nobody is asked.
  for (const FailureRecord& f : result.failures) {
    CHECK(f.agent == "monitor");
    CHECK(f.fixed_by != FixedBy::OtherAgent);
  }
  int executes = 0, acts = 0, observations = 0;
  for (const Message& m : log) {
    CHECK(m.kind != MessageKind::HelpRequest);
    if (m.kind == MessageKind::Execute) {
      ++executes;
      CHECK(m.from == "monitor");
    }
    if (m.kind == MessageKind::Act) {
      ++acts;
      CHECK(m.from != "monitor");  // the executors act, the monitor tells them
    }
    if (m.kind == MessageKind::Observation) {
      ++observations;
      CHECK(m.to == "monitor");
    }
  }
  CHECK(executes == acts);
  CHECK(observations == acts);
  CHECK(acts > 0);
  // Without a team there is nobody to execute for.
  options.parties.team.clear();
  CHECK_THROWS_AS(run(pddl, options), UsageError);
}

TEST_CASE("seeded random failures: same seed, same events; runs reach the goal",
          "[reactive][simulate]") {
  test::TempDir dir;
  const std::string domain = mars_file("domains/mars/domain.pddl").string();
  const std::string problem = mars_file("problems/mars/p03.pddl").string();
  auto once = [&](const std::string& name, const std::string& seed) {
    return test::run_mars({"-q", "simulate", domain, problem, "--agent-type", "rover", "--seed",
                           seed, "--no-effect", "0.2", "--event-rate", "0.1", "--events",
                           (dir / name).string()});
  };
  const auto a = once("a.jsonl", "5");
  const auto b = once("b.jsonl", "5");
  const auto c = once("c.jsonl", "6");
  // A random event can destroy what the goal needs (a rock taken away): then the run ends
  // with no plan left, exit 12. Either way the exit code says what the summary says.
  const auto summary = nlohmann::json::parse(a.out);
  CHECK((a.exit_code == 0) == (summary["status"] == "goal-reached"));
  CHECK(b.exit_code == a.exit_code);
  CHECK(test::events_without_timings(dir / "a.jsonl") ==
        test::events_without_timings(dir / "b.jsonl"));
  CHECK(test::events_without_timings(dir / "a.jsonl") !=
        test::events_without_timings(dir / "c.jsonl"));
  CHECK(summary["failures"].get<int>() > 0);
}

TEST_CASE("a scenario that does not fit the task is refused before the run",
          "[reactive][simulate]") {
  test::TempDir dir;
  const std::string domain = mars_file("domains/mars/domain.pddl").string();
  const std::string problem = mars_file("problems/mars/team.pddl").string();
  auto refused = [&](const std::string& scenario, const std::string& key) {
    test::write_text(dir / "s.json", scenario);
    const auto r = test::run_mars({"-q", "simulate", domain, problem, "--scenario",
                                   (dir / "s.json").string(), "--max-ticks", "50"});
    INFO(scenario << "\n" << r.err);
    CHECK(r.exit_code == 31);
    CHECK_THAT(r.err, Catch::Contains(key));
    CHECK(r.out.empty());
  };
  refused(R"json({"events": [{"tick": 0, "no_effect": "(fly rover-a w1)"}]})json",
          "events[0].no_effect");
  refused(R"json({"events": [{"tick": 0, "set": "(at rover-z w1)", "value": true}]})json",
          "events[0].set");
  refused(R"json({"events": [{"tick": 80, "remove": "(rock-at w1)"}]})json", "events[0].tick");
  refused(R"json({"events": [{"tick": 1}]})json", "events[0]");
  const auto r = test::run_mars({"-q", "simulate", domain, problem, "--agents", "rover-q"});
  CHECK(r.exit_code == 36);
}

TEST_CASE("benchmark teams under random failures reach their goals",
          "[reactive][simulate][benchmarks]") {
  const auto root = test::benchmarks_dir();
  if (!root) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  int reached = 0, runs = 0, failures = 0;
  for (const auto& [domain, problem, type] :
       std::vector<std::tuple<std::string, std::string, std::vector<std::string>>>{
           {"rovers", "p03", {"rover"}},
           {"logistics00", "p02", {"truck", "airplane"}},
           {"satellite", "p03", {"satellite"}}}) {
    const auto pddl = pddl_of(*root / domain / "domain.pddl", *root / domain / (problem + ".pddl"));
    const pddl::ParsedTask parsed =
        pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
    SimulateOptions options;
    options.parties.team = resolve_agents({{}, type}, pddl, sas::Task{});
    options.random = {0.15, 0.05, 0};
    options.max_ticks = 300;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      INFO(domain << " " << problem << " seed " << seed);
      options.random.seed = seed;
      const SimulateResult result = run(pddl, options);
      ++runs;
      failures += static_cast<int>(result.failures.size());
      if (result.goal_reached) {
        ++reached;
      } else {
        // Only when no way is left: the planner, from the world as it is, finds no plan.
        CHECK(result.reason.find("no plan") != std::string::npos);
        REQUIRE_FALSE(result.failures.empty());
        CHECK(result.failures.back().fixed_by == FixedBy::NotFixed);
      }
    }
  }
  CHECK(failures > 0);
  CHECK(reached * 2 >= runs);
}

TEST_CASE("simulate stops cleanly at its time limit", "[reactive][simulate]") {
  const auto r = test::run_mars({"-q", "simulate", mars_file("domains/mars/domain.pddl").string(),
                                 mars_file("problems/mars/team.pddl").string(), "--agent-type",
                                 "rover,lander", "--time-limit", "0.001"});
  CHECK(r.exit_code == 23);
  const auto summary = nlohmann::json::parse(r.out);
  CHECK(summary["status"] == "failed");
  CHECK_THAT(summary["reason"].get<std::string>(), Catch::Contains("limit"));
}

TEST_CASE("an agent ignores a message whose body it cannot read", "[reactive][simulate]") {
  const auto pddl =
      pddl_of(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/team.pddl"));
  InProcessBus bus;
  ResourceLimits limits(std::nullopt, std::nullopt);
  AgentOptions options;
  options.team = {"rover-a", "rover-b", "lander-l"};
  AgentNode node({"rover-b", Role::Agent}, pddl, options, bus, limits);
  // Well-formed envelopes (the transport checks those), bodies of the wrong types.
  for (const nlohmann::json& body :
       {nlohmann::json{{"plan", 5}, {"cost", "x"}}, nlohmann::json{{"atoms", {{"a", 1}}}},
        nlohmann::json{{"request", 3}, {"fluents", "(at rover-a w1)"}}}) {
    for (MessageKind kind : {MessageKind::NewPlan, MessageKind::Tick, MessageKind::HelpRequest,
                             MessageKind::Recovery, MessageKind::Observation})
      CHECK_NOTHROW(node.handle({kind, 0, "rover-a", "rover-b", body, "rover-a#1"}));
  }
  CHECK_FALSE(node.stopped());
}

namespace {

// The simulated world, but from tick `from` on its sensors also read an atom of an object
// the task does not have: an agent's monitor cannot read that world and ignores its turn
// (docs/messages.md: a body it cannot read is logged and ignored), so no tick-done comes.
class UnreadableFrom : public World {
 public:
  UnreadableFrom(Simulation& inner, int from) : inner_(inner), from_(from) {}
  void begin_tick(int tick, const std::deque<std::string>& upcoming, const Emit& emit) override {
    tick_ = tick;
    inner_.begin_tick(tick, upcoming, emit);
  }
  std::vector<std::string> atoms() override {
    std::vector<std::string> out = inner_.atoms();
    if (tick_ >= from_) out.push_back("(at rover-a no-such-waypoint)");
    return out;
  }
  bool goal_holds() override { return inner_.goal_holds(); }
  void apply(int tick, const std::vector<WorldAct>& acts, const Emit& emit) override {
    inner_.apply(tick, acts, emit);
  }

 private:
  Simulation& inner_;
  int from_;
  int tick_ = 0;
};

}  // namespace

TEST_CASE("a turn no agent answers ends an in-process run at once (not at the reply timeout)",
          "[reactive][simulate]") {
  const auto pddl =
      pddl_of(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/team.pddl"));
  SimulateOptions options;
  options.parties.team = {"rover-a", "rover-b", "lander-l"};
  // In one thread nothing answers later: without the check Control would spin for this long.
  options.reply_timeout = std::chrono::hours(1);
  std::vector<Message> log;
  InProcessBus bus([&](const Message& m) { log.push_back(m); });
  ResourceLimits limits(std::nullopt, std::nullopt);
  Simulation simulation(pddl, options.parties.team, options.scenario, options.random, limits);
  UnreadableFrom world(simulation, 2);
  const SimulateResult result = run_in_process(pddl, options, bus, limits, world);
  CHECK_FALSE(result.goal_reached);
  CHECK(result.unavailable);
  CHECK_THAT(result.reason, Catch::Contains("did not answer its turn"));
  // It was a turn of tick 2 that went unanswered, with the world of that tick.
  CHECK_THAT(result.reason, Catch::Contains("at tick 2"));
}
