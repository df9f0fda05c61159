// `mars plan` on temporal tasks end to end: the Mars temporal domain, the domains that need
// required concurrency (matchcellar, turnandopen, tms), the PlanSys2 domains. Every plan.json
// is read back (which checks the plan against its temporal task), the IPC file is VAL's
// temporal format with the makespan the summary gives, both are valid for the validator on
// the PDDL itself, and the plans do what only concurrency can (a fuse mended while its
// match burns).
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "parser/parser.h"
#include "planner/plan_file.h"
#include "planner/temporal/plan_check.h"
#include "planner/temporal/snap_actions.h"
#include "tests/support/test_support.h"
#include "validate/validator.h"

using namespace mars;
namespace fs = std::filesystem;

namespace {

struct IpcStep {
  double start;
  std::string action;
  double duration;
};

// The IPC temporal lines "0.000: (a b c) [5.000]"; fails on any other line but the last
// comment.
std::vector<IpcStep> read_ipc(const fs::path& path) {
  static const std::regex line_form(R"(^(\d+\.\d{3}): (\([^()]+\)) \[(\d+\.\d{3})\]$)");
  std::vector<IpcStep> steps;
  std::istringstream in(test::read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("; makespan = ", 0) == 0) continue;
    std::smatch m;
    INFO(line);
    REQUIRE(std::regex_match(line, m, line_form));
    steps.push_back({std::stod(m[1]), m[2], std::stod(m[3])});
  }
  return steps;
}

struct Planned {
  nlohmann::json summary;
  planner::PlanFile file;
  std::vector<IpcStep> ipc;
};

// A second of improvement unless `extra` says otherwise: tests check validity, not speed.
Planned plan(const fs::path& domain, const fs::path& problem, const test::TempDir& dir,
             std::vector<std::string> extra = {}) {
  const fs::path json = dir / "plan.json", ipc = dir / "plan.ipc";
  std::vector<std::string> args{"-q",          "plan",  domain.string(), problem.string(), "-o",
                                json.string(), "--ipc", ipc.string(),    "--time-limit",   "60"};
  if (std::find(extra.begin(), extra.end(), "--improve-time") == extra.end())
    extra.insert(extra.end(), {"--improve-time", "1"});
  args.insert(args.end(), extra.begin(), extra.end());
  const test::CommandOutput out = test::run_mars(args);
  INFO(out.err);
  REQUIRE(out.exit_code == 0);
  Planned p;
  p.summary = nlohmann::json::parse(out.out);
  CHECK(p.summary["temporal"] == true);
  p.file = planner::read_plan_file(json.string());  // checks the plan against its task
  REQUIRE(p.file.temporal());
  p.ipc = read_ipc(ipc);
  REQUIRE(p.ipc.size() == p.file.temporal_plan->steps.size());
  double makespan = 0;
  for (const IpcStep& s : p.ipc) makespan = std::max(makespan, s.start + s.duration);
  CHECK(makespan == Approx(p.summary["makespan"].get<double>()).margin(1e-6));
  CHECK(p.summary["length"] == p.ipc.size());
  CHECK(p.summary["validated"] == true);
  // And by the validator on the PDDL itself, as VAL checks plans.
  const pddl::ParsedTask task = pddl::load_task(domain.string(), problem.string());
  for (const fs::path& file : {ipc, json}) {
    const validate::ValidationReport report =
        validate::validate_plan_text(task.domain, task.problem, test::read_text(file),
                                     file.string(), p.file.temporal_plan->epsilon);
    INFO(report.to_text());
    CHECK(report.valid);
    CHECK(report.temporal);
    CHECK(report.makespan == Approx(makespan).margin(1e-6));
  }
  return p;
}

std::optional<fs::path> temporal_dir() {
  const auto dir = test::temporal_benchmarks_dir();
  if (!dir) WARN("temporal benchmarks absent (../shared/benchmarks-temporal): skipped");
  return dir;
}

// The actions whose name starts with `prefix`, by name.
std::map<std::string, IpcStep> steps_named(const std::vector<IpcStep>& steps,
                                           const std::string& prefix) {
  std::map<std::string, IpcStep> out;
  for (const IpcStep& s : steps)
    if (s.action.rfind(prefix, 0) == 0) out.emplace(s.action, s);
  return out;
}

}  // namespace

TEST_CASE("mars plan: the Mars temporal domain, the paper's plan with times", "[temporal]") {
  const test::TempDir dir;
  const fs::path source = test::source_dir();
  const Planned p = plan(source / "domains/mars-temporal/domain.pddl",
                         source / "problems/mars-temporal/paper.pddl", dir);
  REQUIRE(p.ipc.size() == 3);
  CHECK(p.ipc[0].action == "(navigate rover-a w2 w1)");
  CHECK(p.ipc[0].duration == Approx(5));
  CHECK(p.ipc[1].action == "(sample-rock rover-a rover-a-store w1)");
  CHECK(p.ipc[1].start == Approx(5.001));
  CHECK(p.ipc[2].action == "(communicate-rock-data rover-a lander-l w1 w1 w2)");
  CHECK(p.summary["makespan"] == Approx(16.002));
  // With the rover as an agent: the same plan, each step its agent's.
  const Planned team =
      plan(source / "domains/mars-temporal/domain.pddl",
           source / "problems/mars-temporal/paper.pddl", dir, {"--agents", "rover-a,lander-l"});
  REQUIRE(team.file.step_agents.size() == 3);
  CHECK(team.file.step_agents[0] == "rover-a");
  CHECK(team.summary["makespan"] == Approx(16.002));
  CHECK(team.summary["agents"] == nlohmann::json({"rover-a", "lander-l"}));
}

TEST_CASE("mars plan: --epsilon separates dependent happenings", "[temporal]") {
  const test::TempDir dir;
  const fs::path source = test::source_dir();
  const Planned p = plan(source / "domains/mars-temporal/domain.pddl",
                         source / "problems/mars-temporal/paper.pddl", dir, {"--epsilon", "0.01"});
  REQUIRE(p.ipc.size() == 3);
  CHECK(p.ipc[1].start == Approx(5.01));
  CHECK(p.summary["makespan"] == Approx(16.02));
  CHECK(p.file.temporal_plan->epsilon == Approx(0.01));
}

TEST_CASE("mars plan: required concurrency, matchcellar p01", "[temporal][benchmarks]") {
  const auto bench = temporal_dir();
  if (!bench) return;
  const test::TempDir dir;
  const Planned p = plan(*bench / "matchcellar/domain.pddl", *bench / "matchcellar/p01.pddl", dir);
  const auto lights = steps_named(p.ipc, "(light_match");
  const auto mends = steps_named(p.ipc, "(mend_fuse");
  CHECK(mends.size() == 6);
  for (const auto& [name, mend] : mends) {
    // "(mend_fuse fuse0 match0)": inside the burning of its match.
    const std::string match = name.substr(name.rfind(' ') + 1, name.size() - name.rfind(' ') - 2);
    const auto light = lights.find("(light_match " + match + ")");
    REQUIRE(light != lights.end());
    CHECK(mend.start > light->second.start);
    CHECK(mend.start + mend.duration <= light->second.start + light->second.duration + 1e-9);
  }
  // POPF's makespan here is 12.006: six mendings of 2 one after the other, one hand.
  CHECK(p.summary["makespan"].get<double>() <= 12.01);
}

TEST_CASE("mars plan: required concurrency, turnandopen p01 and tms p01",
          "[temporal][benchmarks]") {
  const auto bench = temporal_dir();
  if (!bench) return;
  const test::TempDir dir;
  {
    const Planned p =
        plan(*bench / "turnandopen/domain.pddl", *bench / "turnandopen/p01.pddl", dir);
    // A door opens only while its knob is turned: each open-door inside a turn-doorknob.
    const auto turns = steps_named(p.ipc, "(turn-doorknob");
    const auto opens = steps_named(p.ipc, "(open-door");
    REQUIRE(!opens.empty());
    for (const auto& [name, open] : opens) {
      bool inside = false;
      for (const auto& [turn_name, turn] : turns)
        inside = inside || (open.start > turn.start &&
                            open.start + open.duration <= turn.start + turn.duration + 1e-9);
      CHECK(inside);
    }
  }
  {
    const Planned p = plan(*bench / "tms/domain.pddl", *bench / "tms/p01.pddl", dir);
    // Pieces bake only while a kiln is fired.
    const auto fires = steps_named(p.ipc, "(fire-kiln");
    const auto bakes = steps_named(p.ipc, "(bake-ceramic");
    REQUIRE(!fires.empty());
    REQUIRE(!bakes.empty());
    CHECK(p.summary["makespan"].get<double>() <= 36.002);  // POPF's on this machine
  }
}

TEST_CASE("mars plan: the PlanSys2 domains", "[temporal][benchmarks]") {
  const auto bench = temporal_dir();
  if (!bench) return;
  const test::TempDir dir;
  for (const char* domain : {"plansys2-simple", "plansys2-factory"})
    for (const char* problem : {"p01.pddl", "p02.pddl"}) {
      INFO(domain << " " << problem);
      const Planned p = plan(*bench / domain / "domain.pddl", *bench / domain / problem, dir);
      CHECK(p.summary["makespan"].get<double>() > 0);
    }
  // Three robots, three cars: the robots work side by side (one robot alone needs 80).
  const Planned factory = plan(*bench / "plansys2-factory/domain.pddl",
                               *bench / "plansys2-factory/p02.pddl", dir, {"--improve-time", "5"});
  CHECK(factory.summary["makespan"].get<double>() < 60);
}
