#include "temporal_toy_tasks.h"

#include <fmt/format.h>

#include <algorithm>

namespace mars::planner::test {

int TemporalTaskBuilder::boolean(const std::string& atom, bool initially) {
  sas::Variable v;
  v.name = fmt::format("var{}", task_.task.num_variables());
  v.values = {fmt::format("NegatedAtom {}", atom), fmt::format("Atom {}", atom)};
  task_.task.variables.push_back(std::move(v));
  task_.task.initial_state.push_back(initially ? 1 : 0);
  return task_.task.num_variables() - 1;
}

int TemporalTaskBuilder::add_operator(const std::string& name, std::vector<sas::Fact> pre,
                                      std::vector<sas::Fact> effects) {
  sas::Operator op;
  op.name = name;
  std::sort(pre.begin(), pre.end());
  op.preconditions = std::move(pre);
  std::sort(effects.begin(), effects.end());
  for (const sas::Fact& f : effects) op.effects.push_back({{}, f.var, f.value});
  task_.task.operators.push_back(std::move(op));
  return task_.task.num_operators() - 1;
}

int TemporalTaskBuilder::durative(const std::string& name, double duration,
                                  std::vector<sas::Fact> at_start, std::vector<sas::Fact> over_all,
                                  std::vector<sas::Fact> at_end,
                                  std::vector<sas::Fact> start_effects,
                                  std::vector<sas::Fact> end_effects) {
  sas::DurativeAction a;
  a.name = name;
  a.start_operator = add_operator(name + " [start]", std::move(at_start), std::move(start_effects));
  a.end_operator = add_operator(name + " [end]", std::move(at_end), std::move(end_effects));
  std::sort(over_all.begin(), over_all.end());
  a.over_all = std::move(over_all);
  a.min_duration = a.max_duration = duration;
  task_.actions.push_back(std::move(a));
  return static_cast<int>(task_.actions.size()) - 1;
}

int TemporalTaskBuilder::instant(const std::string& name, std::vector<sas::Fact> pre,
                                 std::vector<sas::Fact> effects) {
  return add_operator(name, std::move(pre), std::move(effects));
}

void TemporalTaskBuilder::goal(std::vector<sas::Fact> goal) {
  std::sort(goal.begin(), goal.end());
  task_.task.goal = std::move(goal);
}

sas::TemporalTask match_cellar(int fuses, int matches) {
  TemporalTaskBuilder b;
  const int handfree = b.boolean("handfree()", true);
  std::vector<int> unused, light, mended;
  for (int m = 0; m < matches; ++m) {
    unused.push_back(b.boolean(fmt::format("unused(m{})", m + 1), true));
    light.push_back(b.boolean(fmt::format("light(m{})", m + 1), false));
  }
  for (int f = 0; f < fuses; ++f)
    mended.push_back(b.boolean(fmt::format("mended(f{})", f + 1), false));
  for (int m = 0; m < matches; ++m)
    b.durative(fmt::format("light_match m{}", m + 1), 5, {{unused[m], 1}}, {}, {},
               {{unused[m], 0}, {light[m], 1}}, {{light[m], 0}});
  for (int f = 0; f < fuses; ++f)
    for (int m = 0; m < matches; ++m)
      b.durative(fmt::format("mend_fuse f{} m{}", f + 1, m + 1), 2, {{handfree, 1}},
                 {{light[m], 1}}, {}, {{handfree, 0}}, {{mended[f], 1}, {handfree, 1}});
  std::vector<sas::Fact> goal;
  for (const int v : mended) goal.push_back({v, 1});
  b.goal(goal);
  return b.build();
}

sas::TemporalTask two_robots() {
  TemporalTaskBuilder b;
  const int r1_w1 = b.boolean("at(r1, w1)", true);
  const int r1_w2 = b.boolean("at(r1, w2)", false);
  const int r2_w3 = b.boolean("at(r2, w3)", true);
  const int r2_w4 = b.boolean("at(r2, w4)", false);
  b.durative("move r1 w1 w2", 5, {{r1_w1, 1}}, {}, {}, {{r1_w1, 0}}, {{r1_w2, 1}});
  b.durative("move r2 w3 w4", 3, {{r2_w3, 1}}, {}, {}, {{r2_w3, 0}}, {{r2_w4, 1}});
  b.goal({{r1_w2, 1}, {r2_w4, 1}});
  return b.build();
}

sas::TemporalTask lamp_too_short() {
  TemporalTaskBuilder b;
  const int lamp = b.boolean("lamp()", false);
  const int done = b.boolean("done()", false);
  const int fresh = b.boolean("fresh()", true);
  b.durative("switch", 10, {{fresh, 1}}, {}, {}, {{fresh, 0}, {lamp, 1}}, {{lamp, 0}});
  b.durative("work", 20, {}, {{lamp, 1}}, {}, {}, {{done, 1}});
  b.goal({{done, 1}});
  return b.build();
}

}  // namespace mars::planner::test
