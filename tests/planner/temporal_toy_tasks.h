// Small temporal tasks built in code, so the temporal planner is tested without the
// translator: a match cellar (mending a fuse needs a match burning all the while: required
// concurrency), two robots whose moves are independent, and a task whose only sequence of
// happenings the durations forbid.
#pragma once

#include <string>
#include <vector>

#include "sas/temporal_task.h"

namespace mars::planner::test {

// A builder: variables of two values (false, true), durative actions from their snap
// conditions and effects, instantaneous operators.
class TemporalTaskBuilder {
 public:
  int boolean(const std::string& atom, bool initially);
  // `name`: "light m1"; conditions and effects as (variable, value) facts.
  int durative(const std::string& name, double duration, std::vector<sas::Fact> at_start,
               std::vector<sas::Fact> over_all, std::vector<sas::Fact> at_end,
               std::vector<sas::Fact> start_effects, std::vector<sas::Fact> end_effects);
  int instant(const std::string& name, std::vector<sas::Fact> pre, std::vector<sas::Fact> effects);
  void goal(std::vector<sas::Fact> goal);
  sas::TemporalTask build() const { return task_; }

 private:
  int add_operator(const std::string& name, std::vector<sas::Fact> pre,
                   std::vector<sas::Fact> effects);
  sas::TemporalTask task_;
};

// `fuses` fuses, `matches` matches: LIGHT (5) burns a match, MEND (2) needs a free hand at
// its start and the match alight throughout. Goal: every fuse mended.
sas::TemporalTask match_cellar(int fuses, int matches);
// Robot r1 moves w1 -> w2 (5), robot r2 moves w3 -> w4 (3): nothing in common.
sas::TemporalTask two_robots();
// A (10) lights a lamp from its start to its end; B (20) needs the lamp on throughout: B
// would have to fit inside A, and it cannot.
sas::TemporalTask lamp_too_short();

}  // namespace mars::planner::test
