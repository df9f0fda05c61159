// What every search engine shares: the packed-state registry with per-state data held
// by id, successor generation, the step() loop with resource-limit polling and progress
// on stderr, and plan extraction by parent pointers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "planner/heuristic.h"
#include "planner/int_packer.h"
#include "planner/search.h"
#include "planner/state_registry.h"
#include "planner/successor_generator.h"

namespace mars::planner {

enum class StepStatus { InProgress, Solved, Failed };

// Anything run step by step until it solves or fails: a search engine, or several.
class Searcher {
 public:
  virtual ~Searcher() = default;
  virtual StepStatus step() = 0;
  // Whether a Failed search proved the task unsolvable (it explored every reachable state
  // not pruned by a safe dead-end test).
  virtual bool complete() const { return true; }
  virtual std::string progress_line() const = 0;
  virtual SearchStatistics statistics() const = 0;
  virtual const std::optional<Plan>& plan() const = 0;
  // Runs step() until it finishes or a limit is hit; polls limits by the clock.
  SearchResult run(ResourceLimits& limits);
};

class SearchEngine : public Searcher {
 public:
  SearchEngine(const sas::Task& task, CostType cost_type);
  SearchEngine(const SearchEngine&) = delete;
  SearchEngine& operator=(const SearchEngine&) = delete;

  SearchStatistics statistics() const override { return stats_; }
  const std::optional<Plan>& plan() const override { return plan_; }

 protected:
  enum class Status : std::uint8_t { New, Open, Closed, DeadEnd };
  struct StateInfo {
    int g = 0;
    int h = -1;  // -1: not evaluated
    StateId parent = -1;
    int op = -1;
    Status status = Status::New;
  };

  // Registers the task's initial state (the first state of every search) and its info slot.
  StateId initial_state_id();
  // Registers the state reached by applying `op` in `parent` (unpacked in `values`).
  StateId successor_id(StateId parent, const std::vector<int>& values, int op);
  StateInfo& info(StateId id) { return info_[id]; }
  bool is_goal(const std::vector<int>& values) const;
  int cost(int op) const { return op_costs_[op]; }
  void set_solution(StateId goal);

  const sas::Task& task_;
  IntPacker packer_;
  StateRegistry registry_;
  SuccessorGenerator successors_;
  std::vector<StateInfo> info_;
  std::vector<int> op_costs_;  // adapted to the cost type
  std::vector<PackedWord> buffer_;
  SearchStatistics stats_;
  std::optional<Plan> plan_;
};

}  // namespace mars::planner
