// What landmark generation asks of the task, precomputed once: facts as dense ids, the
// operators achieving each fact, mutexes, and relaxed reachability from the initial state
// with some facts excluded (the test behind every RHW landmark and first achiever).
#pragma once

#include <vector>

#include "sas/task.h"

namespace mars::planner {

class LandmarkTask {
 public:
  explicit LandmarkTask(const sas::Task& task);

  const sas::Task& task() const { return task_; }
  int num_facts() const { return num_facts_; }
  int fact(const sas::Fact& f) const { return offsets_[f.var] + f.value; }
  int fact(int var, int value) const { return offsets_[var] + value; }
  const sas::Fact& fact_of(int id) const { return fact_of_[id]; }
  bool initially(int id) const {
    const sas::Fact& f = fact_of_[id];
    return task_.initial_state[f.var] == f.value;
  }
  // Operators with an effect (conditional or not) setting the fact, ascending.
  const std::vector<int>& achievers(int id) const { return achievers_[id]; }
  // Same variable and another value, or both in one of the task's mutex groups.
  bool mutex(int a, int b) const;

  // Facts reachable in the delete relaxation from the initial state without making any
  // of `excluded` true: operators achieving one unconditionally are dropped, and so are
  // conditional effects achieving one. Counts its work in work().
  std::vector<char> reachable_without(const std::vector<int>& excluded);
  // Whether `op` is applicable in the relaxation `reached` and has an effect, with its
  // conditions reached, on one of `facts`.
  bool possibly_reaches(int op, const std::vector<char>& reached,
                        const std::vector<int>& facts) const;
  long long work() const { return work_; }
  void add_work(long long amount) { work_ += amount; }

 private:
  struct Unary {
    int op;
    int effect;
    int unsatisfied_init;  // number of preconditions
    bool conditional;
  };

  const sas::Task& task_;
  std::vector<int> offsets_;
  int num_facts_ = 0;
  std::vector<sas::Fact> fact_of_;
  std::vector<std::vector<int>> achievers_;
  std::vector<std::vector<int>> groups_of_;  // fact -> mutex groups (with 2+ variables)
  std::vector<Unary> unary_;
  std::vector<int> pre_of_begin_, pre_of_;  // CSR: fact -> unary operators
  std::vector<int> no_pre_;                 // unary operators without preconditions
  // per exploration
  std::vector<int> unsatisfied_;
  std::vector<char> excluded_fact_, excluded_op_;
  std::vector<int> queue_;
  long long work_ = 0;
};

}  // namespace mars::planner
