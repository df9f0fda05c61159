// What the whole-command mutation (tests/fuzz/commands.py) found, kept as tests: each input
// is refused at its place with exit 31, nothing is written, and names in UTF-8 beyond ASCII
// go through every command whole.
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
const std::string kTeam = (kSource / "problems/mars/team.pddl").string();

// The paper's problem with the waypoint `w1` renamed `to` (after the comments).
std::string paper_with_w1_as(const std::string& to) {
  std::string text = test::read_text(kPaper);
  for (std::size_t at = text.find("(define"); (at = text.find("w1", at)) != std::string::npos;
       at += to.size())
    text.replace(at, 2, to);
  return text;
}

bool is_utf8_json(const std::string& text) {
  return nlohmann::json::accept(text);  // nlohmann refuses JSON that is not UTF-8
}

}  // namespace

TEST_CASE("mars plan: a name with a byte that is not UTF-8 is exit 31 at its place, no plan",
          "[cli][hostile]") {
  test::TempDir dir;
  test::write_text(dir / "problem.pddl", paper_with_w1_as("w\xBF"));
  const auto r =
      test::run_mars({"plan", kDomain, (dir / "problem.pddl").string(), "-o",
                      (dir / "plan.json").string(), "--ipc", (dir / "plan.ipc").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);  // was 32: nlohmann's type_error 316 when plan.json was written
  CHECK_THAT(r.err, Contains("problem.pddl:12:6: error: not UTF-8: byte 0xbf"));
  CHECK(!fs::exists(dir / "plan.json"));
  CHECK(!fs::exists(dir / "plan.ipc"));
}

TEST_CASE("A name in UTF-8 beyond ASCII goes through plan, extend, repair and show whole",
          "[cli][hostile]") {
  test::TempDir dir;
  const std::string w = "w\xC3\xA9\xE6\x97\xA5";  // "wé日"
  test::write_text(dir / "problem.pddl", paper_with_w1_as(w));
  const auto plan = test::run_mars(
      {"plan", kDomain, (dir / "problem.pddl").string(), "-o", (dir / "plan.json").string()});
  INFO(plan.err);
  REQUIRE(plan.exit_code == 0);
  const std::string plan_text = test::read_text(dir / "plan.json");
  CHECK(is_utf8_json(plan_text));
  CHECK_THAT(plan_text, Contains("(sample-rock rover-a rover-a-store " + w + ")"));
  REQUIRE(test::run_mars({"extend", (dir / "plan.json").string(), "--agent", "rover-a", "-o",
                          (dir / "ts.mars").string()})
              .exit_code == 0);
  test::write_text(dir / "blocked.json", "{\"facts\": [\"(at rover-a w2)\", \"(path " + w +
                                             " w3)\", \"(path w3 " + w + ")\"]}");
  const auto repair = test::run_mars(
      {"repair", (dir / "ts.mars").string(), "--state", (dir / "blocked.json").string()});
  INFO(repair.err);
  CHECK((repair.exit_code == 0 || repair.exit_code == 12));
  CHECK(is_utf8_json(repair.out));
  const auto show = test::run_mars({"show", (dir / "ts.mars").string(), "--format", "dot"});
  CHECK(show.exit_code == 0);
  CHECK_THAT(show.out, Contains(w));
}

TEST_CASE("mars plan TASK.sas: a value name that is not UTF-8, or not an atom, is exit 31",
          "[cli][hostile]") {
  test::TempDir dir;
  REQUIRE(
      test::run_mars({"translate", kDomain, kPaper, "-o", (dir / "good.sas").string()}).exit_code ==
      0);
  const std::string good = test::read_text(dir / "good.sas");
  const std::size_t at = good.find("Atom at(rover-a, w1)");
  REQUIRE(at != std::string::npos);
  const int line = 1 + static_cast<int>(std::count(good.begin(), good.begin() + at, '\n'));

  std::string not_utf8 = good;
  not_utf8.replace(at, 20, "Atom at(rover-a, w1\xFF)");
  test::write_text(dir / "bad.sas", not_utf8);
  auto r = test::run_mars({"plan", (dir / "bad.sas").string(), "-o", (dir / "plan.json").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("bad.sas:" + std::to_string(line) + ":20: error: not UTF-8"));

  std::string not_atom = good;
  not_atom.replace(at, 20, "Atom at rover-a w1");
  test::write_text(dir / "bad.sas", not_atom);
  r = test::run_mars({"plan", (dir / "bad.sas").string(), "-o", (dir / "plan.json").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("bad.sas:" + std::to_string(line) + ":"));
  CHECK_THAT(r.err, Contains("the atom is not of the form p(a, b)"));
  CHECK(!fs::exists(dir / "plan.json"));
}

TEST_CASE("mars validate: an IPC plan with a byte that is not UTF-8 is exit 31 at its place",
          "[cli][hostile]") {
  test::TempDir dir;
  test::write_text(dir / "plan.ipc", "(navigate rover-a w2 w1)\n(sample-rock rover-a\xC3 x)\n");
  const auto r =
      test::run_mars({"validate", kDomain, kPaper, (dir / "plan.ipc").string(), "--json"});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("plan.ipc:2:21: error: not UTF-8: byte 0xc3"));
}

TEST_CASE("mars simulate: a scenario's action that is no atom is exit 31 naming the key",
          "[cli][hostile]") {
  test::TempDir dir;
  // Text after the action (was exit 32: the atom reader's error escaped the scenario reader).
  test::write_text(dir / "s.json",
                   "{\"events\": [{\"tick\": 0, \"no_effect\": "
                   "\"(navigate rover-a w2 w1) x\"}]}");
  auto r = test::run_mars({"simulate", kDomain, kTeam, "--agents", "rover-a,rover-b,lander-l",
                           "--scenario", (dir / "s.json").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("events[0].no_effect"));
  CHECK_THAT(r.err, Contains("text after the action"));

  test::write_text(dir / "s.json",
                   "{\"events\": [{\"tick\": 0, \"set\": \"at rover-a w1\", "
                   "\"value\": true}]}");
  r = test::run_mars({"simulate", kDomain, kTeam, "--agents", "rover-a,rover-b,lander-l",
                      "--scenario", (dir / "s.json").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("events[0].set"));
  CHECK_THAT(r.err, Contains("expected '(' to open a atom"));
}

TEST_CASE("mars plan --team-dir: bad input leaves no folder behind", "[cli][hostile]") {
  test::TempDir dir;
  test::write_text(dir / "team.pddl", "(define (problem p) (:domain mars) (:objects rover-a - ");
  const auto r =
      test::run_mars({"plan", kDomain, (dir / "team.pddl").string(), "--agents", "rover-a",
                      "--team-dir", (dir / "team").string(), "-o", (dir / "plan.json").string()});
  CHECK(r.exit_code == 31);
  CHECK(!fs::exists(dir / "team"));
  CHECK(!fs::exists(dir / "plan.json"));
}

TEST_CASE("A T' whose task lists a static atom that is no atom is exit 31 naming the key",
          "[cli][hostile]") {
  test::TempDir dir;
  REQUIRE(test::run_mars({"plan", kDomain, kPaper, "-o", (dir / "plan.json").string()}).exit_code ==
          0);
  REQUIRE(test::run_mars({"extend", (dir / "plan.json").string(), "-o", (dir / "ts.json").string()})
              .exit_code == 0);
  nlohmann::json ts = nlohmann::json::parse(test::read_text(dir / "ts.json"));
  REQUIRE(!ts["task"]["static_atoms"].empty());
  ts["task"]["static_atoms"][0] = "store-of";  // was exit 32 (substr out of range) in repair
  test::write_text(dir / "ts.json", ts.dump());
  const auto r = test::run_mars({"repair", (dir / "ts.json").string(), "--state",
                                 (kSource / "problems/mars/blocked.json").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("task.static_atoms[0]"));
  CHECK_THAT(r.err, Contains("'store-of' is not an atom"));
}

TEST_CASE("mars repair --stream: a line that is not UTF-8 gets an error answer that is JSON",
          "[cli][hostile]") {
  test::TempDir dir;
  REQUIRE(test::run_mars({"plan", kDomain, kPaper, "-o", (dir / "plan.json").string()}).exit_code ==
          0);
  REQUIRE(test::run_mars({"extend", (dir / "plan.json").string(), "-o", (dir / "ts.mars").string()})
              .exit_code == 0);
  const std::string good = test::read_text(kSource / "problems/mars/blocked.json");
  std::string line;
  for (char c : good)
    if (c != '\n') line += c;
  std::string bad = line;
  bad.insert(bad.find("w1"), "\xC0");
  const auto r = test::run_mars({"repair", (dir / "ts.mars").string(), "--stream"},
                                line + "\n" + bad + "\n" + line + "\n");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);  // was 32: the parse error quoted the byte, and dump() threw
  std::vector<nlohmann::json> answers;
  std::size_t start = 0;
  for (std::size_t end; (end = r.out.find('\n', start)) != std::string::npos; start = end + 1)
    answers.push_back(nlohmann::json::parse(r.out.substr(start, end - start)));
  REQUIRE(answers.size() == 3);
  CHECK(answers[0]["status"] == "repaired");
  CHECK(answers[1]["status"] == "error");
  CHECK(answers[1]["exit_code"] == 31);
  CHECK_THAT(answers[1]["error"].get<std::string>(), Contains("stdin line 2"));
  CHECK(answers[2]["status"] == "repaired");
}

TEST_CASE("A T' with figures of the wrong type reads them leniently; its options strictly",
          "[cli][hostile]") {
  test::TempDir dir;
  REQUIRE(test::run_mars({"plan", kDomain, kPaper, "-o", (dir / "plan.json").string()}).exit_code ==
          0);
  REQUIRE(test::run_mars({"extend", (dir / "plan.json").string(), "-o", (dir / "ts.json").string()})
              .exit_code == 0);
  nlohmann::json ts = nlohmann::json::parse(test::read_text(dir / "ts.json"));
  REQUIRE(ts["figures"]["steps"].is_array());
  REQUIRE(!ts["figures"]["steps"].empty());
  ts["figures"]["steps"][0]["no_effect"]["connected"] = "all";  // was exit 32 (type_error 302)
  ts["figures"]["seconds"] = nullptr;
  test::write_text(dir / "ts.json", ts.dump());
  const std::string state = (kSource / "problems/mars/blocked.json").string();
  auto r = test::run_mars({"repair", (dir / "ts.json").string(), "--state", state});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  ts["options"]["seed_budget"] = "lots";
  test::write_text(dir / "ts.json", ts.dump());
  r = test::run_mars({"repair", (dir / "ts.json").string(), "--state", state});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("options.seed_budget"));
}

TEST_CASE("mars repair --state-pddl: a byte that is not UTF-8 is exit 31 at its place",
          "[cli][hostile]") {
  test::TempDir dir;
  REQUIRE(test::run_mars({"plan", kDomain, kPaper, "-o", (dir / "plan.json").string()}).exit_code ==
          0);
  REQUIRE(test::run_mars({"extend", (dir / "plan.json").string(), "-o", (dir / "ts.mars").string()})
              .exit_code == 0);
  test::write_text(dir / "state.pddl", "(:init (at rover-a w2)\n  (visible w1\xE2\x82 w4))\n");
  const auto r = test::run_mars(
      {"repair", (dir / "ts.mars").string(), "--state-pddl", (dir / "state.pddl").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);  // was 32: the atom went into the answer, and dump() threw
  CHECK_THAT(r.err, Contains("state.pddl:2:14: error: not UTF-8: bytes 0xe2 0x82"));
}

TEST_CASE(
    "mars simulate: an event that leaves two values of one variable is a failure to fix, "
    "not bad input",
    "[cli][hostile]") {
  test::TempDir dir;
  // The lander is set at w6 and never taken from w5: a world the agents' T' cannot read.
  test::write_text(dir / "s.json",
                   "{\"events\": [{\"tick\": 2, \"set\": "
                   "\"(at-lander lander-l w6)\", \"value\": true}]}");
  for (const char* composition : {"parties", "one-monitor"}) {
    INFO(composition);
    const auto r =
        test::run_mars({"simulate", kDomain, kTeam, "--agents", "rover-a,rover-b,lander-l",
                        "--composition", composition, "--scenario", (dir / "s.json").string()});
    INFO(r.err);
    CHECK((r.exit_code == 0 || r.exit_code == 12));  // was 31, from inside the run
    const nlohmann::json summary = nlohmann::json::parse(r.out, nullptr, false);
    REQUIRE(!summary.is_discarded());
    CHECK(summary["failures"].get<int>() >= 0);
  }
}

TEST_CASE("mars validate --events: an act whose action is no action is exit 31 at its line",
          "[cli][hostile]") {
  // Found by tests/fuzz/commands.py (seed 1, case 1216): the action reader's error escaped
  // as an internal error (exit 32).
  test::TempDir dir;
  test::write_text(dir / "run.jsonl",
                   "{\"kind\": \"tick\", \"body\": {}}\n"
                   "{\"kind\": \"act\", \"body\": {\"action\": \"rover-a w1\"}}\n");
  const auto r =
      test::run_mars({"validate", kDomain, kTeam, "--events", (dir / "run.jsonl").string()});
  INFO(r.err);
  CHECK(r.exit_code == 31);
  CHECK_THAT(r.err, Contains("run.jsonl:2"));
  CHECK_THAT(r.err, Contains("expected '(' to open a action"));
}
