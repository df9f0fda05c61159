// MA-PDDL with `:agent`: the agent is the action's first argument, for the translator and
// the validator alike, so the unfactored CoDMAP domains plan and their plans validate.
#include <catch2/catch.hpp>

#include "tests/support/test_support.h"

using namespace mars;

TEST_CASE("MA-PDDL :agent domains plan, and the plans validate", "[cli][ma-pddl][benchmarks]") {
  const auto root = test::benchmarks_dir();
  const auto ma = root ? root->parent_path() / "benchmarks-ma" : std::filesystem::path();
  if (!root || !std::filesystem::is_directory(ma)) {
    WARN("benchmarks-ma not found next to the benchmarks: skipped");
    return;
  }
  test::TempDir dir;
  int checked = 0;
  for (const char* domain : {"rovers", "satellites", "logistics00", "depot"}) {
    for (const char* problem : {"p01", "p02"}) {
      const auto d = ma / domain / "domain.pddl";
      const auto p = ma / domain / (std::string(problem) + ".pddl");
      if (!std::filesystem::exists(p)) continue;
      INFO(domain << " " << problem);
      const std::string plan = (dir / "plan.json").string();
      const auto planned =
          test::run_mars({"plan", d.string(), p.string(), "-o", plan, "--time-limit", "60s"});
      INFO(planned.err);
      REQUIRE(planned.exit_code == 0);
      const auto valid = test::run_mars({"validate", d.string(), p.string(), plan});
      INFO(valid.out << valid.err);
      CHECK(valid.exit_code == 0);
      ++checked;
    }
  }
  CHECK(checked == 8);
}
