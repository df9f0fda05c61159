// `mars run --executor-broker`: the reference executor of examples/executor/ as one Python
// process per robot, each a client of a mosquitto broker of the test's own, reached on the
// executor topics of docs/messages.md. The Mars team reaches the goal through the failures
// its executors inject; a robot whose process is killed is noticed by its last will and
// the others finish without it; a robot that never comes is exit 35. Skips without the
// mosquitto binary or python3-paho-mqtt.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "tests/support/broker.h"
#include "tests/support/test_support.h"

namespace mars::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

const std::string kDomain = (source_dir() / "domains/mars/domain.pddl").string();
const std::string kTeam = (source_dir() / "problems/mars/team.pddl").string();
const std::string kScenario = (source_dir() / "problems/mars/team-scenario.json").string();
const std::vector<std::string> kAgents = {"rover-a", "rover-b", "lander-l"};

// The Python that has paho: `python3` on the PATH, else Debian's own (a python3 of pyenv or
// a virtualenv first on the PATH does not see Debian's python3-paho-mqtt).
const std::optional<std::string>& python_with_paho() {
  static const std::optional<std::string> found = []() -> std::optional<std::string> {
    for (const char* python : {"python3", "/usr/bin/python3"})
      if (std::system(
              (std::string(python) + " -c 'import paho.mqtt.client' >/dev/null 2>&1").c_str()) == 0)
        return std::string(python);
    return std::nullopt;
  }();
  return found;
}
bool paho_missing() { return !python_with_paho(); }

#define SKIP_WITHOUT_BROKER_OR_PAHO()                                                        \
  if (!TestBroker::binary()) {                                                               \
    WARN("skipped: no mosquitto broker binary (apt-get install mosquitto)");                 \
    return;                                                                                  \
  }                                                                                          \
  if (paho_missing()) {                                                                      \
    WARN("skipped: python3-paho-mqtt is not installed (apt-get install python3-paho-mqtt)"); \
    return;                                                                                  \
  }

std::string unique_team() {
  return "executors-" + std::to_string(getpid()) + "-" +
         std::to_string(std::random_device{}() % 100000);
}

// A shell command as a child of the test, its stderr to a file, in a process group of its
// own that is killed when the object dies.
class Process {
 public:
  Process(const std::string& command, const fs::path& err) {
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      setpgid(0, 0);
      const int null = open("/dev/null", O_RDWR);
      const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(null, STDIN_FILENO);
      dup2(null, STDOUT_FILENO);
      dup2(e, STDERR_FILENO);
      execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    setpgid(pid_, pid_);
  }
  ~Process() {
    ::kill(-pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  void kill() { ::kill(-pid_, SIGKILL); }

 private:
  pid_t pid_ = -1;
};

std::string executor(const std::string& url, const std::string& team, const std::string& agent,
                     const std::string& flags) {
  return *python_with_paho() + " '" +
         (source_dir() / "examples/executor/mars_executor.py").string() + "' --broker " + url +
         " --team " + team + " --agent " + agent + " " + flags;
}

bool wait_for_text(const fs::path& file, const std::string& text, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (read_text(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

bool goal_in(const json& world) { return world["goal_holds"] == true; }

}  // namespace

TEST_CASE("executors over MQTT: the Mars team, one robot process each, through its failures",
          "[fleet][run]") {
  SKIP_WITHOUT_BROKER_OR_PAHO();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  std::vector<std::unique_ptr<Process>> robots;
  for (const std::string& agent : kAgents)
    robots.push_back(
        std::make_unique<Process>(executor(broker.url(), team, agent,
                                           "--scenario '" + kScenario + "' --world-out '" +
                                               (dir / (agent + ".json")).string() + "'"),
                                  dir / (agent + ".err")));
  const auto r = run_mars_within({"-q", "run", kDomain, kTeam, "--agents=rover-a,rover-b,lander-l",
                                  "--executor-broker", broker.url(), "--team", team},
                                 std::chrono::seconds(240));
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["executors"] == broker.url());
  CHECK(summary["failures"] == 4);
  // The same failures and fixes as over stdin/stdout and in the simulation.
  const auto simulated = run_mars({"-q", "simulate", kDomain, kTeam,
                                   "--agents=rover-a,rover-b,lander-l", "--scenario", kScenario});
  REQUIRE(simulated.exit_code == 0);
  const json expected = json::parse(simulated.out);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(summary["failure_list"][k]["agent"] == expected["failure_list"][k]["agent"]);
    CHECK(summary["failure_list"][k]["fixed_by"] == expected["failure_list"][k]["fixed_by"]);
  }
  for (const std::string& agent : kAgents) {
    INFO(agent);
    REQUIRE(wait_for_text(dir / (agent + ".err"), "stop: goal-reached", 10s));
    REQUIRE(fs::exists(dir / (agent + ".json")));
    CHECK(goal_in(json::parse(read_text(dir / (agent + ".json")))));
  }
}

TEST_CASE("executors over MQTT: a robot killed mid-run is lost by its last will, not a hang",
          "[fleet][run]") {
  SKIP_WITHOUT_BROKER_OR_PAHO();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  std::map<std::string, std::unique_ptr<Process>> robots;
  for (const std::string agent : {"rover-a", "lander-l"})
    robots[agent] =
        std::make_unique<Process>(executor(broker.url(), team, agent, ""), dir / (agent + ".err"));
  // Rover B's actions take a while (late by far, past three deadlines: mars would take it
  // as gone by then anyway); it is killed while its first one runs, and its last will tells
  // mars at once.
  robots["rover-b"] = std::make_unique<Process>(
      executor(broker.url(), team, "rover-b", "--late-at-tick 0 --late-by 120"),
      dir / "rover-b.err");
  std::thread killer([&] {
    if (wait_for_text(dir / "rover-b.err", "answers", 120s)) robots["rover-b"]->kill();
  });
  const auto r = run_mars_within({"-q", "run", kDomain, kTeam, "--agents=rover-a,rover-b,lander-l",
                                  "--executor-broker", broker.url(), "--team", team, "--deadline",
                                  "30", "--events", (dir / "events.jsonl").string()},
                                 std::chrono::seconds(240));
  killer.join();
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.seconds < 30);  // the will came, not the deadline
  CHECK(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["lost"] == json::array({"rover-b"}));
  CHECK(summary["status"] == "goal-reached");
  CHECK(read_text(dir / "events.jsonl").find("last will") != std::string::npos);
}

TEST_CASE("executors over MQTT: a malformed and a late answer are no outcome, the run goes on",
          "[fleet][run]") {
  SKIP_WITHOUT_BROKER_OR_PAHO();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  // Rover A's first answer is not JSON; rover B's first comes 1.5 s after its deadline of 1 s
  // (and is dropped when it comes). Each is no outcome: the world is sensed again and the
  // monitor judges the action from it; neither robot is lost.
  Process a(executor(broker.url(), team, "rover-a", "--malformed-at-tick 0"), dir / "a.err");
  Process b(executor(broker.url(), team, "rover-b", "--late-at-tick 0 --late-by 1.5"),
            dir / "b.err");
  Process l(executor(broker.url(), team, "lander-l", ""), dir / "l.err");
  const auto r = run_mars_within({"-q", "run", kDomain, kTeam, "--agents=rover-a,rover-b,lander-l",
                                  "--executor-broker", broker.url(), "--team", team, "--deadline",
                                  "1", "--events", (dir / "events.jsonl").string()},
                                 std::chrono::seconds(240));
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "goal-reached");
  CHECK_FALSE(summary.contains("lost"));
  // outcome -> (executor, action)
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> troubles;
  std::istringstream in(read_text(dir / "events.jsonl"));
  for (std::string line; std::getline(in, line);) {
    const json m = json::parse(line);
    if (m["kind"] == "event" && m["body"].contains("executor"))
      troubles[m["body"]["outcome"]].emplace_back(m["body"]["executor"], m["body"]["action"]);
  }
  using Trouble = std::pair<std::string, std::string>;
  CHECK(troubles["malformed"] == std::vector<Trouble>{{"rover-a", "(navigate rover-a w2 w1)"}});
  // Rover B's executor does one thing at a time: while it sleeps past the deadline of its
  // first action, the sense request mars sends at once to learn what that action did ("" action)
  // is late as well; a later answer (the action it already did) puts mars's belief right.
  REQUIRE(troubles["late"].size() == 2);
  CHECK(troubles["late"][0] == Trouble{"rover-b", "(sample-soil rover-b rover-b-store w4)"});
  CHECK(troubles["late"][1] == Trouble{"rover-b", ""});
  // Rover A's move did not run (its answer was not one): an action without effect, handled.
  bool rover_a_failed = false;
  for (const json& f : summary["failure_list"])
    rover_a_failed = rover_a_failed || (f["agent"] == "rover-a" &&
                                        f["what"] == "no effect: (navigate rover-a w2 w1)");
  CHECK(rover_a_failed);
}

TEST_CASE("executors over MQTT: a robot that is not there stops the run before it starts",
          "[fleet][run]") {
  SKIP_WITHOUT_BROKER_OR_PAHO();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  Process a(executor(broker.url(), team, "rover-a", ""), dir / "a.err");
  Process b(executor(broker.url(), team, "rover-b", ""), dir / "b.err");
  const auto r =
      run_mars_within({"-q", "run", kDomain, kTeam, "--agents=rover-a,rover-b,lander-l",
                       "--executor-broker", broker.url(), "--team", team, "--wait-executors", "3"},
                      std::chrono::seconds(60));
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 35);
  CHECK_THAT(r.err, Catch::Contains("lander-l") && Catch::Contains("not there"));
  // A broker that is not there: exit 35 as well.
  const auto none = run_mars_within(
      {"-q", "run", kDomain, kTeam, "--agents=rover-a", "--executor-broker",
       "mqtt://127.0.0.1:" + std::to_string(TestBroker::free_port()), "--wait-executors", "2"},
      std::chrono::seconds(60));
  REQUIRE_FALSE(none.timed_out);
  CHECK(none.exit_code == 35);
}

}  // namespace mars::test
