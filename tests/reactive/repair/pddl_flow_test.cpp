// Section 4 of the paper on the real flow: domains/mars + problems/mars/paper.pddl through
// `mars plan` (parse, translate, search) to plan.json, then `mars extend`, `mars repair` and
// `mars show` as a user runs them.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "planner/plan_file.h"
#include "reactive/tprime/transition_system.h"
#include "tests/support/test_support.h"

using namespace mars;
using nlohmann::json;

namespace {

const std::vector<std::string> kInitial = {"(at rover-a w2)",       "(at-lander lander-l w2)",
                                           "(path w1 w2)",          "(path w2 w1)",
                                           "(path w1 w3)",          "(path w3 w1)",
                                           "(path w2 w3)",          "(path w3 w2)",
                                           "(empty rover-a-store)", "(rock-at w1)"};

std::vector<std::string> replace(std::vector<std::string> facts, const std::string& from,
                                 const std::string& to) {
  for (auto& f : facts)
    if (f == from) f = to;
  facts.erase(std::remove(facts.begin(), facts.end(), std::string()), facts.end());
  return facts;
}

// The paper's s_2: after navigate w2 w1 and sample-rock.
std::vector<std::string> state_s2() {
  std::vector<std::string> f = replace(kInitial, "(at rover-a w2)", "(at rover-a w1)");
  f = replace(f, "(empty rover-a-store)", "(full rover-a-store)");
  f = replace(f, "(rock-at w1)", "(have-rock-analysis rover-a w1)");
  return f;
}

struct PaperFlow {
  test::TempDir dir;
  std::string plan = (dir / "plan.json").string();
  std::string ts = (dir / "ts.json").string();
  PaperFlow() {
    const auto src = test::source_dir();
    const auto planned = test::run_mars({"plan", (src / "domains/mars/domain.pddl").string(),
                                         (src / "problems/mars/paper.pddl").string(), "-o", plan});
    INFO(planned.err);
    REQUIRE(planned.exit_code == 0);
    const auto extended = test::run_mars({"extend", plan, "--agent", "rover-a", "-o", ts});
    INFO(extended.err);
    REQUIRE(extended.exit_code == 0);
  }
  test::CommandOutput repair(const std::vector<std::string>& facts,
                             std::vector<std::string> extra = {}) {
    const auto state = dir / "state.json";
    test::write_text(state, json{{"facts", facts}}.dump());
    std::vector<std::string> args = {"repair", ts, "--state", state.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_mars(args);
  }
};

std::vector<std::string> strings(const json& array) {
  std::vector<std::string> out;
  for (const auto& a : array) out.push_back(a.get<std::string>());
  return out;
}

}  // namespace

TEST_CASE("mars plan gives the paper's three-step plan; T has s0..s3", "[reactive][pddl]") {
  PaperFlow flow;
  const planner::PlanFile plan = planner::read_plan_file(flow.plan);
  std::vector<std::string> names;
  for (int op : plan.plan.operators) names.push_back(plan.task.operators[op].name);
  CHECK(names == std::vector<std::string>{"navigate rover-a w2 w1",
                                          "sample-rock rover-a rover-a-store w1",
                                          "communicate-rock-data rover-a lander-l w1 w1 w2"});
  const json ts = json::parse(test::read_text(flow.ts));
  CHECK(ts["format"] == "mars-ts");
  CHECK(ts["plan_states"].size() == 4);
  CHECK(ts["kernels"].size() == 4);

  // The detour (navigate w2 w3, navigate w3 w1) from s0 back to s1 is in T'.
  const auto text = test::run_mars({"show", flow.ts, "--format", "text", "--max-states", "1000"});
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(
      text.out,
      Catch::Contains(
          "[no-effect @ s0] (at rover-a w3)  next (navigate rover-a w3 w1) -> s1, rejoins s1"));
  const auto dot = test::run_mars({"show", flow.ts, "--format", "dot"});
  REQUIRE(dot.exit_code == 0);
  CHECK_THAT(dot.out, Catch::Contains("s0 -> s1 [label=\"navigate rover-a w2 w1\", penwidth=2.5"));
  CHECK_THAT(dot.out,
             Catch::Contains("s0 -> x") && Catch::Contains("label=\"navigate rover-a w2 w3\""));
}

TEST_CASE("path w2-w1 blocked in s0: repair returns the detour", "[reactive][pddl]") {
  PaperFlow flow;
  const auto out = flow.repair(replace(kInitial, "(path w2 w1)", ""));
  INFO(out.err);
  REQUIRE(out.exit_code == 0);
  const json answer = json::parse(out.out);
  CHECK(answer["status"] == "repaired");
  CHECK(answer["located"]["kind"] == "exogenous");
  CHECK(strings(answer["recovery"]) ==
        std::vector<std::string>{"(navigate rover-a w2 w3)", "(navigate rover-a w3 w1)"});
  CHECK(answer["resume_step"] == 1);
  CHECK(strings(answer["rest_of_plan"]) ==
        std::vector<std::string>{"(sample-rock rover-a rover-a-store w1)",
                                 "(communicate-rock-data rover-a lander-l w1 w1 w2)"});
  CHECK(answer["total_cost"] == 4);
}

TEST_CASE("navigate w2 w1 had no effect (--failed-step 1): the detour", "[reactive][pddl]") {
  PaperFlow flow;
  const json on_plan = json::parse(flow.repair(kInitial).out);
  CHECK(on_plan["status"] == "on-plan");
  const auto out = flow.repair(kInitial, {"--failed-step", "1"});
  REQUIRE(out.exit_code == 0);
  const json answer = json::parse(out.out);
  CHECK(answer["status"] == "repaired");
  CHECK(strings(answer["recovery"]) ==
        std::vector<std::string>{"(navigate rover-a w2 w3)", "(navigate rover-a w3 w1)"});
}

TEST_CASE("lander moved to w3: communicate from w1 straight to the goal", "[reactive][pddl]") {
  PaperFlow flow;
  const auto out =
      flow.repair(replace(state_s2(), "(at-lander lander-l w2)", "(at-lander lander-l w3)"));
  REQUIRE(out.exit_code == 0);
  const json answer = json::parse(out.out);
  CHECK(answer["status"] == "repaired");
  CHECK(strings(answer["recovery"]) ==
        std::vector<std::string>{"(communicate-rock-data rover-a lander-l w1 w1 w3)"});
  CHECK(answer["resume_step"] == 3);
  CHECK(answer["rest_of_plan"].empty());
}

TEST_CASE("lander out of the rover's reach: needs-help, exit 12", "[reactive][pddl]") {
  PaperFlow flow;
  const auto out =
      flow.repair(replace(state_s2(), "(at-lander lander-l w2)", "(at-lander lander-l w4)"));
  CHECK(out.exit_code == 12);
  const json answer = json::parse(out.out);
  CHECK(answer["status"] == "needs-help");
  CHECK(answer["recovery"].empty());
  CHECK(answer.contains("reason"));
  // Only the lander can fix it: the answer names the fluent and the lander's action.
  REQUIRE(answer.contains("help"));
  CHECK(answer["help"][0]["by"].get<std::string>().rfind("(relocate lander-l w4 ", 0) == 0);
  CHECK(answer["help"][0]["fluent"].get<std::string>().rfind("(at-lander lander-l ", 0) == 0);
  // --replan under --agent rover-a plans with the rover's actions only: still needs help.
  const auto replanned = flow.repair(
      replace(state_s2(), "(at-lander lander-l w2)", "(at-lander lander-l w4)"), {"--replan"});
  CHECK(replanned.exit_code == 12);
  const json again = json::parse(replanned.out);
  CHECK(again["status"] == "needs-help");
  CHECK_THAT(again["reason"].get<std::string>(), Catch::Contains("replanning"));
}

TEST_CASE("bad state files: exit 31 naming the atom or key", "[reactive][pddl]") {
  PaperFlow flow;
  auto out = flow.repair(replace(kInitial, "(rock-at w1)", "(rock-at w9)"));
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("(rock-at w9)") && Catch::Contains("facts["));
  out = flow.repair(replace(kInitial, "(rock-at w1)", "(at rover-a w3)"));
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("two values"));
  const auto bad = flow.dir / "bad.json";
  test::write_text(bad, "{\"facts\": [\"(at rover-a w2)\"");
  out = test::run_mars({"repair", flow.ts, "--state", bad.string()});
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("bad.json"));
  test::write_text(bad, "{\"atoms\": []}");
  out = test::run_mars({"repair", flow.ts, "--state", bad.string()});
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("'atoms'"));
  // A PDDL list, with a location.
  const auto pddl = flow.dir / "state.pddl";
  test::write_text(pddl, "(:init (at rover-a w2)\n  (at-lander lander-l w9))\n");
  out = test::run_mars({"repair", flow.ts, "--state-pddl", pddl.string()});
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("state.pddl:2:3"));
  // Not a ts.json.
  out = test::run_mars({"repair", flow.plan, "--state", pddl.string()});
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("format"));
}

TEST_CASE("the problem file itself is a valid --state-pddl: on plan at s0", "[reactive][pddl]") {
  PaperFlow flow;
  const auto out = test::run_mars({"repair", flow.ts, "--state-pddl",
                                   (test::source_dir() / "problems/mars/paper.pddl").string()});
  REQUIRE(out.exit_code == 0);
  const json answer = json::parse(out.out);
  CHECK(answer["status"] == "on-plan");
  CHECK(answer["resume_step"] == 0);
}

TEST_CASE("mars repair: rejoin next needs the step, a vanished rock exits 12 then replans",
          "[reactive][pddl]") {
  PaperFlow flow;
  const auto no_step = flow.repair(kInitial, {"--rejoin", "next"});
  CHECK(no_step.exit_code == 36);
  CHECK_THAT(no_step.err, Catch::Contains("--failed-step N or --step N"));
  const auto with_step = flow.repair(kInitial, {"--rejoin", "next", "--step", "0"});
  CHECK(with_step.exit_code == 0);

  // The rock at w1 gone before sampling: no variable value holds for it.
  std::vector<std::string> facts = kInitial;
  std::erase(facts, std::string("(rock-at w1)"));
  const auto outside = flow.repair(facts);
  CHECK(outside.exit_code == 12);
  const json answer = json::parse(outside.out);
  CHECK(answer["status"] == "needs-replan");
  CHECK(answer["observation"].contains("outside_task"));
  // Grounded again from that state there is no rock to sample: the goal is out of reach.
  const auto replanned = flow.repair(facts, {"--replan"});
  CHECK(replanned.exit_code == 12);
  CHECK_THAT(json::parse(replanned.out)["reason"].get<std::string>(),
             Catch::Contains("not reachable"));
}

TEST_CASE("mars repair --write-problem: the observed state as PDDL, the answer valid on it",
          "[reactive][pddl]") {
  PaperFlow flow;
  const auto problem = flow.dir / "observed.pddl";
  const auto out =
      flow.repair(replace(kInitial, "(path w2 w1)", ""), {"--write-problem", problem.string()});
  REQUIRE(out.exit_code == 0);
  const json answer = json::parse(out.out);
  std::string plan;
  for (const auto& a : answer["recovery"]) plan += a.get<std::string>() + "\n";
  for (const auto& a : answer["rest_of_plan"]) plan += a.get<std::string>() + "\n";
  const auto plan_file = flow.dir / "answer.plan";
  test::write_text(plan_file, plan);
  const auto src = test::source_dir();
  const auto valid = test::run_mars({"validate", (src / "domains/mars/domain.pddl").string(),
                                     problem.string(), plan_file.string()});
  INFO(valid.out << valid.err);
  CHECK(valid.exit_code == 0);
  // The problem written holds the observed state: the original plan is not valid on it.
  const auto original = test::run_mars(
      {"validate", (src / "domains/mars/domain.pddl").string(), problem.string(), flow.plan});
  CHECK(original.exit_code == 1);
}
