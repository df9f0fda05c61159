#include "reactive/messages.h"

#include <algorithm>

namespace mars::reactive {

const char* message_kind_name(MessageKind kind) {
  switch (kind) {
    case MessageKind::Execute:
      return "execute";
    case MessageKind::Observation:
      return "observation";
    case MessageKind::Discrepancy:
      return "discrepancy";
    case MessageKind::Recovery:
      return "recovery";
    case MessageKind::HelpRequest:
      return "help-request";
    case MessageKind::HelpAnswer:
      return "help-answer";
    case MessageKind::ReplanRequest:
      return "replan-request";
    case MessageKind::NewPlan:
      return "new-plan";
    case MessageKind::Event:
      return "event";
  }
  return "?";
}

nlohmann::json Message::to_json() const {
  return {{"tick", tick},
          {"kind", message_kind_name(kind)},
          {"from", from},
          {"to", to},
          {"body", body}};
}

void InProcessTransport::send(const Message& message) {
  if (log_) log_(message);
  queue_.push_back(message);
}

std::optional<Message> InProcessTransport::receive(const std::string& to) {
  const auto it = std::find_if(queue_.begin(), queue_.end(),
                               [&](const Message& m) { return m.to == to || m.to == "all"; });
  if (it == queue_.end()) return std::nullopt;
  Message out = *it;
  queue_.erase(it);
  return out;
}

}  // namespace mars::reactive
