// The MQTT topics of a team (docs/messages.md, "Over MQTT"):
//   mars/<team>/to/<name>        messages to one party
//   mars/<team>/to/all           messages to every party but the sender
//   mars/<team>/presence/<name>  retained: {"name": .., "status": "up" | "down"}
// and those of the executors outside mars (net/mqtt_executors.h):
//   mars/<team>/executor/<agent>/in        mars -> the agent's executor
//   mars/<team>/executor/<agent>/out       the executor -> mars
//   mars/<team>/executor/<agent>/presence  retained: {"status": "up" | "down"}
#pragma once

#include <optional>
#include <string>

namespace mars::net {

// Throws UsageError unless `name` can be one level of a topic: not empty, no '/', '+' or
// '#'. `what` says whose name it is ("team name", "party name").
void check_topic_level(const std::string& what, const std::string& name);

class TeamTopics {
 public:
  explicit TeamTopics(std::string team);  // checks the team name
  const std::string& team() const { return team_; }

  std::string to(const std::string& name) const { return prefix_ + "to/" + name; }
  std::string presence(const std::string& name) const { return prefix_ + "presence/" + name; }
  std::string all_presence() const { return prefix_ + "presence/+"; }
  std::string everything() const { return prefix_ + "#"; }

  // What a topic under the team's prefix is about; Other for anything else.
  enum class Kind { To, Presence, Other };
  struct Parsed {
    Kind kind = Kind::Other;
    std::string name;  // the addressee ("all" too) or the party whose presence it is
  };
  Parsed parse(const std::string& topic) const;

  // An agent's executor: `leaf` is "in", "out" or "presence"; agent "+" for every agent.
  std::string executor(const std::string& agent, const std::string& leaf) const {
    return prefix_ + "executor/" + agent + "/" + leaf;
  }
  struct ExecutorTopic {
    std::string agent;
    std::string leaf;
  };
  // "mars/<team>/executor/<agent>/<leaf>", or nullopt.
  std::optional<ExecutorTopic> parse_executor(const std::string& topic) const;

 private:
  std::string team_;
  std::string prefix_;  // "mars/<team>/"
};

}  // namespace mars::net
