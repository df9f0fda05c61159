// `mars validate` as a user runs it: output on stdout, exit codes 0 / 1 / 31 / 36.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/validate/helpers.h"

using mars::test::run_mars;
using mars::test::TempDir;
using mars::test::write_text;

namespace {

struct Files {
  TempDir dir;
  std::string domain, problem;
  Files() : domain((dir / "domain.pddl").string()), problem((dir / "problem.pddl").string()) {
    write_text(domain, mars::test::kAdlDomain);
    write_text(problem, mars::test::kAdlProblem);
  }
  std::string plan(const std::string& name, const std::string& text) const {
    const std::string path = (dir / name).string();
    write_text(path, text);
    return path;
  }
};

const char* kValid =
    "(go r1 a b)\n(go r1 b a)\n(sweep r1 a)\n(go r1 a hall)\n; cost = 9 (general cost)\n";

}  // namespace

TEST_CASE("mars validate: a valid plan exits 0 with a one-line summary", "[validate][cli]") {
  Files files;
  const auto out =
      run_mars({"validate", files.domain, files.problem, files.plan("ok.plan", kValid)});
  INFO(out.err);
  CHECK(out.exit_code == 0);
  CHECK(out.out == "valid, 4 steps, cost 9\n");
}

TEST_CASE("mars validate: an invalid plan exits 1 with the report on stdout", "[validate][cli]") {
  Files files;
  const auto out = run_mars({"validate", files.domain, files.problem,
                             files.plan("bad.plan", "(go r1 a b)\n(sweep r1 b)\n")});
  CHECK(out.exit_code == 1);
  CHECK_THAT(out.out,
             Catch::StartsWith("not valid: step 2 (line 2): (sweep r1 b) is not applicable"));
  CHECK_THAT(out.out, Catch::Contains("for ?b = b1: (in b1 b) is true, but must be false"));
}

TEST_CASE("mars validate --json: the mars-validation report", "[validate][cli]") {
  Files files;
  const auto ok =
      run_mars({"validate", files.domain, files.problem, files.plan("ok.plan", kValid), "--json"});
  CHECK(ok.exit_code == 0);
  const auto json = nlohmann::json::parse(ok.out);
  CHECK(json["format"] == "mars-validation");
  CHECK(json["version"] == 1);
  CHECK(json["valid"] == true);
  CHECK(json["cost"] == 9);
  CHECK(json["reported_cost"] == 9);
  CHECK(json["length"] == 4);
  CHECK(json["issues"].empty());

  const auto bad = run_mars(
      {"validate", files.domain, files.problem, files.plan("bad.plan", "(go r1 a d)\n"), "--json"});
  CHECK(bad.exit_code == 1);
  const auto report = nlohmann::json::parse(bad.out);
  CHECK(report["valid"] == false);
  CHECK(report["reported_cost"].is_null());
  REQUIRE(report["issues"].size() == 1);
  CHECK(report["issues"][0]["kind"] == "not-applicable");
  CHECK(report["issues"][0]["step"] == 1);
  CHECK(report["issues"][0]["line"] == 1);
  CHECK(report["issues"][0]["action"] == "(go r1 a d)");
  CHECK(report["issues"][0]["reasons"][1] == "  (light d) is false");
}

TEST_CASE("mars validate reads plan.json and standard input", "[validate][cli]") {
  Files files;
  const std::string json = R"j({"format": "mars-plan", "version": 1, "cost": 1,
    "plan": [{"step": 1, "operator": 0, "action": "(go r1 a hall)", "cost": 1}]})j";
  const auto out =
      run_mars({"validate", files.domain, files.problem, files.plan("plan.json", json)});
  CHECK(out.exit_code == 1);  // the goal needs (marked a) too
  CHECK_THAT(out.out, Catch::Contains("(marked a) is false"));
  const auto in = run_mars({"validate", files.domain, files.problem, "-"}, std::string(kValid));
  CHECK(in.exit_code == 0);
  CHECK(in.out == "valid, 4 steps, cost 9\n");
}

TEST_CASE("mars validate: malformed plans and PDDL exit 31 with a located error",
          "[validate][cli]") {
  Files files;
  const std::string plan = files.plan("broken.plan", "(go r1 a b)\n(go r1 b a\n");
  const auto out = run_mars({"validate", files.domain, files.problem, plan});
  CHECK(out.exit_code == 31);
  CHECK(out.out.empty());
  CHECK_THAT(out.err, Catch::Contains(plan + ":2:1: error: missing ')'"));

  const auto missing =
      run_mars({"validate", files.domain, files.problem, (files.dir / "none.plan").string()});
  CHECK(missing.exit_code == 31);
  CHECK_THAT(missing.err, Catch::Contains("none.plan"));

  const std::string bad_pddl = files.plan("bad.pddl", "(define (domain x) (:action\n");
  const auto pddl = run_mars({"validate", bad_pddl, files.problem, plan});
  CHECK(pddl.exit_code == 31);
  CHECK_THAT(pddl.err, Catch::Contains("bad.pddl:"));
}

TEST_CASE("mars validate --help documents the exit codes with an example; bad usage exits 36",
          "[validate][cli]") {
  const auto help = run_mars({"validate", "--help"});
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.out, Catch::Contains("1: the plan is not valid"));
  CHECK_THAT(help.out, Catch::Contains("31: the PDDL or the plan file is malformed"));
  CHECK_THAT(help.out, Catch::Contains("Example:"));
  CHECK_THAT(help.out, Catch::Contains("--json"));
  const auto usage = run_mars({"validate", "only-one-file.pddl"});
  CHECK(usage.exit_code == 36);
}
