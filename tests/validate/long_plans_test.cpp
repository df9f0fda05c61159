// Long plans on the largest visitall and miconic-fulladl problems: 2000 steps validate, and
// the failing step of a long plan is found with its reason. How fast is measured by
// bench/validate.py, not here (a unit test does not assert wall-clock time).
#include <fmt/format.h>

#include <catch2/catch.hpp>

#include "tests/validate/helpers.h"

using namespace mars;
using namespace mars::validate;

namespace {

std::string cell(int x, int y) { return fmt::format("loc-x{}-y{}", x, y); }

// visitall p10: from (8,8) to (0,0), a snake through all 16 x 16 cells, then back and forth
// between the last two cells until the plan has `length` steps.
std::string visitall_plan(int length, int& steps) {
  std::string plan;
  steps = 0;
  int x = 8, y = 8;
  auto move = [&](int nx, int ny) {
    plan += fmt::format("(move {} {})\n", cell(x, y), cell(nx, ny));
    x = nx;
    y = ny;
    ++steps;
  };
  while (x > 0) move(x - 1, y);
  while (y > 0) move(x, y - 1);
  for (int column = 0; column < 16; ++column) {
    if (column > 0) move(column, y);
    const int target = column % 2 == 0 ? 15 : 0;
    while (y != target) move(x, y < target ? y + 1 : y - 1);
  }
  while (steps < length) move(x, y == 0 ? 1 : y - 1);
  return plan;
}

}  // namespace

TEST_CASE("a 2000-step visitall plan validates", "[validate][benchmarks]") {
  auto task = mars::test::load_benchmark("visitall", "p10");
  if (!task) return;
  int steps = 0;
  const std::string plan = visitall_plan(2000, steps);
  const ValidationReport report = validate_plan_text(task->domain, task->problem, plan, "v.plan");
  INFO(report.to_text());
  CHECK(report.valid);
  CHECK(report.plan_length == 2000);
  CHECK(report.cost == 2000);
}

TEST_CASE("a 2001-step miconic-fulladl plan with quantified preconditions fails at its last step",
          "[validate][benchmarks]") {
  auto task = mars::test::load_benchmark("miconic-fulladl", "p10");
  if (!task) return;
  std::string plan;
  for (int i = 0; i < 1000; ++i) plan += "(up f0 f1)\n(down f1 f0)\n";
  plan += "(stop f0)\n";
  const ValidationReport report = validate_plan_text(task->domain, task->problem, plan, "m.plan");
  // Every move is applicable (nobody is aboard). The stop at f0 is not: p10 is a VIP who
  // is not served and neither starts nor ends at f0.
  CHECK(report.steps_executed == 2000);
  REQUIRE(report.issues.size() == 1);
  CHECK(report.issues[0].kind == IssueKind::NotApplicable);
  CHECK(report.issues[0].step == 2001);
  CHECK(mars::test::has_reason(report.issues[0],
                               "for ?p = p10: (vip p10) holds, but (served p10) does not"));
}
