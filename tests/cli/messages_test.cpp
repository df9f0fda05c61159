// Messages a user can act on: the command word, a forgotten argument, numbers in plain words,
// and help that lists what exists.
#include <catch2/catch.hpp>

#include "tests/support/test_support.h"

using namespace mars;
using Catch::Matchers::Contains;

namespace {
const std::string kDomain = (test::source_dir() / "domains/mars/domain.pddl").string();
const std::string kProblem = (test::source_dir() / "problems/mars/paper.pddl").string();
const char* kCommands = "check, translate, plan, validate, extend, repair, show";
}  // namespace

TEST_CASE("an unknown command lists the commands", "[cli][messages]") {
  auto r = test::run_mars({"frob"});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err,
             Contains(std::string("unknown command 'frob'; the commands are: ") + kCommands));
  r = test::run_mars({"-q", "plam", kDomain});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains("unknown command 'plam'"));
  r = test::run_mars({});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains(std::string("give a command: ") + kCommands));
  CHECK(test::run_mars({"--help"}).exit_code == 0);
  CHECK(test::run_mars({"--version"}).exit_code == 0);
}

TEST_CASE("a forgotten argument is named", "[cli][messages]") {
  auto r = test::run_mars({"plan", kDomain});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains("is PDDL, not a SAS+ task: give the problem file too"));
  r = test::run_mars({"check", kDomain});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains("PROBLEM"));
  r = test::run_mars({"validate", kDomain, kProblem});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains("PLAN"));
}

TEST_CASE("a number out of range is said in plain numbers", "[cli][messages]") {
  const auto r = test::run_mars({"plan", kDomain, kProblem, "--search", "wastar", "--weight", "0"});
  CHECK(r.exit_code == 36);
  CHECK_THAT(r.err, Contains("'0' is not a whole number >= 1"));
  CHECK(r.err.size() < 300);  // not CLI11's range up to 1.8e308 written out
}

TEST_CASE("plan --help lists every search", "[cli][messages]") {
  const auto r = test::run_mars({"plan", "--help"});
  CHECK(r.exit_code == 0);
  for (const char* search : {"lazy-gbfs", "lama", "gbfs", "astar", "wastar"})
    CHECK_THAT(r.out, Contains(search));
}

TEST_CASE("the man page and the bash completion name every command and option", "[cli][install]") {
  const auto man = test::run_mars({"--export-man"});
  const auto completion = test::run_mars({"--export-bash-completion"});
  REQUIRE(man.exit_code == 0);
  REQUIRE(completion.exit_code == 0);
  CHECK_THAT(man.out, Contains(".TH MARS 1"));
  for (const char* command :
       {"check", "translate", "plan", "validate", "extend", "repair", "show"}) {
    CHECK_THAT(man.out, Contains(std::string(".SS mars ") + command));
    CHECK_THAT(completion.out, Contains(std::string("    ") + command + ") opts="));
  }
  for (const char* option : {"\\-\\-optimal", "\\-\\-ipc", "\\-\\-keep\\-static",
                             "\\-\\-state\\-pddl", "\\-\\-max\\-states", "\\-\\-json"})
    CHECK_THAT(man.out, Contains(option));
  CHECK_THAT(completion.out, Contains("--failed-step"));
  CHECK_THAT(completion.out, Contains("complete -o filenames -F _mars mars"));
}
