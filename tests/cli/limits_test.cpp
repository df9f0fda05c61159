// --time-limit and --memory-limit on the commands that search besides `mars plan`
// (tests/planner/plan_cli_test.cpp has those of plan): `mars extend` stops its seed searches
// and writes the T' it has (a warning says so, exit 0), `mars repair` stops its online search
// and answers needs-help with exit 23 (the code of `mars plan` out of time).
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/test_support.h"

using namespace mars;
using Catch::Matchers::Contains;

namespace {

// A binary counter of `bits` bits: inc_i sets bit i when it is 0 and every lower bit is 1,
// and clears the lower bits; `reset` clears every bit; `finish` needs every bit 1. From all
// ones the plan is one step; from all zeros the only way back is 2^bits - 1 increments.
void write_counter(const test::TempDir& dir, int bits) {
  std::string domain = "(define (domain counter) (:requirements :strips) (:constants";
  for (int i = 0; i < bits; ++i) domain += fmt::format(" b{}", i);
  domain += ")\n  (:predicates (one ?b) (zero ?b) (done))\n";
  for (int i = 0; i < bits; ++i) {
    std::string pre = fmt::format("(zero b{})", i),
                eff = fmt::format("(one b{}) (not (zero b{}))", i, i);
    for (int j = 0; j < i; ++j) {
      pre += fmt::format(" (one b{})", j);
      eff += fmt::format(" (zero b{}) (not (one b{}))", j, j);
    }
    domain +=
        fmt::format("  (:action inc{} :precondition (and {}) :effect (and {}))\n", i, pre, eff);
  }
  domain += "  (:action reset :effect (and";
  for (int i = 0; i < bits; ++i) domain += fmt::format(" (zero b{}) (not (one b{}))", i, i);
  domain += "))\n  (:action finish :precondition (and";
  for (int i = 0; i < bits; ++i) domain += fmt::format(" (one b{})", i);
  domain += ") :effect (done)))\n";
  test::write_text(dir / "domain.pddl", domain);

  std::string init, zeros;
  for (int i = 0; i < bits; ++i) {
    init += fmt::format(" (one b{})", i);
    zeros += fmt::format("{}\"(zero b{})\"", i == 0 ? "" : ", ", i);
  }
  test::write_text(dir / "problem.pddl", fmt::format("(define (problem c) (:domain counter)\n"
                                                     "  (:init{}) (:goal (done)))\n",
                                                     init));
  test::write_text(dir / "zeros.json", fmt::format("{{\"facts\": [{}]}}\n", zeros));
}

std::string plan_counter(const test::TempDir& dir, int bits) {
  write_counter(dir, bits);
  const std::string plan = (dir / "plan.json").string();
  const auto planned = test::run_mars(
      {"plan", (dir / "domain.pddl").string(), (dir / "problem.pddl").string(), "-o", plan});
  INFO(planned.err);
  REQUIRE(planned.exit_code == 0);
  return plan;
}

long long states_of(const std::string& ts_json) {
  const nlohmann::json ts = nlohmann::json::parse(test::read_text(ts_json));
  return static_cast<long long>(ts.at("states").size());
}

}  // namespace

TEST_CASE("mars extend --time-limit stops the seed searches and writes the T' it has",
          "[cli][limits]") {
  test::TempDir dir;
  const std::string plan = plan_counter(dir, 14);
  const std::string full = (dir / "full.json").string(), cut = (dir / "cut.json").string();

  const auto unlimited = test::run_mars({"extend", plan, "-o", full});
  INFO(unlimited.err);
  REQUIRE(unlimited.exit_code == 0);
  CHECK_THAT(unlimited.err, !Contains("limit was hit"));

  // A limit of 0 is over at the first reading of the clock: T' keeps the plan's states and
  // whatever the first searches stored, and says why it is smaller.
  const auto limited = test::run_mars({"extend", plan, "-o", cut, "--time-limit", "0s"});
  INFO(limited.err);
  CHECK(limited.exit_code == 0);
  CHECK_THAT(limited.err,
             Contains("warning: extend: the time limit was hit; T' keeps what it had"));
  CHECK(states_of(cut) >= 2);  // s_0 and s_1, the plan
  CHECK(states_of(cut) < states_of(full));

  // The T' written is whole: repair reads it and answers from it.
  const auto on_plan =
      test::run_mars({"repair", cut, "--state-pddl", (dir / "problem.pddl").string()});
  INFO(on_plan.err);
  CHECK(on_plan.exit_code == 0);
  CHECK_THAT(on_plan.out, Contains("\"on-plan\""));

  const auto memory =
      test::run_mars({"extend", plan, "-o", (dir / "mem.json").string(), "--memory-limit", "1M"});
  INFO(memory.err);
  CHECK(memory.exit_code == 0);
  CHECK_THAT(memory.err, Contains("the memory limit was hit"));
  CHECK(states_of((dir / "mem.json").string()) < states_of(full));

  CHECK(test::run_mars({"extend", plan, "-o", cut, "--time-limit", "soon"}).exit_code == 36);
}

TEST_CASE("mars repair --time-limit stops the online search: needs-help, exit 23",
          "[cli][limits]") {
  test::TempDir dir;
  const std::string plan = plan_counter(dir, 20);
  const std::string ts = (dir / "ts.json").string();
  const auto extended =
      test::run_mars({"extend", plan, "-o", ts, "--no-first-situation", "--no-exogenous"});
  INFO(extended.err);
  REQUIRE(extended.exit_code == 0);
  const std::string zeros = (dir / "zeros.json").string();

  // From all zeros the recovery is 2^20 - 1 increments away. An expansion budget stops the
  // search with exit 12 (no answer within the budget) ...
  const auto budget = test::run_mars({"repair", ts, "--state", zeros, "--online-budget", "1000"});
  INFO(budget.out);
  CHECK(budget.exit_code == 12);
  CHECK_THAT(budget.out, Contains("\"needs-help\""));
  CHECK_THAT(budget.out, Contains("online budget of 1000 expansions"));

  // ... and the time limit, with no expansion budget to speak of, with exit 23 and the reason.
  const auto timed = test::run_mars(
      {"repair", ts, "--state", zeros, "--online-budget", "1000000000", "--time-limit", "0s"});
  INFO(timed.out);
  INFO(timed.err);
  CHECK(timed.exit_code == 23);
  CHECK_THAT(timed.out, Contains("\"needs-help\""));
  CHECK_THAT(timed.out, Contains("the time limit stopped the online search"));

  // Within the limit the answer is the same as without one.
  const auto on_plan = test::run_mars(
      {"repair", ts, "--state-pddl", (dir / "problem.pddl").string(), "--time-limit", "0s"});
  CHECK(on_plan.exit_code == 0);

  const auto memory = test::run_mars(
      {"repair", ts, "--state", zeros, "--online-budget", "1000", "--memory-limit", "soon"});
  CHECK(memory.exit_code == 36);
}
