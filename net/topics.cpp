#include "net/topics.h"

#include <vector>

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
  std::vector<std::string> levels;
  for (std::size_t start = prefix_.size();;) {
    const std::size_t slash = topic.find('/', start);
    levels.push_back(topic.substr(start, slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  for (const std::string& level : levels)
    if (level.empty()) return {};
  if (levels.size() < 3 || levels[0] != "from") return {};
  Parsed p;
  p.sender = levels[1];
  if (levels.size() == 4 && levels[2] == "to") {
    p.kind = Kind::To;
    p.addressee = levels[3];
  } else if (levels.size() == 3 && levels[2] == "presence") {
    p.kind = Kind::Presence;
  } else if (levels.size() == 3 && levels[2] == "alive") {
    p.kind = Kind::Alive;
  } else {
    return {};
  }
  return p;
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
