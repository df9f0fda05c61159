#include "net/presence.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "net/message_ids.h"

namespace mars::net {

Life new_life() {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {new_session_id(), std::chrono::duration_cast<std::chrono::microseconds>(now).count()};
}

std::string presence_payload(const std::string& name, bool up, const Life& life) {
  return nlohmann::json{{"name", name},
                        {"status", up ? "up" : "down"},
                        {"session", life.session},
                        {"since_us", life.since_us}}
      .dump();
}

std::optional<Presence> read_presence(const std::string& payload) {
  const nlohmann::json j = nlohmann::json::parse(payload, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  const auto name = j.find("name"), status = j.find("status"), session = j.find("session"),
             since = j.find("since_us");
  if (name == j.end() || !name->is_string() || status == j.end() || !status->is_string() ||
      session == j.end() || !session->is_string() || since == j.end() ||
      !since->is_number_integer())
    return std::nullopt;
  return Presence{name->get<std::string>(), *status == "up", session->get<std::string>(),
                  since->get<long long>()};
}

std::string client_id(const std::string& team, const std::string& name,
                      const std::string& session) {
  return "mars-" + team + "-" + name + "-" + session;
}

}  // namespace mars::net
