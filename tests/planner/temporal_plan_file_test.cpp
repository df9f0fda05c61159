// plan.json and the IPC text of temporal plans: what is written reads back the same, a
// temporal plan.json that does not hold is refused at its key, the IPC lines are VAL's form.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "planner/plan_file.h"
#include "planner/temporal/ipc_text.h"
#include "planner/temporal/snap_actions.h"
#include "planner/temporal/temporal_solve.h"
#include "temporal_toy_tasks.h"

using namespace mars;
using namespace mars::planner;
using namespace mars::planner::temporal;

namespace {

PlanFile planned(const sas::TemporalTask& task) {
  ResourceLimits limits(60.0, std::nullopt);
  const TemporalResult result = solve_temporal(task, {}, limits);
  REQUIRE(result.plan);
  const SnapActions snaps(task);
  PlanFile file;
  file.task = task.task;
  file.durative_actions = task.actions;
  file.temporal_plan = result.plan;
  file.plan.operators = happenings_in_time_order(snaps, *result.plan);
  return file;
}

}  // namespace

TEST_CASE("temporal plan.json: written and read back", "[temporal]") {
  const sas::TemporalTask task = test::match_cellar(2, 1);
  const PlanFile file = planned(task);
  const nlohmann::json json = plan_to_json(file);
  CHECK(json["temporal"] == true);
  CHECK(json["epsilon"] == Approx(0.001));
  CHECK(json["makespan"] == Approx(file.temporal_plan->makespan));
  REQUIRE(json["plan"].size() == file.temporal_plan->steps.size());
  double last = 0;
  for (const auto& step : json["plan"]) {
    CHECK(step["start"].get<double>() >= last);
    last = step["start"];
    CHECK(step["action"].get<std::string>().front() == '(');
    CHECK(step.contains("duration"));
  }
  const PlanFile back = plan_from_json(json, "plan.json");
  REQUIRE(back.temporal());
  CHECK(back.durative_actions.size() == task.actions.size());
  REQUIRE(back.temporal_plan->steps.size() == file.temporal_plan->steps.size());
  for (std::size_t i = 0; i < back.temporal_plan->steps.size(); ++i) {
    CHECK(back.temporal_plan->steps[i].op == file.temporal_plan->steps[i].op);
    CHECK(back.temporal_plan->steps[i].start == Approx(file.temporal_plan->steps[i].start));
  }
  CHECK(back.plan.operators == file.plan.operators);
}

TEST_CASE("temporal plan.json: a plan that does not hold is refused", "[temporal]") {
  const sas::TemporalTask task = test::match_cellar(1, 1);
  nlohmann::json json = plan_to_json(planned(task));
  SECTION("the mending moved past the match's end") {
    for (auto& step : json["plan"])
      if (step["action"].get<std::string>().find("mend") != std::string::npos) step["start"] = 4.0;
    try {
      plan_from_json(json, "plan.json");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("over-all") != std::string::npos);
    }
  }
  SECTION("an end operator as a step") {
    json["plan"][0]["operator"] = task.actions[0].end_operator;
    CHECK_THROWS_AS(plan_from_json(json, "plan.json"), InputError);
  }
  SECTION("no epsilon") {
    json.erase("epsilon");
    CHECK_THROWS_AS(plan_from_json(json, "plan.json"), InputError);
  }
  SECTION("a duration that is no interval") {
    json["temporal_task"]["durative_actions"][0]["min_duration"] = 7;
    CHECK_THROWS_AS(plan_from_json(json, "plan.json"), InputError);
  }
}

TEST_CASE("IPC temporal text: times and durations with three decimals", "[temporal]") {
  const sas::TemporalTask task = test::two_robots();
  const PlanFile file = planned(task);
  const SnapActions snaps(task);
  const std::string text = temporal_plan_to_ipc(snaps, *file.temporal_plan);
  CHECK(text.find("0.000: (move r1 w1 w2) [5.000]\n") != std::string::npos);
  CHECK(text.find("0.000: (move r2 w3 w4) [3.000]\n") != std::string::npos);
  CHECK(text.find("; makespan = 5.000") != std::string::npos);
  TemporalPlan finer = *file.temporal_plan;
  finer.epsilon = 0.0001;
  CHECK(temporal_plan_to_ipc(snaps, finer).find("0.0000: (move r1 w1 w2) [5.0000]") !=
        std::string::npos);
}
