#include "cli/message_text.h"

#include <fmt/format.h>

#include "reactive/agent_node.h"

namespace mars::cli {

std::string readable_message(const reactive::Message& m) {
  using reactive::MessageKind;
  const auto& b = m.body;
  const auto text = [&](const char* key) { return b.value(key, std::string()); };
  switch (m.kind) {
    case MessageKind::Act:
      return fmt::format("{} executes {}", m.from, text("action"));
    case MessageKind::Event:
      if (b.contains("refused")) return fmt::format("the world refuses {}", text("refused"));
      return fmt::format("event: {} becomes {}", text("atom"),
                         b.value("value", false) ? "true" : "false");
    case MessageKind::Observation:
      return text("effect") == "none" ? fmt::format("{}: {} had no effect", m.from, text("action"))
                                      : std::string();
    case MessageKind::Discrepancy:
      return fmt::format("{} monitor: {}", m.from, text("what"));
    case MessageKind::Recovery:
      return fmt::format("{} repairs ({}): {} actions, back at step {}", m.from, text("by"),
                         b.value("actions", nlohmann::json::array()).size(),
                         b.value("resume_step", -1));
    case MessageKind::HelpRequest:
      return fmt::format("{} asks {} for {}", m.from, m.to,
                         b.value("fluents", nlohmann::json()).dump());
    case MessageKind::HelpAnswer:
      return fmt::format("{} answers {}", m.from, text("answer"));
    case MessageKind::ReplanRequest:
      return m.from == reactive::kControlName
                 ? fmt::format("control asks {} for the first plan", m.to)
                 : fmt::format("{} asks its planning agent to replan", m.from);
    case MessageKind::NewPlan:
      return fmt::format("{}: new plan, {} actions, cost {}", m.from,
                         b.value("plan", nlohmann::json::array()).size(), b.value("cost", 0LL));
    case MessageKind::Stop:
      return fmt::format("the run stops: {}", text("status"));
    default:
      return {};
  }
}

}  // namespace mars::cli
