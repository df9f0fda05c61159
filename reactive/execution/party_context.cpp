#include "reactive/execution/party_context.h"

#include <nlohmann/json.hpp>

#include "planner/plan.h"

namespace mars::reactive {

PartyContext::PartyContext(Party party_, sas::PddlText pddl_, AgentOptions options_,
                           Transport& transport_, ResourceLimits& limits_)
    : party(std::move(party_)),
      pddl(std::move(pddl_)),
      options(std::move(options_)),
      lead(parties_of(options).front().name),
      transport(transport_),
      limits(limits_) {}

void PartyContext::send_json(MessageKind kind, const std::string& to, nlohmann::json body) {
  Message m{kind, tick, party.name, to, std::move(body), {}};
  stamp_sent(m);
  transport.send(std::move(m));
}

std::string PartyContext::own_agent() const {
  return party.role == Role::Agent && !options.team.empty() ? party.name : std::string();
}

std::string PartyContext::owner_of(const std::string& action) const {
  if (options.team.empty()) return party.name;
  const auto op = plan ? plan->operator_of(action) : std::nullopt;
  if (!op) return {};
  return plan->team().agents[plan->agent_of(*op)];
}

bool PartyContext::heads_queue() const {
  if (!plan || party.role == Role::Executor) return false;
  if (party.role == Role::Monitor) return true;
  if (queue.empty()) return is_lead();
  const std::string owner = owner_of(queue.front().action);
  return owner.empty() ? is_lead() : owner == party.name;
}

void PartyContext::load_queue(const std::vector<std::string>& recovery, int resume_step) {
  queue.clear();
  for (const std::string& a : recovery) queue.push_back({a, -1});
  for (int i = std::max(0, resume_step); i < plan->steps(); ++i)
    queue.push_back({plan->action(plan->plan().operators[i]), i});
}

std::vector<std::string> PartyContext::actions_of(const sas::Task& task,
                                                  const std::vector<int>& ops) {
  std::vector<std::string> out;
  for (int op : ops) out.push_back(planner::pddl_action(task.operators[op].name));
  return out;
}

}  // namespace mars::reactive
