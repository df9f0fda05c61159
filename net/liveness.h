// Who is there, as one party of a team sees it over a broker. Two sources:
//   - presence, retained: "up" when a party has joined (with its session), "down" when it
//     left or the broker published its last will (at once when its process died; after 1.5
//     keepalives when its network went silent);
//   - heartbeats: every party says "alive" every kHeartbeat; one not heard for kSilence is
//     taken as gone although its presence still says up (a partition, noticed long before
//     the broker's keepalive would).
// A party whose own heartbeats do not come back is cut off itself: it cannot tell who is
// gone, and keeps the last view it had until it hears the broker again; then everyone gets
// kRejoinGrace from that moment to be heard.
//
// Not thread-safe: the transport holds its lock around every call.
#pragma once

#include <chrono>
#include <map>
#include <string>

namespace mars::net {

class Liveness {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kHeartbeat{1000};
  static constexpr std::chrono::milliseconds kSilence{3000};
  // After this party (re)connects: the others reconnect too, within libmosquitto's retry
  // delay (2 s), and then say alive within a heartbeat.
  static constexpr std::chrono::milliseconds kRejoinGrace{5000};

  explicit Liveness(std::string me) : me_(std::move(me)) {}

  // A presence of `name`'s life `session`, begun at `since_us`. Of two lives that claim one
  // name, the one that began last keeps it while it is heard: an older life's "up" (it was
  // cut off and came back) or its "down" does not replace it.
  // A "down" that comes within kRejoinGrace of this party's reconnection, for the life it
  // last saw up, may be stale: a broker that stopped published every last will on its way
  // out, kept them retained and queued them for the persistent sessions whose connection it
  // had closed first, and hands them over after the restart (a queued one not flagged
  // retained). That life keeps kRejoinGrace from the reconnection to be heard (its
  // reconnection's "up", a heartbeat); one that does not come back is gone after it.
  void presence(const std::string& name, bool up, const std::string& session, long long since_us,
                Clock::time_point now);
  void heartbeat(const std::string& name, const std::string& session, Clock::time_point now);
  // The connection to the broker is (again) up: nobody can have been heard meanwhile.
  void reconnected(Clock::time_point now);
  // The connection to the broker is lost. A broker that stops publishes every client's last
  // will on its way out: a "down" that came within kWillsBeforeLoss of the loss is not
  // believed (the party's heartbeats after the reconnection tell).
  void disconnected(Clock::time_point now);
  static constexpr std::chrono::milliseconds kWillsBeforeLoss{1500};

  // Up, in the session its presence gave, and (unless this party is cut off) heard from
  // within kSilence.
  bool present(const std::string& name, Clock::time_point now) const;
  // The session of `name`'s presence ("" when never seen).
  std::string session_of(const std::string& name) const;
  // Whether this party's own heartbeats came back within kSilence.
  bool link_up(Clock::time_point now) const;

 private:
  struct Party {
    bool up = false;
    std::string session;      // of its presence
    long long since_us = 0;   // when that life began
    Clock::time_point heard;  // its last heartbeat (in that session) or presence
    bool was_up = false;      // up before its last "down"
    Clock::time_point down_at{};
  };
  std::string me_;
  std::map<std::string, Party> parties_;
  Clock::time_point own_heard_{};
  Clock::time_point reconnected_{};
  bool lost_ = false;  // the connection was lost once: a connection since is a reconnection
};

}  // namespace mars::net
