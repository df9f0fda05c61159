// A file of one kind given where mars expects another is exit 31 naming both kinds (the
// file mars expected, and what this one is), not "key 'format': missing": the state file
// given to extend, repair and validate, the scenario given to --failures, and back.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace mars;
using Catch::Matchers::Contains;

namespace {

const fs::path kSource = test::source_dir();
const std::string kDomain = (kSource / "domains/mars/domain.pddl").string();
const std::string kPaper = (kSource / "problems/mars/paper.pddl").string();
const std::string kTeam = (kSource / "problems/mars/team.pddl").string();
const std::string kState = (kSource / "problems/mars/blocked.json").string();
const std::string kScenario = (kSource / "problems/mars/scenarios/blocked-path.json").string();
const std::string kFailures = (kSource / "domains/mars/failures.json").string();
const char* kIsState = "this is an observed state ({\"facts\": [...]})";

void check_refused(const test::CommandOutput& r, const std::string& file,
                   const std::string& expected, const std::string& found) {
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Contains(file));
  CHECK_THAT(r.err, Contains(expected));
  CHECK_THAT(r.err, Contains(found));
}

}  // namespace

TEST_CASE("a state file given for a plan or a T' says what was expected and what it is",
          "[cli][file-kinds]") {
  test::TempDir dir;
  const std::string out = (dir / "ts.mars").string();
  check_refused(test::run_mars({"extend", kState, "-o", out}), kState,
                "key 'format': expected \"mars-plan\" (a plan.json written by `mars plan`)",
                kIsState);
  CHECK_FALSE(fs::exists(out));
  check_refused(test::run_mars({"repair", kState, "--state", kState}), kState,
                "key 'format': expected \"mars-ts\" (a T' written by `mars extend`)", kIsState);
  check_refused(test::run_mars({"validate", kDomain, kPaper, kState}), kState,
                "key 'format': expected \"mars-plan\" (a plan.json written by `mars plan`)",
                kIsState);
}

TEST_CASE("a plan.json given as the observed state is named for what it is", "[cli][file-kinds]") {
  test::TempDir dir;
  const std::string plan = (dir / "plan.json").string();
  const std::string ts = (dir / "ts.mars").string();
  REQUIRE(test::run_mars({"plan", kDomain, kPaper, "-o", plan}).exit_code == 0);
  REQUIRE(test::run_mars({"extend", plan, "-o", ts}).exit_code == 0);
  check_refused(test::run_mars({"repair", ts, "--state", plan}), plan,
                "expected an observed state ({\"facts\": [...]})",
                "this is a plan.json (\"format\": \"mars-plan\", from `mars plan`)");
  // A file of no kind mars knows still gets the reader's own message.
  test::write_text(dir / "other.json", "{\"format\": \"other\", \"version\": 1}");
  const auto r = test::run_mars({"extend", (dir / "other.json").string(), "-o", ts});
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("JSON of \"format\": \"other\", no kind mars writes"));
}

TEST_CASE("a scenario given as a failure model, and a failure model as a scenario",
          "[cli][file-kinds]") {
  const std::vector<std::string> team = {"simulate", kDomain, kTeam, "--agents",
                                         "rover-a,rover-b,lander-l"};
  auto with = [&](const char* option, const std::string& file) {
    std::vector<std::string> args = team;
    args.insert(args.end(), {option, file});
    return test::run_mars(args);
  };
  check_refused(with("--failures", kScenario), kScenario,
                "key 'format': expected \"mars-failures\" (a failure model",
                "this is a scenario ({\"events\": [...]})");
  check_refused(with("--scenario", kFailures), kFailures,
                "expected a scenario ({\"events\": [...]})",
                "this is a failure model (\"format\": \"mars-failures\")");
}
