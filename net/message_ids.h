// Telling messages apart over a broker. The sending transport numbers each sender's
// messages `<from>#<n>` from 1, and the envelope carries the sender's session: a random id
// its transport chose when it started. A restarted party counts from #1 again in a new
// session, so its messages are not taken for copies of its earlier life's; QoS 1 may
// deliver a message twice, and the second copy (same session, same id) is dropped.
//
// What a receiver remembers is bounded, for a fleet that runs all day: per sender, its
// last few sessions, and per session the highest number seen and the numbers seen within
// a window below it (a copy older than that is dropped as a copy).
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mars::net {

// A new session id: 16 hex digits from the system's random source.
std::string new_session_id();

// "<from>#<n>" -> n, for the `from` given; nullopt for any other form.
std::optional<long long> message_number(const std::string& id, const std::string& from);

class DuplicateFilter {
 public:
  enum class Verdict { New, Copy };
  // Records `n` of `from` in `session`; Copy when it was seen already (or is older than
  // the window). `gap` is set to how many numbers were skipped since the highest seen (for
  // a party that sees every message, as Control does: messages lost on the way), or to -1
  // for a late message that fills such a gap.
  Verdict take(const std::string& from, const std::string& session, long long n, long long* gap);

  static constexpr long long kWindow = 4096;  // numbers remembered below the highest
  static constexpr std::size_t kSessionsPerSender = 4;

 private:
  struct Session {
    std::string id;
    long long highest = 0;
    std::vector<std::uint64_t> seen;  // bit k: number highest - k was seen (k < kWindow)
  };
  std::map<std::string, std::deque<Session>> senders_;  // the latest session first
};

}  // namespace mars::net
