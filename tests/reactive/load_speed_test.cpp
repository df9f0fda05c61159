// Loading ts.json must not be the slow part of a repair: a T' of some 10^4 states on a
// synthetic task loads in well under the time of one online search.
#include <catch2/catch.hpp>

#include "core/limits.h"
#include "reactive/ts_file.h"
#include "reactive/transition_system.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

// k switches that can be turned on and off; the goal wants all of them on.
sas::Task switches(int k) {
  sas::Task task;
  for (int v = 0; v < k; ++v) {
    const std::string atom = "on(s" + std::to_string(v) + ")";
    task.variables.push_back({"var" + std::to_string(v), -1, {"Atom " + atom, "NegatedAtom " + atom}});
    task.initial_state.push_back(1);
    task.goal.push_back({v, 0});
    task.operators.push_back({"switch-on s" + std::to_string(v), {{v, 1}}, {{{}, v, 0}}, 1, {}, {}});
    task.operators.push_back({"switch-off s" + std::to_string(v), {{v, 0}}, {{{}, v, 1}}, 1, {}, {}});
  }
  sas::validate(task);
  return task;
}

}  // namespace

TEST_CASE("a ts.json of 10^4 states loads fast", "[reactive][ts-json]") {
  const sas::Task task = switches(80);
  planner::Plan plan;
  for (int v = 0; v < 80; ++v) plan.operators.push_back(2 * v);
  plan.cost = 80;
  ExtendOptions options;
  options.seed_budget = 2000;
  options.max_states = 30000;
  options.prune_unrecoverable = false;  // a big file is the point here
  const TransitionSystem ts = extend(task, plan, options);
  REQUIRE(ts.num_states() >= 10000);
  test::TempDir dir;
  const std::string path = (dir / "ts.json").string();
  write_ts_file(path, ts);
  const std::string text = test::read_text(path);
  // Best of two, as the machine may be busy.
  double seconds = 1e9, dom_seconds = 1e9;
  TransitionSystem back, dom;
  for (int round = 0; round < 2; ++round) {
    Timer timer;
    back = read_ts_file(path);
    seconds = std::min(seconds, timer.seconds());
    Timer dom_timer;
    dom = ts_from_json(nlohmann::json::parse(text), path);
    dom_seconds = std::min(dom_seconds, dom_timer.seconds());
  }
  WARN("the same through a JSON DOM: " << dom_seconds * 1e3 << " ms");
  CHECK(dom.states.flat() == back.states.flat());
  CHECK(dom.cost_to_go == back.cost_to_go);
  CHECK(dom.transitions.size() == back.transitions.size());
  WARN("ts.json: " << ts.num_states() << " states, " << ts.transitions.size() << " transitions, "
                   << text.size() / 1024 << " KiB, loaded in " << seconds * 1e3 << " ms");
  CHECK(back.num_states() == ts.num_states());
  CHECK(seconds * 2 < dom_seconds);  // the lean reader is what keeps loading cheap
  CHECK(seconds < 1.0);
}
