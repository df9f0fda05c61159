#include "validate/report_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace mars::validate {
namespace {

// Integral costs print as integers (11, not 11.0), as planners write them.
nlohmann::json number(double value) {
  if (std::abs(value) < 9e15 && value == std::floor(value)) return static_cast<long long>(value);
  return value;
}

}  // namespace

nlohmann::json report_to_json(const ValidationReport& report) {
  nlohmann::json issues = nlohmann::json::array();
  for (const auto& issue : report.issues) {
    issues.push_back({{"kind", to_string(issue.kind)},
                      {"step", issue.step},
                      {"action", issue.action},
                      {"line", issue.line},
                      {"message", issue.message},
                      {"reasons", issue.reasons}});
    if (report.temporal) issues.back()["time"] = issue.time ? nlohmann::json(*issue.time) : nullptr;
  }
  nlohmann::json out = {
      {"format", "mars-validation"},
      {"version", 1},
      {"valid", report.valid},
      {"plan", report.plan_file},
      {"length", report.plan_length},
      {"steps_executed", report.steps_executed},
      {"cost", number(report.cost)},
      {"unit_cost", report.unit_cost},
      {"reported_cost", report.reported_cost ? number(*report.reported_cost) : nlohmann::json()},
      {"issues", issues}};
  if (report.temporal) {  // classical reports stay as they were
    out["temporal"] = true;
    out["makespan"] = report.makespan;
    out["epsilon"] = report.epsilon;
    out["reported_makespan"] =
        report.reported_makespan ? nlohmann::json(*report.reported_makespan) : nullptr;
    // The time of the first failure, null when the plan is valid (or fails with no time).
    out["failure_time"] = nullptr;
    for (const auto& issue : report.issues)
      if (issue.time) {
        out["failure_time"] = *issue.time;
        break;
      }
  }
  return out;
}

}  // namespace mars::validate
