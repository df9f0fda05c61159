// `mars check` as a user runs it: exit codes, stdout only on success, the diagnostic on
// stderr, and JSON that parses.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/parser/bad_files.h"
#include "tests/support/test_support.h"

using namespace mars;

namespace {
const std::string kGood = (test::source_dir() / "tests/data/good").string();
}

TEST_CASE("mars check: a good task, text summary", "[cli][check]") {
  const auto r = test::run_mars({"check", kGood + "/domain.pddl", kGood + "/problem.pddl"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("domain: rovers-lite"));
  CHECK_THAT(r.out, Catch::Contains("problem: two-samples"));
  CHECK_THAT(r.out, Catch::Contains("requirements: :strips :typing"));
  CHECK_THAT(r.out, Catch::Contains("types: 6: object place locatable rover sample base"));
  CHECK_THAT(r.out, Catch::Contains("objects: 6: home r1 s1 s2 w1 w2"));
  CHECK_THAT(r.out, Catch::Contains("predicates: 5: at road carrying free marked"));
  CHECK_THAT(r.out, Catch::Contains("actions: 3: drive pick unload"));
  CHECK_THAT(r.out, Catch::Contains("init facts: 10 (and 5 function values)"));
  CHECK_THAT(r.out, Catch::Contains("goal atoms: 3"));
  CHECK(r.err.empty());
}

TEST_CASE("mars check --json", "[cli][check]") {
  const auto r =
      test::run_mars({"check", kGood + "/domain.pddl", kGood + "/problem.pddl", "--json"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["format"] == "mars-check");
  CHECK(j["version"] == 1);
  CHECK(j["domain"]["name"] == "rovers-lite");
  CHECK(j["problem"]["name"] == "two-samples");
  CHECK(j["problem"]["domain"] == "rovers-lite");
  CHECK(j["types"].size() == 6);
  CHECK(j["objects"] == nlohmann::json({"home", "r1", "s1", "s2", "w1", "w2"}));
  CHECK(j["predicates"].size() == 5);
  CHECK(j["actions"] == nlohmann::json({"drive", "pick", "unload"}));
  CHECK(j["functions"] == nlohmann::json({"total-cost", "distance"}));
  CHECK(j["init_facts"] == 10);
  CHECK(j["init_function_values"] == 5);
  CHECK(j["goal_atoms"] == 3);
  CHECK(j["metric"] == "minimize");
  CHECK(j["warnings"].empty());
}

TEST_CASE("mars check: every bad file gives its exit code and located message", "[cli][check]") {
  const auto cases = test::bad_file_cases();
  REQUIRE(cases.size() >= 30);
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.bad.filename().string()) {
      for (bool json : {false, true}) {
        std::vector<std::string> args = {"check", c.domain.string(), c.problem.string()};
        if (json) args.push_back("--json");
        const auto r = test::run_mars(args);
        INFO(r.err);
        CHECK(r.exit_code == c.code);
        CHECK(r.out.empty());
        CHECK_THAT(r.err, Catch::StartsWith(
                              fmt::format("{}:{}:{}: error: ", c.bad.string(), c.line, c.column)));
        CHECK_THAT(r.err, Catch::Contains(c.message));
        // Not a crash: a single diagnostic with the source line and a caret (when the
        // file has a line to show).
        if (c.line > 0 && c.code != 0 && !std::filesystem::is_empty(c.bad))
          CHECK_THAT(r.err, Catch::Contains("^"));
      }
    }
  }
}

TEST_CASE("mars check: 200 000 nested lists exit 31", "[cli][check]") {
  test::TempDir dir;
  std::string deep = "(define (domain d) (:predicates (p)) (:action a :precondition ";
  for (int i = 0; i < 200000; ++i) deep += "(and ";
  test::write_text(dir / "deep.pddl", deep + std::string(200000, ')') + "))\n");
  test::write_text(dir / "bare.pddl", std::string(200000, '('));
  const auto r = test::run_mars({"check", (dir / "deep.pddl").string(), kGood + "/problem.pddl"});
  CHECK(r.exit_code == 31);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("deep.pddl:1:"));
  CHECK_THAT(r.err, Catch::Contains("nested deeper than 1000 levels"));
  const auto bare =
      test::run_mars({"check", (dir / "bare.pddl").string(), kGood + "/problem.pddl"});
  CHECK(bare.exit_code == 31);
  CHECK(bare.out.empty());
  CHECK_THAT(bare.err, Catch::Contains("bare.pddl:1:"));
}

TEST_CASE("mars check: missing file, wrong domain name, usage", "[cli][check]") {
  auto r = test::run_mars({"check", kGood + "/nope.pddl", kGood + "/problem.pddl"});
  CHECK(r.exit_code == 31);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("nope.pddl"));

  test::TempDir dir;
  std::string problem = test::read_text(kGood + "/problem.pddl");
  problem.replace(problem.find("(:domain rovers-lite)"), 21, "(:domain rover-lite)");
  test::write_text(dir / "p.pddl", problem);
  r = test::run_mars({"check", kGood + "/domain.pddl", (dir / "p.pddl").string()});
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("warning: "));
  CHECK_THAT(r.err, Catch::Contains("names domain 'rover-lite', but the domain file defines "
                                    "'rovers-lite'"));
  CHECK_THAT(r.out, Catch::Contains("1 warning"));

  r = test::run_mars({"check", kGood + "/domain.pddl"});
  CHECK(r.exit_code == 36);
  CHECK(r.out.empty());

  r = test::run_mars({"check", "--help"});
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Example:"));
  CHECK_THAT(r.out, Catch::Contains("mars check"));
}

TEST_CASE("mars check passes on every benchmark pair", "[cli][check][benchmarks]") {
  const auto instances = test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  for (const auto& i : instances) {
    const auto r = test::run_mars({"check", i.domain.string(), i.problem.string(), "--json"});
    INFO(i.domain.string() << " " << i.problem.string() << "\n" << r.err);
    CHECK(r.exit_code == 0);
    CHECK(nlohmann::json::parse(r.out)["format"] == "mars-check");
  }
}

TEST_CASE("mars check -v names each Fast Downward leniency with its place",
          "[cli][check][lenient]") {
  const std::string dir = (test::source_dir() / "tests/data/lenient").string();
  const std::string domain = dir + "/domain.pddl", problem = dir + "/problem.pddl";
  auto r = test::run_mars({"check", domain, problem});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());  // not without -v
  CHECK_THAT(r.out, Catch::Contains("read as Fast Downward reads it: 6 constructs outside PDDL "
                                    "(-v lists them)"));
  r = test::run_mars({"-v", "check", domain, problem});
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("warning: " + domain +
                                    ":10:19: 'at' directly followed by '?x' is read as two names, "
                                    "as Fast Downward reads it (4 times in this file)"));
  CHECK_THAT(r.err, Catch::Contains("warning: " + domain + ":9:11: type 'car' declared again"));
  CHECK_THAT(r.err, Catch::Contains("warning: " + problem + ":8:50: '(not ...)' in ':init'"));
  r = test::run_mars({"check", domain, problem, "--json"});
  const auto json = nlohmann::json::parse(r.out);
  CHECK(json["leniencies"].size() == 6);
  CHECK(json["predicates"].size() == 4);  // `free` once
}

TEST_CASE("the lenient ferry is planned, and the plan validates against the PDDL",
          "[cli][lenient]") {
  const std::string dir = (test::source_dir() / "tests/data/lenient").string();
  test::TempDir out;
  const std::string plan = (out / "plan.ipc").string();
  auto r = test::run_mars({"plan", dir + "/domain.pddl", dir + "/problem.pddl", "-o",
                           (out / "plan.json").string(), "--ipc", plan});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // board c1, sail, debark c1, sail back, board c2, sail, debark c2: car has both parents.
  CHECK(nlohmann::json::parse(r.out)["length"] == 7);
  r = test::run_mars({"validate", dir + "/domain.pddl", dir + "/problem.pddl", plan});
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("valid, 7 steps"));
}

TEST_CASE("the hard benchmarks load, IPC storage with its type declared twice",
          "[cli][check][benchmarks]") {
  const auto root = test::benchmarks_dir();
  const auto hard = root ? root->parent_path() / "benchmarks-hard" : std::filesystem::path();
  if (!root || !std::filesystem::is_directory(hard)) {
    WARN("benchmarks-hard not found next to the benchmarks: skipped");
    return;
  }
  int pairs = 0;
  for (const auto& folder : std::filesystem::directory_iterator(hard)) {
    if (!folder.is_directory()) continue;
    for (const char* p : {"p01.pddl", "p02.pddl", "p03.pddl"}) {
      const auto problem = folder.path() / p;
      if (!std::filesystem::exists(problem)) continue;
      const auto r = test::run_mars(
          {"-v", "check", (folder.path() / "domain.pddl").string(), problem.string()});
      INFO(problem.string() << "\n" << r.err);
      CHECK(r.exit_code == 0);
      if (folder.path().filename() == "storage")
        CHECK_THAT(r.err, Catch::Contains("type 'area' declared again"));
      ++pairs;
    }
  }
  CHECK(pairs >= 10);
}
