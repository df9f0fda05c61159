// `mars repair --replan` on a T' of no single agent (nobody to ask) answers `unsolvable`,
// exit 11, when the planner proves that no plan reaches the goal from the observed state
// (rover A at w2 with no path out); without --replan, or with others to ask (a T' of
// rover A), it is still needs-help, exit 12.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace mars;
using Catch::Matchers::Contains;

namespace {

const fs::path kSource = test::source_dir();
const std::string kDomain = (kSource / "domains/mars/domain.pddl").string();
const std::string kPaper = (kSource / "problems/mars/paper.pddl").string();

nlohmann::json answer_of(const test::CommandOutput& r) {
  INFO(r.err);
  REQUIRE(nlohmann::json::accept(r.out));
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE("repair --replan: no plan from the state and nobody to ask is unsolvable, exit 11",
          "[cli][repair]") {
  test::TempDir dir;
  const std::string plan = (dir / "plan.json").string();
  const std::string all = (dir / "all.mars").string();
  const std::string rover = (dir / "rover-a.mars").string();
  REQUIRE(test::run_mars({"plan", kDomain, kPaper, "-o", plan}).exit_code == 0);
  REQUIRE(test::run_mars({"extend", plan, "-o", all}).exit_code == 0);
  REQUIRE(test::run_mars({"extend", plan, "--agent", "rover-a", "-o", rover}).exit_code == 0);
  // The only path left leads from w1 to w3: rover A at w2 reaches neither w1 nor the rock.
  const std::string state = (dir / "stuck.json").string();
  test::write_text(state,
                   "{\"facts\": [\"(at rover-a w2)\", \"(at-lander lander-l w2)\", "
                   "\"(path w1 w3)\", \"(empty rover-a-store)\", \"(rock-at w1)\"]}");

  auto r = test::run_mars({"repair", all, "--state", state, "--replan"});
  nlohmann::json a = answer_of(r);
  INFO(r.out);
  CHECK(r.exit_code == 11);
  CHECK(a["status"] == "unsolvable");
  CHECK_THAT(a["reason"].get<std::string>(), Contains("proved that no plan reaches the goal"));

  r = test::run_mars({"repair", all, "--state", state});
  CHECK(r.exit_code == 12);
  CHECK(answer_of(r)["status"] == "needs-help");
  // Rover A's T': the others may have what it lacks, so it asks them.
  r = test::run_mars({"repair", rover, "--state", state, "--replan"});
  CHECK(r.exit_code == 12);
  CHECK(answer_of(r)["status"] != "unsolvable");
  // A failed step's action left out of the replan proves nothing about the task.
  r = test::run_mars({"repair", all, "--state", state, "--replan", "--failed-step", "1"});
  CHECK(r.exit_code == 12);
}
