#include "cli/message_text.h"

#include <fmt/format.h>

#include "core/error.h"
#include "reactive/execution/agent_options.h"
#include "reactive/transport/protocol.h"

namespace mars::cli {

namespace {

std::string readable_body(const reactive::Message& m) {
  using namespace reactive;
  switch (m.kind) {
    case MessageKind::Act:
      return fmt::format("{} executes {}", m.from, read_act(m).action);
    case MessageKind::Event: {
      const EventBody e = read_event(m);
      if (!e.executor.empty())
        return fmt::format("{}'s executor: {} {}: {}", e.executor,
                           e.action.empty() ? std::string("sensing") : e.action, e.outcome, e.why);
      if (!e.refused.empty()) return fmt::format("the world refuses {}", e.refused);
      return fmt::format("event: {} becomes {}", e.atom, e.value ? "true" : "false");
    }
    case MessageKind::Observation: {
      const ObservationBody o = read_observation(m);
      return o.effect == StepEffect::NoEffect
                 ? fmt::format("{}: {} had no effect", m.from, o.action)
                 : std::string();
    }
    case MessageKind::Discrepancy:
      return fmt::format("{} monitor: {}", m.from, read_discrepancy(m).what);
    case MessageKind::Recovery: {
      const RecoveryBody r = read_recovery(m);
      return fmt::format("{} repairs ({}): {} actions, back at step {}", m.from,
                         recovery_by_name(r.by), r.actions.size(), r.resume_step.value_or(-1));
    }
    case MessageKind::HelpRequest: {
      return fmt::format("{} asks {} for {}", m.from, m.to,
                         nlohmann::json(read_help_request(m).fluents).dump());
    }
    case MessageKind::HelpAnswer:
      return fmt::format("{} answers {}", m.from, verdict_name(read_help_answer(m).answer));
    case MessageKind::ReplanRequest: {
      const ReplanRequestBody r = read_replan_request(m);
      if (m.from != kControlName)
        return fmt::format("{} asks its planning agent to replan", m.from);
      if (r.reason == ReplanReason::Start)
        return fmt::format("control asks {} for the first plan", m.to);
      return fmt::format("control asks {} to plan without {}", m.to, fmt::join(r.without, ", "));
    }
    case MessageKind::NewPlan: {
      const NewPlanBody p = read_new_plan(m);
      return fmt::format("{}: new plan, {} actions, cost {}", m.from, p.plan.size(), p.cost);
    }
    case MessageKind::Stop:
      return fmt::format("the run stops: {}", read_stop(m).status);
    default:
      return {};
  }
}

}  // namespace

std::string readable_message(const reactive::Message& m) {
  try {
    return readable_body(m);
  } catch (const InputError&) {
    return fmt::format("{} sent a {} it could not write properly", m.from,
                       reactive::message_kind_name(m.kind));
  }
}

}  // namespace mars::cli
