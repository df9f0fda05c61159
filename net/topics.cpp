#include "net/topics.h"

#include "core/error.h"

namespace mars::net {

void check_topic_level(const std::string& what, const std::string& name) {
  if (name.empty()) throw UsageError("the " + what + " is empty");
  for (char c : name)
    if (c == '/' || c == '+' || c == '#' || c == '\0')
      throw UsageError("the " + what + " '" + name + "' has a '" + std::string(1, c) +
                       "' (not allowed in an MQTT topic level)");
}

TeamTopics::TeamTopics(std::string team) : team_(std::move(team)) {
  check_topic_level("team name", team_);
  prefix_ = "mars/" + team_ + "/";
}

TeamTopics::Parsed TeamTopics::parse(const std::string& topic) const {
  if (topic.compare(0, prefix_.size(), prefix_) != 0) return {};
  const std::string rest = topic.substr(prefix_.size());
  const std::size_t slash = rest.find('/');
  if (slash == std::string::npos) return {};
  const std::string head = rest.substr(0, slash);
  std::string name = rest.substr(slash + 1);
  if (name.empty() || name.find('/') != std::string::npos) return {};
  if (head == "to") return {Kind::To, std::move(name)};
  if (head == "presence") return {Kind::Presence, std::move(name)};
  return {};
}

std::optional<TeamTopics::ExecutorTopic> TeamTopics::parse_executor(
    const std::string& topic) const {
  const std::string head = prefix_ + "executor/";
  if (topic.compare(0, head.size(), head) != 0) return std::nullopt;
  const std::string rest = topic.substr(head.size());
  const std::size_t slash = rest.find('/');
  if (slash == std::string::npos || slash == 0) return std::nullopt;
  ExecutorTopic out{rest.substr(0, slash), rest.substr(slash + 1)};
  if (out.leaf.empty() || out.leaf.find('/') != std::string::npos) return std::nullopt;
  return out;
}

}  // namespace mars::net
