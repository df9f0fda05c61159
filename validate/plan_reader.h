// Reading a plan to validate: an IPC plan file (`(action arg ...)` per line, `;` comments,
// optionally the timestamped `0.000: (a b) [1.000]` form of temporal plans) or mars's
// plan.json, told apart by content. Only the action names, their arguments, their start
// times and durations and the reported cost and makespan are read: nothing else is trusted.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mars::validate {

// One plan step as written, lower-cased (PDDL is case-insensitive).
struct PlanStep {
  std::string action;             // "navigate"
  std::vector<std::string> args;  // {"rover-a", "w2", "w1"}
  int line = 0;                   // 1-based line in the plan file; 0 when unknown (plan.json)
  int column = 0;                 // column of the '(' ; 0 when unknown
};

// A temporal plan step's `0.000:` and `[5.000]` (plan.json "start" and "duration"); a
// classical validation ignores them.
struct StepTiming {
  std::optional<double> time;
  std::optional<double> duration;
};

// "(navigate rover-a w2 w1)"
std::string to_string(const PlanStep& step);

enum class PlanFormat { Ipc, Json };

struct ParsedPlan {
  std::string file;  // name used in messages
  PlanFormat format = PlanFormat::Ipc;
  std::vector<PlanStep> steps;
  std::vector<StepTiming> timing;       // one per step
  std::optional<double> reported_cost;  // `; cost = N ...` trailer or plan.json "cost"
  // plan.json of a temporal plan: "temporal": true, "makespan", "epsilon".
  bool temporal = false;
  std::optional<double> reported_makespan;
  std::optional<double> epsilon;
};

// Parses plan text (either format; JSON when the first non-blank character is '{').
// Throws mars::InputError ("file:line:col: error: ...", exit 31) on a malformed line or
// JSON that does not fit ("file: error: plan[2].action: ...").
ParsedPlan parse_plan_text(const std::string& text, const std::string& file_name);
// Reads and parses a plan file; throws InputError when it cannot be read or parsed.
ParsedPlan read_plan(const std::string& path);

}  // namespace mars::validate
