#include "validate/plan_reader.h"

#include <catch2/catch.hpp>

#include "core/error.h"
#include "tests/validate/helpers.h"

using namespace mars;
using namespace mars::validate;

namespace {

// The InputError's rendered text (file:line:col: error: ...), failing when nothing is thrown.
std::string error_of(const std::string& text, const std::string& file = "p.plan") {
  try {
    parse_plan_text(text, file);
  } catch (const InputError& e) {
    CHECK(e.code() == ExitCode::BadInput);
    return e.what();
  }
  FAIL("no InputError for: " << text);
  return {};
}

}  // namespace

TEST_CASE("IPC plans: one step a line, comments, blank lines, the cost trailer",
          "[validate][reader]") {
  const auto plan = parse_plan_text(
      "; a plan\n\n(Pick Ball1 RoomA left)   ; trailing comment\n  (move rooma roomb)\r\n"
      "\t(drop ball1 roomb left)\n; cost = 3 (unit cost)\n",
      "p.plan");
  CHECK(plan.format == PlanFormat::Ipc);
  REQUIRE(plan.steps.size() == 3);
  CHECK(plan.steps[0].action == "pick");
  CHECK(plan.steps[0].args == std::vector<std::string>{"ball1", "rooma", "left"});
  CHECK(plan.steps[0].line == 3);
  CHECK(plan.steps[0].column == 1);
  CHECK(plan.steps[1].line == 4);
  CHECK(plan.steps[1].column == 3);
  CHECK(plan.steps[2].column == 2);
  CHECK(to_string(plan.steps[1]) == "(move rooma roomb)");
  REQUIRE(plan.reported_cost);
  CHECK(*plan.reported_cost == 3);
}

TEST_CASE("IPC plans: no trailer means no reported cost; other comments are free text",
          "[validate][reader]") {
  const auto plan =
      parse_plan_text("(a)\n; costs nothing = really\n;cost=7.5 (general cost)\n(b x)", "p.plan");
  REQUIRE(plan.steps.size() == 2);
  CHECK(plan.steps[1].args == std::vector<std::string>{"x"});
  REQUIRE(plan.reported_cost);
  CHECK(*plan.reported_cost == 7.5);
  CHECK_FALSE(parse_plan_text("(a)\n", "p.plan").reported_cost);
  CHECK(parse_plan_text("", "empty.plan").steps.empty());
  CHECK(parse_plan_text("\xEF\xBB\xBF(a)\n", "bom.plan").steps.size() == 1);
}

TEST_CASE("IPC plans: the timestamped form '0: (a b) [1]'", "[validate][reader]") {
  const auto plan =
      parse_plan_text("0: (move a b) [1]\n1.000: (move b c)  [1.000]\n2:(move c d)\n", "t.plan");
  REQUIRE(plan.steps.size() == 3);
  CHECK(plan.steps[0].args == std::vector<std::string>{"a", "b"});
  CHECK(plan.steps[1].column == 8);
  CHECK(plan.steps[2].action == "move");
}

TEST_CASE("temporal plans: each step's time and duration are read", "[validate][reader]") {
  const auto plan = parse_plan_text(
      "0.000: (navigate r w2 w1) [5.000]\n5.001: (sample r s w1)  [ 8 ]\n(wait r)\n"
      "2: (note r)\n1.2.3: (odd r) [1.2.3]\n",
      "t.plan");
  REQUIRE(plan.steps.size() == 5);
  REQUIRE(plan.timing.size() == 5);
  CHECK(plan.timing[0].time == 0.0);
  CHECK(plan.timing[0].duration == 5.0);
  CHECK(plan.timing[1].time == Approx(5.001));
  CHECK(plan.timing[1].duration == 8.0);
  CHECK_FALSE(plan.timing[2].time);
  CHECK_FALSE(plan.timing[2].duration);
  CHECK(plan.timing[3].time == 2.0);
  CHECK_FALSE(plan.timing[3].duration);
  // Read as they were before times were read: skipped, no time, no duration.
  CHECK(plan.steps[4].action == "odd");
  CHECK_FALSE(plan.timing[4].time);
  CHECK_FALSE(plan.timing[4].duration);
  CHECK_FALSE(plan.temporal);
  const auto json = parse_plan_text(
      R"J({"format": "mars-plan", "version": 1, "temporal": true, "makespan": 13, "epsilon": 0.01,
          "plan": [{"action": "(a)", "start": 0, "duration": 5}, {"action": "(b)"}]})J",
      "plan.json");
  CHECK(json.temporal);
  CHECK(json.reported_makespan == 13.0);
  CHECK(json.epsilon == 0.01);
  REQUIRE(json.timing.size() == 2);
  CHECK(json.timing[0].duration == 5.0);
  CHECK_FALSE(json.timing[1].time);
  CHECK_THAT(error_of(R"J({"format": "mars-plan", "version": 1,
                         "plan": [{"action": "(a)", "start": -1}]})J",
                      "plan.json"),
             Catch::Contains("key 'plan[0].start': must be a number >= 0"));
  CHECK_THAT(
      error_of(R"({"format": "mars-plan", "version": 1, "epsilon": 0, "plan": []})", "plan.json"),
      Catch::Contains("key 'epsilon': must be a number > 0"));
}

TEST_CASE("malformed plan lines are located errors", "[validate][reader]") {
  CHECK_THAT(error_of("(a)\n(move a b\n"), Catch::Contains("p.plan:2:1: error: missing ')'"));
  CHECK_THAT(error_of("(a)\n\n  move a b\n"),
             Catch::Contains("p.plan:3:3: error: expected '(' to open a plan step like '(action "
                             "arg ...)', found text 'm'"));
  CHECK_THAT(error_of("(a) (b)\n"),
             Catch::Contains("p.plan:1:5: error: unexpected text '(' after the plan step"));
  CHECK_THAT(error_of(std::string("(a \0b)\n", 7)),
             Catch::Contains("p.plan:1:4: error: unexpected byte 0x00 in a plan step"));
  CHECK_THAT(error_of("(ab\x01 c)\n"),
             Catch::Contains("p.plan:1:4: error: unexpected byte 0x01 in a plan step"));
  CHECK_THAT(error_of(std::string("(a)\0\n", 5)),
             Catch::Contains("p.plan:1:4: error: unexpected byte 0x00 after"));
  CHECK_THAT(error_of("(a (b))\n"), Catch::Contains("p.plan:1:4: error: unexpected '('"));
  CHECK_THAT(error_of("()\n"), Catch::Contains("p.plan:1:1: error: empty plan step"));
  CHECK_THAT(error_of("(a)\n; cost = lots\n"), Catch::Contains("p.plan:2:10: error: the cost"));
  CHECK_THAT(error_of("(a)\n; cost = 1\n; cost = 2\n"),
             Catch::Contains("p.plan:3:1: error: a second"));
  CHECK_THAT(error_of("0: (a) [x]\n"), Catch::Contains("p.plan:1:9: error: the duration"));
  CHECK_THAT(error_of("(a) ]\n"), Catch::Contains("p.plan:1:5"));
  // A long line is shown as a window around the column.
  const std::string long_line = error_of("(a" + std::string(100000, ' ') + "(b)\n");
  CHECK_THAT(long_line, Catch::Contains("p.plan:1:100003: error: unexpected '('"));
  CHECK(long_line.size() < 600);
  // The offending line and a caret are shown under the message.
  CHECK_THAT(error_of("(a)\n(move a b\n"), Catch::Contains("\n  (move a b\n  ^"));
}

TEST_CASE("plan.json: reads the action strings and the cost only", "[validate][reader]") {
  const std::string json = R"j({"format": "mars-plan", "version": 1,
    "plan": [{"step": 1, "operator": 17, "action": "(Navigate rover-a w2 w1)", "cost": 1},
             {"step": 2, "operator": 3, "action": "(take-picture rover-a w1)", "cost": 1}],
    "length": 2, "cost": 2, "unit_cost": true, "task": {"not": "read"}})j";
  const auto plan = parse_plan_text("  \n" + json, "plan.json");
  CHECK(plan.format == PlanFormat::Json);
  REQUIRE(plan.steps.size() == 2);
  CHECK(plan.steps[0].action == "navigate");
  CHECK(plan.steps[0].args == std::vector<std::string>{"rover-a", "w2", "w1"});
  CHECK(plan.steps[0].line == 0);
  REQUIRE(plan.reported_cost);
  CHECK(*plan.reported_cost == 2);
}

TEST_CASE("plan.json that does not fit names the key, its line and column", "[validate][reader]") {
  CHECK_THAT(error_of(R"j({"format": "mars-plan", "version": 1, "plan": [{"action": "(a"}]})j",
                      "plan.json"),
             Catch::Contains("plan.json:1:59: error: key 'plan[0].action': \"(a\": missing ')'"));
  CHECK_THAT(
      error_of(R"j({"format": "mars-plan", "version": 1, "plan": [{"action": 3}]})j", "plan.json"),
      Catch::Contains("plan.json:1:59: error: key 'plan[0].action': expected a string"));
  CHECK_THAT(error_of(R"j({"format": "mars-task", "version": 1, "plan": []})j", "plan.json"),
             Catch::Contains("plan.json:1:12: error: key 'format': expected \"mars-plan\""));
  CHECK_THAT(error_of(R"j({"format": "mars-plan", "version": 2, "plan": []})j", "plan.json"),
             Catch::Contains("plan.json:1:36: error: key 'version': expected 1"));
  CHECK_THAT(error_of(R"j({"format": "mars-plan", "version": 1})j", "plan.json"),
             Catch::Contains("plan.json:1:1: error: key 'plan': missing"));
  CHECK_THAT(
      error_of(R"j({"format": "mars-plan", "version": 1, "plan": [], "cost": "x"})j", "plan.json"),
      Catch::Contains("key 'cost': expected a number, found a string"));
  CHECK_THAT(error_of("{\"format\": \"mars-plan\",\n  \"version\": 1,,\n}", "plan.json"),
             Catch::Contains("plan.json:2:16: error: not valid JSON"));
}

TEST_CASE("read_plan names a file it cannot read", "[validate][reader]") {
  CHECK_THROWS_AS(read_plan("/nonexistent/dir/p.plan"), InputError);
  CHECK_THROWS_WITH(read_plan("/nonexistent/dir/p.plan"),
                    Catch::Contains("/nonexistent/dir/p.plan"));
}
