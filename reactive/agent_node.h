// One party of the execution architecture (the paper's Fig. 2) as it takes part in the
// message protocol of docs/messages.md: an execution agent (executor EX, monitor MO and
// reactive planner RP) with its planning agent, a monitor for several executors, or an
// executor alone. It holds the team's plan and the queue of actions still to run (the same
// on every agent: each learns of every change from the broadcasts), its own T', and answers
// other agents' help requests from it. In process it is a handler on the bus; as `mars
// agent` it serves messages from a broker until Control stops the run.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/agent_plan.h"
#include "reactive/assist.h"
#include "reactive/messages.h"

namespace mars::reactive {

enum class Strategy { Paper, Replan };
Strategy parse_strategy(const std::string& name);  // paper, replan; UsageError
const char* strategy_name(Strategy strategy);

// How a failure was fixed.
enum class FixedBy { TPrime, Online, OtherAgent, Replan, NotFixed };
const char* fixed_by_name(FixedBy by);

// The paper's section 2: every party with its own planning and execution agent (Fig. 1),
// or one monitor (with the reactive and the planning agent) for several executors.
enum class Composition { Parties, OneMonitor };
Composition parse_composition(const std::string& name);  // parties, one-monitor; UsageError
const char* composition_name(Composition composition);

enum class Role { Agent, Monitor, Executor };
const char* role_name(Role role);
Role parse_role(const std::string& name);  // agent, monitor, executor; UsageError

inline constexpr const char* kMonitorName = "monitor";
inline constexpr const char* kControlName = "control";

struct AgentOptions {
  std::vector<std::string> team;  // the agents; empty: one agent that owns every operator
  Composition composition = Composition::Parties;
  Strategy strategy = Strategy::Paper;
  Policy policy = Policy::KeepGoals;
  ExtendOptions extend;                           // agent and team are set per agent
  double plan_time_limit_s = 60;                  // each call of the planning agent
  std::chrono::milliseconds help_timeout{10000};  // for each helper's answer
  // What a reactive planner may spend on one search (its online search, a helper's search
  // for the fluents): past it, the failure goes on to the next in the paper's order. Large
  // tasks make each state's heuristic costly, and a repair slower than replanning defeats
  // its purpose.
  double reactive_time_limit_s = 1.0;
  // The lead's first plan as given (`mars agent PLAN.json`); empty: its planning agent plans.
  std::vector<std::string> first_plan;
  long long first_plan_cost = 0;
};

// The parties a run has: names and roles, the lead (who makes the first plan) first.
struct Party {
  std::string name;
  Role role = Role::Agent;
};
std::vector<Party> parties_of(const AgentOptions& options);

class AgentNode {
 public:
  AgentNode(Party party, sas::PddlText pddl, AgentOptions options, Transport& transport,
            ResourceLimits& limits);
  const std::string& name() const { return party_.name; }

  // Takes one message addressed to this party (or to all), and any that came in while it
  // waited for a help answer.
  void handle(const Message& message);
  bool stopped() const { return stopped_; }
  bool control_lost() const { return control_lost_; }  // serve() ended: Control went away

  // `mars agent`: receives and handles until Control stops the run or `keep_going` says no
  // (checked at least every `poll`).
  void serve(const std::function<bool()>& keep_going, std::chrono::milliseconds poll);

 private:
  struct Item {
    std::string action;
    int plan_index;  // the plan step it is (0-based), or -1 for a recovery action
  };
  struct Failure {
    std::string what;
    FixedBy fixed_by = FixedBy::NotFixed;
    double deliberation_s = 0;      // wall clock, the helpers' answers included
    double deliberation_cpu_s = 0;  // this thread's CPU (in process: the helpers' too)
    std::string reason;
  };

  void handle_checked(const Message& message);
  void handle_one(const Message& message);
  void send(MessageKind kind, const std::string& to, nlohmann::json body);
  bool is_lead() const;
  std::string own_agent() const;  // the agent whose lane the T' keeps; "" for all
  bool heads_queue() const;       // the next action is this party's to monitor
  std::string owner_of(const std::string& action) const;

  void on_start(const Message& message);
  // Control's request for a plan from the world as it is: a party of the team went, came
  // back or restarted (over a broker).
  void on_team_changed(const Message& message);
  void on_tick(const Message& message);
  void on_sensed(const std::vector<std::string>& atoms);
  void on_new_plan(const Message& message);
  void on_recovery(const Message& message);
  void on_help_request(const Message& message);
  void on_stop();

  bool take_plan(AgentPlan plan, bool first);  // the plan and the queue; T' when eager
  void build_context(bool first);
  void load_queue(const std::vector<std::string>& recovery, int resume_step);
  void finish_tick(const std::optional<Failure>& failure);

  Failure handle_failure(const std::string& what, std::optional<int> failed_step);
  bool try_reactive(Failure& failure, std::optional<int> failed_step);
  bool ask_for_help(const RepairAnswer& answer, Failure& failure);
  bool replan(Failure& failure);
  void announce_recovery(const std::string& by, const std::vector<std::string>& actions,
                         int resume_step, const std::string& helper = {});
  std::vector<std::string> actions_of(const sas::Task& task, const std::vector<int>& ops) const;

  Party party_;
  sas::PddlText pddl_;  // the problem as first given
  AgentOptions options_;
  std::string lead_;  // the party that makes the first plan (parties_of's first)
  Transport& transport_;
  ResourceLimits& limits_;
  std::optional<AgentPlan> plan_;
  std::deque<Item> queue_;          // the actions still to run: a recovery, then the plan
  std::vector<std::string> world_;  // the atoms the sensors read last
  std::optional<Item> running_;     // sent to the executor, not yet sensed
  std::vector<int> before_;         // the state it ran from
  std::deque<Message> backlog_;     // came in while waiting for help answers
  int tick_ = 0;
  int help_requests_ = 0;
  // Per plan step, how often it had no effect on this plan: the first time it is tried
  // again (the state is still on the plan), from the second time it is gone around.
  std::map<int, int> no_effect_count_;
  bool stopped_ = false;
  bool control_lost_ = false;
  // What it reports when the run stops.
  double prepare_s_ = 0;    // its T' on the first plan
  double rebuild_s_ = 0;    // its T's on later plans (built while the plan runs)
  double translate_s_ = 0;  // grounding the tasks of plans made by others
};

}  // namespace mars::reactive
