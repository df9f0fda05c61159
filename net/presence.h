// A party's life and its presence on the broker. Each start of a party is a new life: a
// session id (net/message_ids.h) and the moment it began. Its presence, retained under its
// name, says whether it is up and which life it is, so that
//   - a party that restarts is told apart from its earlier life (another session);
//   - of two parties that claim one name, the one that joined last keeps it
//     (`since_us`: its start on the wall clock, comparable between machines);
//   - the next life of a party finds the session the broker kept for the last one, and
//     has it forgotten (net/join.h).
#pragma once

#include <optional>
#include <string>

namespace mars::net {

struct Life {
  std::string session;
  long long since_us = 0;  // microseconds since the epoch (system clock)
};
Life new_life();

struct Presence {
  std::string name;
  bool up = false;
  std::string session;
  long long since_us = 0;
};

// {"name": .., "status": "up" | "down", "session": .., "since_us": ..}
std::string presence_payload(const std::string& name, bool up, const Life& life);
// nullopt for anything else: not JSON, a missing key, an empty payload (a cleared retained
// message).
std::optional<Presence> read_presence(const std::string& payload);

// The MQTT client id of a life: one per life, so that two processes of one name never take
// each other's connection (a broker closes the older connection of a client id).
std::string client_id(const std::string& team, const std::string& name, const std::string& session);

}  // namespace mars::net
