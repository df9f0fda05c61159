// The team as separate processes: real runs of the built `mars` (simulate, and `mars agent`
// processes) against a mosquitto broker of the test's own. What must hold over the broker is
// what holds in process: the same messages in the same order (timings aside), the same
// outcome; and a helper that dies, a broker that restarts or a peer that sends garbage must
// not hang or derail the run. Skips when the mosquitto binary is not installed.
#include <fcntl.h>
#include <mosquitto.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include "net/mosquitto_api.h"
#include "tests/support/broker.h"
#include "tests/support/test_support.h"

namespace mars::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

#define SKIP_WITHOUT_BROKER()                                                \
  if (!TestBroker::binary()) {                                               \
    WARN("skipped: no mosquitto broker binary (apt-get install mosquitto)"); \
    return;                                                                  \
  }

const std::string kDomain = (source_dir() / "domains/mars/domain.pddl").string();
const std::string kTeam = (source_dir() / "problems/mars/team.pddl").string();
const std::string kTeamScenario = (source_dir() / "problems/mars/team-scenario.json").string();
const std::string kTeamAgents = "--agents=rover-a,rover-b,lander-l";

// A name is one party's in a team (a second one is refused, exit 37): every run
// gets a team name of its own.
std::string unique_team() {
  static int counter = 0;
  return "fleet-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + "-" +
         std::to_string(std::random_device{}() % 100000);
}

// The built mars as a child of the test, stdout and stderr to files, in a process group of
// its own: when the object dies the whole group is SIGKILLed and reaped, so neither it nor
// the agents it spawned (`simulate --spawn`) outlive a test that failed half-way.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      setpgid(0, 0);
      const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(o, STDOUT_FILENO);
      dup2(e, STDERR_FILENO);
      std::string binary = MARS_BINARY;
      std::vector<std::string> copy = args;
      std::vector<char*> argv{binary.data()};
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
    setpgid(pid_, pid_);  // also from here: the group exists before we might kill it
  }
  ~Child() {
    if (exit_code_) return;
    ::kill(-pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void kill(int signal) { ::kill(pid_, signal); }
  bool running() { return !wait_for(0ms); }

  // The exit code (128 + signal when killed) once it has ended, at most `timeout` from now.
  std::optional<int> wait_for(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!exit_code_) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        // What it started is its business, but must not survive it.
        ::kill(-pid_, SIGKILL);
        break;
      }
      if (Clock::now() >= deadline) break;
      std::this_thread::sleep_for(10ms);
    }
    return exit_code_;
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// The highest tick of Control's progress lines ("[mars] tick N: ...") in its stderr so far.
int last_tick_logged(const fs::path& err) {
  static const std::regex line(R"(\[mars\] tick (\d+):)");
  const std::string text = read_text(err);
  int last = -1;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it)
    last = std::max(last, std::stoi((*it)[1]));
  return last;
}

// Waits until the run has logged tick `tick` (true), or ended, or `timeout` passed (false).
bool wait_for_tick(Child& run, const fs::path& err, int tick, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (last_tick_logged(err) >= tick) return true;
    if (!run.running()) return false;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

std::vector<json> events_of(const fs::path& path) {
  std::vector<json> out;
  std::istringstream in(read_text(path));
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

struct Run {
  int exit_code = -1;
  json summary;
  std::string events;  // without timings
  std::string err;
};

// `mars simulate DOMAIN PROBLEM args...`, in process, or over `broker` with --spawn.
Run simulate(const std::string& problem, std::vector<std::string> args,
             const TestBroker* broker = nullptr) {
  TempDir dir;
  args.insert(args.begin(), {"simulate", kDomain, problem, "--events", (dir / "e.jsonl").string()});
  if (broker)
    args.insert(args.end(), {"--broker", broker->url(), "--team", unique_team(), "--spawn"});
  const CommandOutput out = run_mars(args);
  Run run{out.exit_code, json::parse(out.out, nullptr, false), "", out.err};
  INFO(out.err);
  REQUIRE(!run.summary.is_discarded());
  run.events = events_without_timings(dir / "e.jsonl");
  return run;
}

// The run over the broker and in process agree: exit code, status, how each failure was
// fixed, ticks, and every message in order.
void check_same_over_broker(const std::string& problem, const std::vector<std::string>& args,
                            int expected_exit) {
  TestBroker broker;
  const Run local = simulate(problem, args);
  const Run remote = simulate(problem, args, &broker);
  INFO("over the broker, stderr:\n" << remote.err);
  CHECK(local.exit_code == expected_exit);
  CHECK(remote.exit_code == local.exit_code);
  CHECK(remote.summary["transport"] == broker.url());
  CHECK(remote.summary["status"] == local.summary["status"]);
  CHECK(remote.summary["fixed_by"] == local.summary["fixed_by"]);
  CHECK(remote.summary["ticks"] == local.summary["ticks"]);
  CHECK(remote.summary["failures"] == local.summary["failures"]);
  CHECK(!local.events.empty());
  CHECK(remote.events == local.events);
}

TEST_CASE("fleet: the team scenario over the broker gives the in-process run's messages",
          "[fleet]") {
  SKIP_WITHOUT_BROKER();
  check_same_over_broker(kTeam, {kTeamAgents, "--scenario", kTeamScenario}, 0);
}

TEST_CASE("fleet: one monitor and three executors over the broker as in process", "[fleet]") {
  SKIP_WITHOUT_BROKER();
  check_same_over_broker(
      kTeam, {kTeamAgents, "--composition", "one-monitor", "--scenario", kTeamScenario}, 0);
}

TEST_CASE("fleet: a seeded random run over the broker as in process", "[fleet]") {
  SKIP_WITHOUT_BROKER();
  check_same_over_broker(
      (source_dir() / "problems/mars/p03.pddl").string(),
      {"--agent-type", "rover", "--seed", "5", "--no-effect", "0.2", "--event-rate", "0.1"}, 0);
}

// In the team scenario the lander moves out of sight at tick 9; at tick 10 rover-b cannot
// send its soil data and asks rover-a (who cannot help) and then lander-l (who can: move
// back). Killed at tick 6, lander-l leaves a `down` presence at once (its socket closes,
// the broker publishes its will), four paced ticks before anyone would ask it: rover-b asks
// rover-a only, then replans without lander-l, and without the lander nobody can bring it
// back into sight: no plan, exit 12. The ticks are 0.5 s, so the kill has 2 s to land
// before tick 10, far more than the broker needs to tell everyone.
TEST_CASE("fleet: a helper killed mid-run leads to replanning without it, not a hang", "[fleet]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  std::map<std::string, std::unique_ptr<Child>> agents;
  for (const std::string name : {"rover-a", "rover-b", "lander-l"})
    agents[name] = std::make_unique<Child>(
        std::vector<std::string>{"agent", "--broker", broker.url(), "--team", team, "--name", name,
                                 kTeamAgents, kDomain, kTeam},
        dir / (name + ".out"), dir / (name + ".err"));

  const auto start = Clock::now();
  Child run({"simulate", kDomain, kTeam, kTeamAgents, "--scenario", kTeamScenario, "--broker",
             broker.url(), "--team", team, "--tick-seconds", "0.5", "--events",
             (dir / "e.jsonl").string()},
            dir / "out", dir / "err");
  REQUIRE(wait_for_tick(run, dir / "err", 1, 30s));
  agents["lander-l"]->kill(SIGKILL);
  const int killed_at = last_tick_logged(dir / "err");
  INFO("lander-l killed at tick " << killed_at);
  REQUIRE(killed_at < 2);  // else the test says nothing: the lander's help comes at tick 2

  const std::optional<int> exit_code = run.wait_for(30s);
  INFO("simulate's stderr:\n" << read_text(dir / "err"));
  REQUIRE(exit_code);
  CHECK(Clock::now() - start < 30s);
  CHECK(*exit_code == 12);
  // The others are told the run is over and stop by themselves.
  for (const std::string name : {"rover-a", "rover-b"}) {
    INFO(name << "'s stderr:\n" << read_text(dir / (name + ".err")));
    CHECK(agents[name]->wait_for(5s) == std::optional<int>(0));
  }

  const json summary = json::parse(read_text(dir / "out"));
  CHECK(summary["status"] == "failed");
  CHECK(summary["fixed_by"]["not-fixed"] == 1);
  // The team plans again without the lander when it is found gone (the lander is still at
  // w5: the rovers need not move it); when the storm then moves it, nobody is left to.
  CHECK(summary["fixed_by"]["replan"] == 1);
  CHECK(summary.value("reason", "").find("without lander-l") != std::string::npos);
  CHECK(summary["lost"] == json::array({"lander-l"}));

  bool lost_told = false, replan_asked = false;
  for (const json& m : events_of(dir / "e.jsonl")) {
    const int tick = m["tick"];
    if (tick < killed_at) continue;
    INFO(m.dump());
    CHECK_FALSE((m["kind"] == "help-request" && m["to"] == "lander-l"));
    CHECK(m["from"] != "lander-l");
    // Control finds the lander gone and asks the first agent there to plan without it.
    if (m["kind"] == "replan-request" && m["from"] == "control" && m["to"] == "rover-a" &&
        m["body"]["without"] == json::array({"lander-l"}))
      lost_told = true;
    if (m["kind"] == "replan-request" && m["from"] == "rover-a" && m["to"] == "rover-a")
      replan_asked = true;
  }
  CHECK(lost_told);
  CHECK(replan_asked);
}

TEST_CASE("fleet: the acting agent killed mid-run: the others plan without it and go on",
          "[fleet]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  std::map<std::string, std::unique_ptr<Child>> agents;
  for (const std::string name : {"rover-a", "rover-b", "lander-l"})
    agents[name] = std::make_unique<Child>(
        std::vector<std::string>{"agent", "--broker", broker.url(), "--team", team, "--name", name,
                                 kTeamAgents, kDomain, kTeam},
        dir / (name + ".out"), dir / (name + ".err"));
  // No failures: rover B samples the soil at tick 0 and sends it at tick 1.
  const auto start = Clock::now();
  Child run(
      {"simulate", kDomain, kTeam, kTeamAgents, "--broker", broker.url(), "--team", team,
       "--tick-seconds", "0.5", "--reply-timeout", "20", "--events", (dir / "e.jsonl").string()},
      dir / "out", dir / "err");
  REQUIRE(wait_for_tick(run, dir / "err", 0, 30s));
  agents["rover-b"]->kill(SIGKILL);
  const int killed_at = last_tick_logged(dir / "err");
  INFO("rover-b killed at tick " << killed_at);
  REQUIRE(killed_at < 1);  // before it sent the soil data

  const std::optional<int> exit_code = run.wait_for(40s);
  INFO("simulate's stderr:\n" << read_text(dir / "err"));
  REQUIRE(exit_code);
  CHECK(Clock::now() - start < 40s);  // within the reply timeout, not after it
  CHECK(*exit_code == 0);
  const json summary = json::parse(read_text(dir / "out"));
  CHECK(summary["status"] == "goal-reached");
  CHECK(summary["lost"] == json::array({"rover-b"}));
  CHECK(summary["fixed_by"]["replan"] == 1);
  // The new plan is the others': rover A fetches and sends the soil too.
  bool new_plan_without = false;
  for (const json& m : events_of(dir / "e.jsonl")) {
    if (m["tick"] < killed_at) continue;
    INFO(m.dump());
    CHECK(m["from"] != "rover-b");
    if (m["kind"] == "new-plan" && m["body"]["without"] == json::array({"rover-b"})) {
      new_plan_without = true;
      for (const json& a : m["body"]["plan"])
        CHECK(a.get<std::string>().find("rover-b") == std::string::npos);
    }
  }
  CHECK(new_plan_without);
  for (const std::string name : {"rover-a", "lander-l"})
    CHECK(agents[name]->wait_for(5s) == std::optional<int>(0));
}

TEST_CASE("fleet: a broker restarted during a run is survived", "[fleet]") {
  SKIP_WITHOUT_BROKER();
  const Run local = simulate(kTeam, {kTeamAgents, "--scenario", kTeamScenario});
  REQUIRE(local.exit_code == 0);

  TestBroker broker;
  TempDir dir;
  Child run({"simulate", kDomain, kTeam, kTeamAgents, "--scenario", kTeamScenario, "--broker",
             broker.url(), "--team", unique_team(), "--spawn", "--tick-seconds", "0.3", "--events",
             (dir / "e.jsonl").string()},
            dir / "out", dir / "err");
  // Tick 5 is mid-run (14 ticks): messages are in flight both ways around the restart.
  REQUIRE(wait_for_tick(run, dir / "err", 5, 30s));
  broker.restart();  // persistent: sessions and queued messages kept
  const int restarted_at = last_tick_logged(dir / "err");
  INFO("broker restarted at tick " << restarted_at);
  const std::optional<int> exit_code = run.wait_for(30s);
  const std::string err = read_text(dir / "err");
  INFO("stderr:\n" << err << "\nbroker log:\n" << broker.log());
  REQUIRE(exit_code);
  CHECK(restarted_at < 14);  // the restart was during the run, not after it
  CHECK(err.find("lost the MQTT broker") != std::string::npos);  // it was noticed
  CHECK(*exit_code == 0);
  CHECK(json::parse(read_text(dir / "out"))["fixed_by"] == local.summary["fixed_by"]);
  CHECK(events_without_timings(dir / "e.jsonl") == local.events);
}

// A loaded machine at a broker restart: Control reconnects at once, the agents a while
// later (starved of CPU; here stopped over the restart and 1.5 s after it). The broker
// handed Control the agents' last wills it had queued for it on its way out; an agent that
// reconnects within Liveness::kRejoinGrace of Control is not gone (before, Control took
// the one whose answer it awaited for gone a second after its reconnection: exit 12).
TEST_CASE("fleet: agents slow to reconnect after a broker restart are not taken for gone",
          "[fleet]") {
  SKIP_WITHOUT_BROKER();
  const Run local = simulate(kTeam, {kTeamAgents, "--scenario", kTeamScenario});
  REQUIRE(local.exit_code == 0);

  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  std::map<std::string, std::unique_ptr<Child>> agents;
  for (const std::string name : {"rover-a", "rover-b", "lander-l"})
    agents[name] = std::make_unique<Child>(
        std::vector<std::string>{"agent", "--broker", broker.url(), "--team", team, "--name", name,
                                 kTeamAgents, kDomain, kTeam},
        dir / (name + ".out"), dir / (name + ".err"));
  Child run({"simulate", kDomain, kTeam, kTeamAgents, "--scenario", kTeamScenario, "--broker",
             broker.url(), "--team", team, "--tick-seconds", "0.3", "--events",
             (dir / "e.jsonl").string()},
            dir / "out", dir / "err");
  REQUIRE(wait_for_tick(run, dir / "err", 5, 60s));
  for (auto& [name, agent] : agents) agent->kill(SIGSTOP);
  broker.restart();
  const int restarted_at = last_tick_logged(dir / "err");
  std::this_thread::sleep_for(1500ms);
  for (auto& [name, agent] : agents) agent->kill(SIGCONT);
  INFO("broker restarted at tick " << restarted_at);
  const std::optional<int> exit_code = run.wait_for(60s);
  const std::string err = read_text(dir / "err");
  INFO("stderr:\n" << err << "\nbroker log:\n" << broker.log());
  REQUIRE(exit_code);
  CHECK(restarted_at < 14);  // during the run
  CHECK(err.find("is gone at tick") == std::string::npos);
  CHECK(*exit_code == 0);
  CHECK(json::parse(read_text(dir / "out"))["fixed_by"] == local.summary["fixed_by"]);
  CHECK(events_without_timings(dir / "e.jsonl") == local.events);
}

// A plain libmosquitto client on the team's topics, as a buggy peer or another program.
class RawClient {
 public:
  explicit RawClient(const TestBroker& broker) {
    m_ = mq_.mosquitto_new(nullptr, true, this);
    REQUIRE(m_);
    mq_.mosquitto_message_callback_set(
        m_, [](mosquitto*, void* self, const mosquitto_message* msg) {
          static_cast<RawClient*>(self)->received_.emplace_back(
              msg->topic, std::string(static_cast<const char*>(msg->payload),
                                      static_cast<std::size_t>(msg->payloadlen)));
        });
    mq_.mosquitto_publish_callback_set(
        m_, [](mosquitto*, void* self, int) { ++static_cast<RawClient*>(self)->published_; });
    REQUIRE(mq_.mosquitto_connect(m_, "127.0.0.1", broker.port(), 5) == MOSQ_ERR_SUCCESS);
  }
  ~RawClient() {
    mq_.mosquitto_disconnect(m_);
    mq_.mosquitto_loop(m_, 0, 1);
    mq_.mosquitto_destroy(m_);
  }
  void subscribe(const std::string& topic) {
    REQUIRE(mq_.mosquitto_subscribe(m_, nullptr, topic.c_str(), 1) == MOSQ_ERR_SUCCESS);
  }
  // QoS 1, and waits until the broker has it.
  void publish(const std::string& topic, const std::string& payload) {
    const int before = published_;
    REQUIRE(mq_.mosquitto_publish(m_, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                                  payload.data(), 1, false) == MOSQ_ERR_SUCCESS);
    const auto deadline = Clock::now() + 3s;
    while (published_ == before && Clock::now() < deadline) mq_.mosquitto_loop(m_, 50, 1);
    REQUIRE(published_ > before);
  }
  // Runs the client until `condition(received)` holds or `timeout` passes.
  template <class Condition>
  bool loop_until(Condition condition, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!condition(received_)) {
      if (Clock::now() >= deadline) return false;
      mq_.mosquitto_loop(m_, 50, 1);
    }
    return true;
  }

 private:
  const net::MosquittoApi& mq_ = net::mosquitto_api();
  mosquitto* m_ = nullptr;
  std::vector<std::pair<std::string, std::string>> received_;  // topic, payload
  int published_ = 0;
};

TEST_CASE("fleet: malformed and duplicate messages are ignored, the run goes on", "[fleet]") {
  SKIP_WITHOUT_BROKER();
  const Run local = simulate(kTeam, {kTeamAgents, "--scenario", kTeamScenario});
  REQUIRE(local.exit_code == 0);

  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  // On rover-b's topics (this broker takes anyone: no ACL keeps the peer off them).
  const std::string to_all = "mars/" + team + "/from/rover-b/to/all",
                    to_rover_a = "mars/" + team + "/from/rover-b/to/rover-a";
  RawClient peer(broker);
  peer.subscribe("mars/" + team + "/from/control/to/all");
  Child run({"simulate", kDomain, kTeam, kTeamAgents, "--scenario", kTeamScenario, "--broker",
             broker.url(), "--team", team, "--spawn", "--tick-seconds", "0.3", "--events",
             (dir / "e.jsonl").string()},
            dir / "out", dir / "err");

  // Control's tick 3 to all: a real message, mid-run, to send a second copy of.
  std::string tick3;
  REQUIRE(peer.loop_until(
      [&](const auto& received) {
        for (const auto& [topic, payload] : received) {
          const json m = json::parse(payload, nullptr, false);
          if (!m.is_discarded() && m.value("kind", "") == "tick" && m.value("tick", -1) == 3)
            tick3 = payload;
        }
        return !tick3.empty();
      },
      30s));
  const std::string unknown_kind =
      R"({"tick":3,"kind":"gossip","from":"rover-b","to":"rover-a","id":"rover-b#9999","body":{},)"
      R"("session":"0123456789abcdef"})";
  const std::string unknown_kind_to_all =
      R"({"tick":3,"kind":"gossip","from":"rover-b","to":"all","id":"rover-b#9998","body":{},)"
      R"("session":"0123456789abcdef"})";
  peer.publish(to_rover_a, "not json {");
  peer.publish(to_all, "\x01\x02 garbage");
  peer.publish(to_rover_a, unknown_kind);
  peer.publish(to_all, unknown_kind_to_all);
  peer.publish("mars/" + team + "/from/control/to/all", tick3);  // a second copy

  const std::optional<int> exit_code = run.wait_for(30s);
  const std::string err = read_text(dir / "err");
  INFO("stderr:\n" << err);
  REQUIRE(exit_code);
  CHECK(*exit_code == 0);
  CHECK(events_without_timings(dir / "e.jsonl") == local.events);
  // The addressee and Control (who reads every topic) each said what they ignored.
  for (const std::string who : {"rover-a", "control"})
    CHECK(err.find("mars: " + who + ": ignored a malformed message on " + to_rover_a) !=
          std::string::npos);
  for (const std::string who : {"rover-a", "rover-b", "lander-l", "control"})
    CHECK(err.find("mars: " + who + ": ignored a malformed message on " + to_all) !=
          std::string::npos);
  CHECK(err.find("unknown message kind 'gossip'") != std::string::npos);
  const std::string id = json::parse(tick3)["id"];
  CHECK(err.find("mars: rover-a: dropped a second copy of " + id) != std::string::npos);
}

}  // namespace
}  // namespace mars::test

namespace mars::test {
namespace {

// Waits until `path` (a child's stderr) holds `text`.
bool wait_for_text(const fs::path& path, const std::string& text,
                   std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (fs::exists(path) && read_text(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

TEST_CASE("fleet: a second `mars agent` of a name that is alive is refused before it joins",
          "[fleet]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  const std::vector<std::string> args = {"agent",  "--broker", broker.url(), "--team", team,
                                         "--name", "rover-a",  kTeamAgents,  kDomain,  kTeam};
  Child first(args, dir / "1.out", dir / "1.err");
  REQUIRE(wait_for_text(dir / "1.err", "(session ", 10s));
  Child second(args, dir / "2.out", dir / "2.err");
  const std::optional<int> refused = second.wait_for(15s);
  const std::string said = read_text(dir / "2.err");
  INFO(said);
  REQUIRE(refused);
  CHECK(*refused == 37);
  CHECK_THAT(said, Catch::Contains("the name 'rover-a' is taken in team '" + team + "'"));
  CHECK(first.running());  // the first never noticed
  first.kill(SIGTERM);
  CHECK(first.wait_for(5s) == std::optional<int>(0));
}

// rover-b has steps in the rest of the team's plan when it is killed at tick 4; started
// again at once, it is a new life with no plan. Control finds it gone (the others plan
// without it) and then back, or (when the new life is up before its next turn) restarted:
// either way the team plans again from the world as it is, with it, and the new rover-b
// takes its part.
TEST_CASE("fleet: an agent killed and started again mid-run rejoins, and the goal is reached",
          "[fleet]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  TempDir dir;
  const std::string team = unique_team();
  auto agent = [&](const std::string& name, const std::string& life) {
    return std::make_unique<Child>(
        std::vector<std::string>{"agent", "--broker", broker.url(), "--team", team, "--name", name,
                                 kTeamAgents, kDomain, kTeam},
        dir / (name + life + ".out"), dir / (name + life + ".err"));
  };
  std::map<std::string, std::unique_ptr<Child>> agents;
  for (const std::string name : {"rover-a", "rover-b", "lander-l"}) agents[name] = agent(name, "");
  Child run({"simulate", kDomain, kTeam, kTeamAgents, "--scenario", kTeamScenario, "--broker",
             broker.url(), "--team", team, "--tick-seconds", "0.5", "--events",
             (dir / "e.jsonl").string()},
            dir / "out", dir / "err");
  REQUIRE(wait_for_tick(run, dir / "err", 4, 30s));
  agents["rover-b"]->kill(SIGKILL);
  agents["rover-b"]->wait_for(5s);
  auto again = agent("rover-b", "-2");
  const std::optional<int> exit_code = run.wait_for(60s);
  const std::string err = read_text(dir / "err");
  INFO("simulate's stderr:\n"
       << err << "\nrover-b's second life:\n"
       << read_text(dir / "rover-b-2.err"));
  REQUIRE(exit_code);
  CHECK(*exit_code == 0);
  const json summary = json::parse(read_text(dir / "out"));
  CHECK(summary["status"] == "goal-reached");
  bool team_replan = false, rejoined = false;
  for (const json& m : events_of(dir / "e.jsonl")) {
    if (m["kind"] == "replan-request" && m["from"] == "control" &&
        m["body"]["reason"] == "rejoin") {
      const std::string what = m["body"]["what"];
      CHECK((what == "rover-b is back" || what == "rover-b restarted"));
      CHECK(m["body"].value("without", json::array()).empty());
      team_replan = true;
    }
    // Its new life counts from #1 again, and its messages are taken.
    if (team_replan && m["from"] == "rover-b" && m["kind"] == "act") rejoined = true;
  }
  CHECK(team_replan);
  CHECK(rejoined);
  CHECK(summary["rejoined"] == json::array({"rover-b"}));
  CHECK_FALSE(summary.contains("lost"));                 // it is back: nobody is gone at the end
  CHECK(again->wait_for(10s) == std::optional<int>(0));  // told the run is over
}

}  // namespace
}  // namespace mars::test

namespace mars::test {
namespace {

// The whole team over TLS, each party with its own password (`{name}` in the file name),
// on a broker whose ACL binds every user to its own topics: the run is the in-process one.
TEST_CASE("fleet: the team over mqtts with a password each and the ACL, as in process", "[fleet]") {
  SKIP_WITHOUT_BROKER();
  if (!TestBroker::can_secure()) {
    WARN("skipped: needs openssl and mosquitto_passwd");
    return;
  }
  const Run local = simulate(kTeam, {kTeamAgents, "--scenario", kTeamScenario});
  REQUIRE(local.exit_code == 0);
  TestBroker broker(BrokerSecurity{"t", {"control", "rover-a", "rover-b", "lander-l"}, false});
  TempDir dir;
  const std::string pattern =
      (broker.password_file("control").parent_path() / "{name}.pw").string();
  const CommandOutput out =
      run_mars({"simulate", kDomain, kTeam, kTeamAgents, "--scenario", kTeamScenario, "--events",
                (dir / "e.jsonl").string(), "--broker", broker.url(), "--team", "t", "--spawn",
                "--broker-ca", broker.ca_file().string(), "--broker-password-file", pattern});
  INFO(out.err);
  REQUIRE(out.exit_code == 0);
  CHECK(events_without_timings(dir / "e.jsonl") == local.events);
  const json summary = json::parse(out.out);
  CHECK(summary["broker_messages"]["forged"] == 0);
  CHECK(summary["broker_messages"]["gaps"] == 0);
  // Without its password file Control is refused: exit 37, not 35.
  const CommandOutput refused =
      run_mars({"simulate", kDomain, kTeam, kTeamAgents, "--broker", broker.url(), "--team", "t",
                "--broker-ca", broker.ca_file().string()});
  CHECK(refused.exit_code == 37);
  CHECK_THAT(refused.err, Catch::Contains("refused control"));
}

}  // namespace
}  // namespace mars::test
