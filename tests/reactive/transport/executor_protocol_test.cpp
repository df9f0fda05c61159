// The executor protocol's objects (reactive/transport/executor_protocol.h) and its carrier
// over a child's stdin and stdout (reactive/control/child_executor.h): what mars writes,
// what it reads from an executor, how a bad answer is named, and a child that exits, hangs
// or will not end.
#include "reactive/transport/executor_protocol.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "reactive/control/child_executor.h"

using namespace mars;
using namespace mars::reactive;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::string error_of(const std::string& line) {
  try {
    read_executor_answer(line, "the executor of rover-a");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

TEST_CASE("executor protocol: what mars sends", "[reactive][executor]") {
  const json hello =
      json::parse(hello_line({{"rover-a"}, {"rover-a", "rover-b"}, "/d.pddl", "/p.pddl"}));
  CHECK(hello["type"] == "hello");
  CHECK(hello["protocol"] == "mars-executor");
  CHECK(hello["version"] == kExecutorProtocolVersion);
  CHECK(hello["agents"] == json::array({"rover-a"}));
  CHECK(hello["team"] == json::array({"rover-a", "rover-b"}));
  const json dispatch =
      json::parse(dispatch_line({7, 3, "rover-a", "(navigate rover-a w2 w1)", 2.5}));
  CHECK(dispatch == json{{"type", "dispatch"},
                         {"id", 7},
                         {"tick", 3},
                         {"agent", "rover-a"},
                         {"action", "(navigate rover-a w2 w1)"},
                         {"deadline_s", 2.5}});
  const json sense = json::parse(sense_line({8, 4, {"(at rover-a w1)"}}));
  CHECK(sense["believed"] == json::array({"(at rover-a w1)"}));
  CHECK(json::parse(stop_line("goal-reached"))["status"] == "goal-reached");
  // One line each: a newline inside would split an object on a stdin carrier.
  CHECK(hello_line({{"a\nb"}, {}, "", ""}).find('\n') == std::string::npos);
}

TEST_CASE("executor protocol: the answers mars reads", "[reactive][executor]") {
  const ExecutorAnswer ready =
      read_executor_answer(R"j({"type": "ready", "version": 1, "agents": ["rover-a"]})j", "x");
  CHECK(ready.kind == ExecutorAnswer::Kind::Ready);
  CHECK(ready.version == 1);
  CHECK(ready.agents == std::vector<std::string>{"rover-a"});

  const ExecutorAnswer done = read_executor_answer(
      R"j({"type": "outcome", "id": 4, "outcome": "done", "world": ["(at rover-a w1)"]})j", "x");
  CHECK(done.kind == ExecutorAnswer::Kind::Outcome);
  CHECK(done.id == 4);
  CHECK(done.outcome == ActionOutcome::Done);
  REQUIRE(done.senses.world);
  CHECK(*done.senses.world == std::vector<std::string>{"(at rover-a w1)"});

  const ExecutorAnswer failed = read_executor_answer(
      R"j({"type": "outcome", "id": 5, "agent": "rover-a", "action": "(drop rover-a s)",
          "outcome": "failed", "reason": "stuck", "true": ["(full s)"], "false": ["(empty s)"]})j",
      "x");
  CHECK(failed.outcome == ActionOutcome::Failed);
  CHECK(failed.reason == "stuck");
  CHECK(failed.action == "(drop rover-a s)");
  CHECK_FALSE(failed.senses.world);
  CHECK(failed.senses.true_atoms == std::vector<std::string>{"(full s)"});
  CHECK(failed.senses.false_atoms == std::vector<std::string>{"(empty s)"});

  const ExecutorAnswer sensed =
      read_executor_answer(R"j({"type": "sensed", "id": 6, "true": []})j", "x");
  CHECK(sensed.kind == ExecutorAnswer::Kind::Sensed);
  CHECK(read_executor_answer(R"j({"type": "outcome", "id": 1, "outcome": "no-effect"})j", "x")
            .outcome == ActionOutcome::NoEffect);
}

TEST_CASE("executor protocol: a bad answer is named by its key", "[reactive][executor]") {
  CHECK_THAT(error_of("this is not JSON {"),
             Catch::Contains("the executor of rover-a") && Catch::Contains("not JSON"));
  CHECK_THAT(error_of(R"j(["ready"])j"), Catch::Contains("object"));
  CHECK_THAT(error_of(R"j({"type": "outcome", "outcome": "done"})j"), Catch::Contains("'id'"));
  CHECK_THAT(error_of(R"j({"type": "outcome", "id": 1, "outcome": "exploded"})j"),
             Catch::Contains("'outcome'") && Catch::Contains("exploded"));
  CHECK_THAT(error_of(R"j({"type": "outcome", "id": 1, "outcome": "done", "true": ["(a)", 3]})j"),
             Catch::Contains("true[1]"));
  CHECK_THAT(error_of(R"j({"type": "sensed", "id": 1, "world": [], "true": []})j"),
             Catch::Contains("not both"));
  CHECK_THAT(error_of(R"j({"type": "hello"})j"), Catch::Contains("'type'"));
  CHECK_THAT(error_of(R"j({"type": "ready"})j"), Catch::Contains("'version'"));
  // The id of an answer that is bad otherwise: it can still be matched to its request.
  CHECK(read_answer_id(R"j({"type": "outcome", "id": 12, "outcome": 5})j") == 12);
  CHECK_FALSE(read_answer_id("garbage"));
}

TEST_CASE("child executor: lines both ways, and how it ended", "[reactive][executor]") {
  ChildExecutor echo("cat");
  CHECK(echo.wait_connected(std::chrono::milliseconds(0)));
  echo.send(R"j({"type": "sense"})j");
  auto r = echo.receive(std::chrono::milliseconds(5000));
  REQUIRE(r.status == ExecutorLink::Received::Status::Line);
  CHECK(r.line == R"j({"type": "sense"})j");
  echo.close(std::chrono::milliseconds(2000));

  // Blank lines are skipped; a crash is "gone" with its exit code.
  ChildExecutor crash("read x; printf '\\n  \\nlast\\n'; exit 3");
  crash.send("go");
  r = crash.receive(std::chrono::milliseconds(5000));
  REQUIRE(r.status == ExecutorLink::Received::Status::Line);
  CHECK(r.line == "last");
  r = crash.receive(std::chrono::milliseconds(5000));
  CHECK(r.status == ExecutorLink::Received::Status::Gone);
  CHECK_THAT(r.why, Catch::Contains("exited with code 3"));
  crash.send("after it is gone");  // lost, not a SIGPIPE that ends mars
  CHECK(crash.receive(std::chrono::milliseconds(100)).status ==
        ExecutorLink::Received::Status::Gone);

  // A silent one: the wait ends at its timeout.
  ChildExecutor silent("sleep 30");
  const auto start = Clock::now();
  CHECK(silent.receive(std::chrono::milliseconds(300)).status ==
        ExecutorLink::Received::Status::Timeout);
  CHECK(seconds_since(start) < 5);
}

TEST_CASE("child executor: one that will not end is ended", "[reactive][executor]") {
  // It ignores the end of its input and SIGTERM: SIGKILL ends it, the group with it.
  ChildExecutor stubborn("trap '' TERM; while :; do sleep 0.1; done");
  const auto start = Clock::now();
  stubborn.close(std::chrono::milliseconds(300));
  CHECK(seconds_since(start) < 10);
  CHECK(stubborn.receive(std::chrono::milliseconds(100)).status ==
        ExecutorLink::Received::Status::Gone);
}

TEST_CASE("child executor: {agent} in the command is the agent's name, quoted",
          "[reactive][executor]") {
  CHECK(command_for_agent("robot --name {agent} --log {agent}.log", "rover-a") ==
        "robot --name 'rover-a' --log 'rover-a'.log");
  CHECK(command_for_agent("robot", "rover-a") == "robot");
  CHECK(command_for_agent("x {agent}", "it's") == "x 'it'\\''s'");
}
