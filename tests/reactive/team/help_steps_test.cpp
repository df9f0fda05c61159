// The steps of asking for help (reactive/team/help_steps.h) on the team problem
// (problems/mars/team.pddl: rovers A and B and the lander): who is asked for which fluents,
// how their answers combine, where the help starts, and where the helpers' paths go into
// the team's plan; each plan that comes out runs on the task and reaches the goal.
#include "reactive/team/help_steps.h"

#include <algorithm>
#include <catch2/catch.hpp>

#include "planner/plan.h"
#include "reactive/agents/team.h"
#include "reactive/team/team_json.h"
#include "sas/task.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

const std::vector<std::string> kTeam = {"rover-a", "rover-b", "lander-l"};

struct TeamTask {
  test::Planned planned;
  Team team;
  std::vector<char> nothing_disabled;

  TeamTask() {
    auto p = test::plan_pddl(test::source_dir() / "domains/mars/domain.pddl",
                             test::source_dir() / "problems/mars/team.pddl");
    REQUIRE(p);
    planned = std::move(*p);
    team = make_team(planned.task, resolve_agents({kTeam, {}}, planned.pddl, planned.task));
    nothing_disabled.assign(planned.task.num_operators(), 0);
  }
  const sas::Task& task() const { return planned.task; }
  sas::Fact fact(const std::string& atom) const {
    for (int v = 0; v < task().num_variables(); ++v)
      for (int d = 0; d < static_cast<int>(task().variables[v].values.size()); ++d)
        if (fact_atom(task(), {v, d}) == atom) return {v, d};
    FAIL("no value " << atom);
    return {};
  }
  int op(const std::string& action) const {
    for (int o = 0; o < task().num_operators(); ++o)
      if (planner::pddl_action(task().operators[o].name) == action) return o;
    FAIL("no operator " << action);
    return -1;
  }
  std::vector<int> state_with(const std::vector<std::string>& atoms) const {
    std::vector<int> s = task().initial_state;
    for (const std::string& a : atoms) {
      const sas::Fact f = fact(a);
      s[f.var] = f.value;
    }
    return s;
  }
  std::vector<PlanStep> rest() const {
    std::vector<PlanStep> out;
    for (int i = 0; i < static_cast<int>(planned.plan.operators.size()); ++i)
      out.push_back({i, planned.plan.operators[i]});
    return out;
  }
  // Whether `actions` run from `state` and reach the goal.
  bool reaches_goal(std::vector<int> state, const std::vector<std::string>& actions) const {
    for (const std::string& a : actions) {
      const int o = op(a);
      if (!planner::is_applicable(task(), state, o)) return false;
      state = planner::successor(task(), state, o);
    }
    return planner::satisfies_goal(task(), state);
  }
  std::string step_action(int k) const {
    return planner::pddl_action(task().operators[planned.plan.operators[k]].name);
  }
};

HelpAnswerBody answer(HelpVerdict verdict, std::vector<std::string> path, long long total,
                      bool rejoins, std::string reason = {}, std::vector<std::string> back = {}) {
  HelpAnswerBody a;
  a.answer = verdict;
  a.reason = std::move(reason);
  if (verdict == HelpVerdict::CanHelp) {
    HelpAnswerBody::Offer offer;
    offer.path = std::move(path);
    offer.total_cost = total;
    offer.rejoins = rejoins;
    offer.back = std::move(back);
    a.offer = std::move(offer);
  }
  return a;
}

}  // namespace

TEST_CASE("help steps: who is asked for which fluents", "[reactive][team][help]") {
  const TeamTask t;
  const std::vector<char> everyone = {1, 1, 1};
  // The lander moved to w6: only the lander moves landers.
  const std::vector<int> moved = t.state_with({"(at-lander lander-l w6)"});
  HelpRequests asked = choose_requests(t.task(), t.team, "rover-a", everyone, moved,
                                       {t.fact("(at-lander lander-l w5)")});
  CHECK(asked.nobody.empty());
  CHECK(asked.whole);
  REQUIRE(asked.requests.size() == 1);
  CHECK(asked.requests[0].helper == "lander-l");
  CHECK(asked.requests[0].fluents == std::vector<std::string>{"(at-lander lander-l w5)"});

  // Two fluents no one agent gives both of: each to the one that can, in the team's order.
  asked =
      choose_requests(t.task(), t.team, "rover-a", everyone, t.task().initial_state,
                      {t.fact("(communicated-rock-data w1)"), t.fact("(at-lander lander-l w6)")});
  CHECK_FALSE(asked.whole);
  REQUIRE(asked.requests.size() == 2);
  CHECK(asked.requests[0].helper == "rover-b");
  CHECK(asked.requests[0].fluents == std::vector<std::string>{"(communicated-rock-data w1)"});
  CHECK(asked.requests[1].helper == "lander-l");
  // Nobody else reaches the lander's part; the rock's part only rover B's actions reach.
  CHECK(asked.requests[0].alternatives.empty());
  CHECK(asked.requests[1].alternatives.empty());

  // The lander is gone: nobody is asked, and the answer says why.
  asked = choose_requests(t.task(), t.team, "rover-a", {1, 1, 0}, moved,
                          {t.fact("(at-lander lander-l w5)")});
  CHECK(asked.requests.empty());
  CHECK(asked.nobody ==
        "nobody can help: no other agent's actions reach (at-lander lander-l w5) (relaxed)");
  // The asker never asks itself, even when its own actions would do.
  asked = choose_requests(t.task(), t.team, "rover-a", everyone, t.task().initial_state,
                          {t.fact("(at rover-a w1)")});
  CHECK_FALSE(asked.nobody.empty());
}

TEST_CASE("help steps: the answers combine into the helpers' paths", "[reactive][team][help]") {
  HelpRequests whole;
  whole.whole = true;
  whole.requests = {{"rover-b", {"(communicated-rock-data w1)"}, {}},
                    {"lander-l", {"(communicated-rock-data w1)"}, {}}};
  std::string why_not;
  // The cheapest of those that get back onto the plan, whatever the order of asking.
  auto paths =
      combine_answers(whole,
                      {answer(HelpVerdict::CanHelp, {"(navigate rover-b w4 w3)"}, 9, true),
                       answer(HelpVerdict::CanHelp, {"(relocate lander-l w5 w6)"}, 4, false)},
                      why_not);
  REQUIRE(paths);
  CHECK(paths->helpers == std::vector<std::string>{"rover-b"});
  CHECK(paths->actions == std::vector<std::string>{"(navigate rover-b w4 w3)"});
  paths = combine_answers(whole,
                          {answer(HelpVerdict::Cannot, {}, -1, false, "no path"),
                           answer(HelpVerdict::WillNot, {}, -1, false, "its goals")},
                          why_not);
  CHECK_FALSE(paths);
  CHECK(why_not == "no agent could help: no path");

  HelpRequests split;
  split.requests = {{"rover-b", {"(communicated-rock-data w1)"}, {}},
                    {"lander-l", {"(at-lander lander-l w5)"}, {}}};
  paths = combine_answers(split,
                          {answer(HelpVerdict::CanHelp, {"(a)", "(b)"}, 5, true),
                           answer(HelpVerdict::CanHelp, {"(c)"}, 2, true)},
                          why_not);
  REQUIRE(paths);
  CHECK(paths->actions == std::vector<std::string>{"(a)", "(b)", "(c)"});
  CHECK(paths->helpers == std::vector<std::string>{"rover-b", "lander-l"});
  CHECK(paths->with_back == paths->actions);  // neither gave a way back
  // A helper's way back onto its own part of the plan follows its path in with_back.
  paths = combine_answers(split,
                          {answer(HelpVerdict::CanHelp, {"(a)"}, 5, true, {}, {"(a-back)"}),
                           answer(HelpVerdict::CanHelp, {"(c)"}, 2, false, {}, {"(ignored)"})},
                          why_not);
  REQUIRE(paths);
  CHECK(paths->actions == std::vector<std::string>{"(a)", "(c)"});
  CHECK(paths->with_back == std::vector<std::string>{"(a)", "(a-back)", "(c)"});
  // Every part must be given.
  paths = combine_answers(split,
                          {answer(HelpVerdict::CanHelp, {"(a)"}, 5, true),
                           answer(HelpVerdict::Cannot, {}, -1, false, "no answer within 10 ms")},
                          why_not);
  CHECK_FALSE(paths);
  CHECK(why_not == "lander-l cannot help: no answer within 10 ms");
}

TEST_CASE("help steps: help for what the remaining steps were to give starts after them",
          "[reactive][team][help]") {
  const TeamTask t;
  // The storm blocked rover A's road to the rock: its steps drop out, rover B's run.
  const std::vector<int> blocked = [&] {
    std::vector<int> s = t.task().initial_state;
    const sas::Fact road = t.fact("(path w2 w1)");
    for (int d = 0; d < static_cast<int>(t.task().variables[road.var].values.size()); ++d)
      if (d != road.value) s[road.var] = d;
    return s;
  }();
  const HelpStart start = help_after_rest(t.task(), t.nothing_disabled, blocked, t.rest());
  REQUIRE_FALSE(start.dropped.empty());
  for (const SkippedStep& s : start.dropped) {
    CHECK_THAT(s.action, Catch::Contains("rover-a"));
    CHECK(s.why == "it cannot run, and the help takes its part");
    CHECK(t.step_action(s.step) == s.action);
  }
  CHECK(start.before_help.size() + start.dropped.size() == t.rest().size());
  for (const std::string& a : start.before_help) CHECK_THAT(a, !Catch::Contains("rover-a"));
  // The state after them: the soil is sent, the rock is not.
  CHECK(start.state[t.fact("(communicated-soil-data w4)").var] ==
        t.fact("(communicated-soil-data w4)").value);
  CHECK(start.state[t.fact("(communicated-rock-data w1)").var] !=
        t.fact("(communicated-rock-data w1)").value);
}

TEST_CASE("help steps: the helpers' paths go in at the earliest place that reaches the goal",
          "[reactive][team][help]") {
  const TeamTask t;
  const std::vector<int> now = t.task().initial_state;
  const auto rest = t.rest();
  // Sending the soil data needs the sample first: the path goes in right after it, and the
  // plan's own sending runs as well (it deletes nothing).
  const auto sample = std::find_if(rest.begin(), rest.end(), [&](const PlanStep& s) {
    return t.step_action(s.step).rfind("(sample-soil rover-b", 0) == 0;
  });
  REQUIRE(sample != rest.end());
  const std::string send = "(communicate-soil-data rover-b lander-l w4 w4 w5)";
  auto spliced = splice_paths(t.task(), t.nothing_disabled, now, rest, {t.op(send)});
  REQUIRE(spliced);
  std::vector<std::string> expected;
  for (auto it = rest.begin(); it <= sample; ++it) expected.push_back(t.step_action(it->step));
  expected.push_back(send);
  for (auto it = sample + 1; it != rest.end(); ++it) expected.push_back(t.step_action(it->step));
  CHECK(spliced->actions == expected);
  CHECK(spliced->skipped.empty());
  CHECK(t.reaches_goal(now, spliced->actions));

  // A path that does a step's work first: that step can no longer run and drops out.
  const std::string take = t.step_action(sample->step);
  spliced = splice_paths(t.task(), t.nothing_disabled, now, rest, {t.op(take)});
  REQUIRE(spliced);
  REQUIRE(spliced->skipped.size() == 1);
  CHECK(spliced->skipped[0].step == sample->step);
  CHECK(spliced->skipped[0].why == "it cannot run after the help, which made it needless");
  CHECK(spliced->actions.front() == take);
  CHECK(t.reaches_goal(now, spliced->actions));

  // A path that can run nowhere in the plan: no splice, the asker finds its own way back.
  CHECK_FALSE(splice_paths(t.task(), t.nothing_disabled, now, rest,
                           {t.op("(sample-rock rover-b rover-b-store w1)")}));
  // An operator ruled out (a static fact observed false) does not run.
  std::vector<char> disabled = t.nothing_disabled;
  disabled[t.op(send)] = 1;
  CHECK_FALSE(splice_paths(t.task(), disabled, now, rest, {t.op(send)}));
}
