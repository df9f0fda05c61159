// The MQTT topics of a team (docs/messages.md, "Over MQTT"). Everything a party publishes
// is under its own name, so that the broker's ACL can bind a client to the topics of its
// user name (`pattern write mars/<team>/from/%u/#`) and nobody can publish as another:
//   mars/<team>/from/<sender>/to/<name>   a message to one party, or to `all`
//   mars/<team>/from/<sender>/presence    retained: {"name", "status": "up" | "down", "session"}
//   mars/<team>/from/<sender>/alive       its heartbeat, every second: {"session"}
// and those of the executors outside mars (net/mqtt_executors.h), which are no parties:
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

  std::string to(const std::string& sender, const std::string& name) const {
    return from(sender) + "to/" + name;
  }
  std::string presence(const std::string& sender) const { return from(sender) + "presence"; }
  std::string alive(const std::string& sender) const { return from(sender) + "alive"; }
  // What a party subscribes to: what is for it, for all, and everyone's presence and
  // heartbeats; Control (which logs the team) subscribes to everything.
  std::string to_anyone_from_all(const std::string& name) const {
    return prefix_ + "from/+/to/" + name;
  }
  std::string all_presence() const { return prefix_ + "from/+/presence"; }
  std::string all_alive() const { return prefix_ + "from/+/alive"; }
  std::string everything() const { return prefix_ + "#"; }

  // What a topic under the team's prefix is about; Other for anything else.
  enum class Kind { To, Presence, Alive, Other };
  struct Parsed {
    Kind kind = Kind::Other;
    std::string sender;     // the party the topic is of (its user name, under an ACL)
    std::string addressee;  // To: the party it is for, or "all"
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
  std::string from(const std::string& sender) const { return prefix_ + "from/" + sender + "/"; }
  std::string team_;
  std::string prefix_;  // "mars/<team>/"
};

}  // namespace mars::net
