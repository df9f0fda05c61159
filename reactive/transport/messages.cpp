#include "reactive/transport/messages.h"

#include <array>
#include <utility>

#include "core/json_reader.h"

namespace mars::reactive {

namespace {

constexpr std::array<std::pair<MessageKind, const char*>, 15> kKindNames = {{
    {MessageKind::Tick, "tick"},
    {MessageKind::Execute, "execute"},
    {MessageKind::Act, "act"},
    {MessageKind::Sensed, "sensed"},
    {MessageKind::Observation, "observation"},
    {MessageKind::Discrepancy, "discrepancy"},
    {MessageKind::Recovery, "recovery"},
    {MessageKind::HelpRequest, "help-request"},
    {MessageKind::HelpAnswer, "help-answer"},
    {MessageKind::ReplanRequest, "replan-request"},
    {MessageKind::NewPlan, "new-plan"},
    {MessageKind::Event, "event"},
    {MessageKind::TickDone, "tick-done"},
    {MessageKind::Stop, "stop"},
    {MessageKind::Turn, "turn"},
}};

}  // namespace

const char* message_kind_name(MessageKind kind) {
  for (const auto& [k, name] : kKindNames)
    if (k == kind) return name;
  return "?";
}

std::optional<MessageKind> message_kind_of(const std::string& name) {
  for (const auto& [k, n] : kKindNames)
    if (name == n) return k;
  return std::nullopt;
}

long long monotonic_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void stamp_sent(Message& message) {
  if (!message.body.contains("time")) message.body["time"] = nlohmann::json::object();
  message.body["time"]["sent_us"] = monotonic_us();
}

nlohmann::json Message::to_json() const {
  return {{"tick", tick}, {"kind", message_kind_name(kind)}, {"from", from}, {"to", to}, {"id", id},
          {"body", body}};
}

Message Message::from_json(const nlohmann::json& json, const std::string& where) {
  const JsonReader in(where);
  in.object(json, "");
  Message m;
  const std::string kind = in.string(in.member(json, "kind", ""), "kind");
  const auto known = message_kind_of(kind);
  if (!known) in.fail("kind", "unknown message kind '" + kind + "'");
  m.kind = *known;
  m.tick = in.integer(in.member(json, "tick", ""), "tick");
  if (m.tick < 0) in.fail("tick", "a tick is 0 or more");
  m.from = in.string(in.member(json, "from", ""), "from");
  m.to = in.string(in.member(json, "to", ""), "to");
  if (m.from.empty()) in.fail("from", "the sender's name is empty");
  if (m.to.empty()) in.fail("to", "the addressee's name is empty");
  if (const nlohmann::json* id = in.find(json, "id", "")) m.id = in.string(*id, "id");
  if (const nlohmann::json* body = in.find(json, "body", "")) m.body = in.object(*body, "body");
  return m;
}

}  // namespace mars::reactive
