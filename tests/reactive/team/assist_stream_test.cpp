// `mars assist --stream`: the helpers' T's loaded once, one request a line, and each answer
// the one `mars assist` gives for that state and request; a bad line gets an error answer
// and the stream goes on.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "core/file_io.h"
#include "tests/support/test_support.h"

using namespace mars;
using nlohmann::json;

namespace {

// The answer without what differs between runs: timings.
json without_timings(json answer) {
  answer.erase("timings");
  for (json& h : answer["helpers"]) {
    h.erase("time_us");
    h.erase("cpu_us");
  }
  return answer;
}

}  // namespace

TEST_CASE("mars assist --stream answers each request as mars assist does", "[reactive][team]") {
  const auto src = test::source_dir();
  test::TempDir dir;
  const std::string team = (dir / "team").string();
  const auto planned =
      test::run_mars({"plan", (src / "domains/mars/domain.pddl").string(),
                      (src / "problems/mars/team.pddl").string(), "--agents",
                      "rover-a,rover-b,lander-l", "--team-dir", team, "-o", team + "/plan.json"});
  REQUIRE(planned.exit_code == 0);
  for (const char* agent : {"rover-a", "rover-b", "lander-l"})
    REQUIRE(
        test::run_mars({"extend", team + "/" + agent + ".json", "-o", team + "/" + agent + ".mars"})
            .exit_code == 0);
  const std::string blocked = (src / "problems/mars/team-blocked.json").string();
  const auto need = test::run_mars({"repair", team + "/rover-a.mars", "--state", blocked});
  REQUIRE(need.exit_code == 12);
  write_file_atomically((dir / "need.json").string(), need.out);
  const std::vector<std::string> helpers = {"--helper", team + "/rover-b.mars", "--helper",
                                            team + "/lander-l.mars"};
  std::vector<std::string> single = {"assist"};
  single.insert(single.end(), helpers.begin(), helpers.end());
  single.insert(single.end(), {"--state", blocked, "--request", (dir / "need.json").string()});
  const auto once = test::run_mars(single);
  REQUIRE(once.exit_code == 0);
  const json expected = without_timings(json::parse(once.out));
  REQUIRE(expected["status"] == "helped");

  json state = json::parse(read_file(blocked));
  json with_request = state;
  with_request["request"] = json::parse(need.out);
  json with_fluents = state;
  with_fluents["from"] = "rover-a";
  with_fluents["fluents"] = expected["request"]["fluents"];
  json never = with_fluents;
  never["policy"] = "never";
  const std::string input = with_request.dump() + "\n" + "not json\n\n" + with_fluents.dump() +
                            "\n" + json{{"facts", json::array()}}.dump() + "\n" + never.dump() +
                            "\n" + with_request.dump() + "\n";
  std::vector<std::string> stream = {"assist"};
  stream.insert(stream.end(), helpers.begin(), helpers.end());
  stream.push_back("--stream");
  const auto out = test::run_mars(stream, input);
  REQUIRE(out.exit_code == 0);
  std::vector<json> answers;
  std::istringstream lines(out.out);
  for (std::string line; std::getline(lines, line);) answers.push_back(json::parse(line));
  REQUIRE(answers.size() == 6);  // the blank line is skipped
  CHECK(without_timings(answers[0]) == expected);
  CHECK(answers[0]["timings"].contains("query_s"));
  CHECK(answers[1]["status"] == "error");
  CHECK(answers[1]["line"] == 2);
  CHECK(answers[1]["exit_code"] == 31);
  CHECK(without_timings(answers[2]) == expected);  // "from" and "fluents" instead
  CHECK(answers[3]["status"] == "error");          // no request at all
  CHECK_THAT(answers[3]["error"].get<std::string>(), Catch::Contains("no request"));
  CHECK(answers[4]["status"] == "needs-replan");  // this line's policy: never
  for (const json& h : answers[4]["helpers"]) CHECK(h["answer"] == "will-not");
  CHECK(without_timings(answers[5]) == expected);  // the policy was that line's alone

  // One way in: a state file and the stream exclude each other.
  std::vector<std::string> both = stream;
  both.insert(both.end(), {"--state", blocked});
  CHECK(test::run_mars(both, "").exit_code == 36);
}
