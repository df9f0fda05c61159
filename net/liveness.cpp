#include "net/liveness.h"

#include <algorithm>

namespace mars::net {

void Liveness::presence(const std::string& name, bool up, const std::string& session,
                        long long since_us, Clock::time_point now) {
  Party& p = parties_[name];
  if (!up && p.up && session == p.session && lost_ && now - reconnected_ < kRejoinGrace)
    return;  // perhaps a restarted broker's, retained or queued: its heartbeats will tell
  if (!p.session.empty() && session != p.session && p.up && since_us < p.since_us &&
      present(name, now))
    return;  // an earlier life of a party that is up and heard
  if (!up && session != p.session && !p.session.empty()) return;  // not the life it knows
  p.was_up = p.up && session == p.session;
  if (!up) p.down_at = now;
  p.up = up;
  p.since_us = since_us;
  p.session = session;
  p.heard = now;
}

void Liveness::heartbeat(const std::string& name, const std::string& session,
                         Clock::time_point now) {
  if (name == me_) {
    own_heard_ = now;
    return;
  }
  const auto it = parties_.find(name);
  // A heartbeat of another session than the presence says (an earlier life, a party that
  // took the name) is no sign of the one that is up.
  if (it != parties_.end() && it->second.session == session) it->second.heard = now;
}

void Liveness::reconnected(Clock::time_point now) { reconnected_ = now; }

void Liveness::disconnected(Clock::time_point now) {
  lost_ = true;
  for (auto& [name, p] : parties_)
    if (!p.up && p.was_up && now - p.down_at < kWillsBeforeLoss) {
      p.up = true;
      p.heard = now;
    }
}

bool Liveness::link_up(Clock::time_point now) const {
  return now - std::max(own_heard_, reconnected_) < kSilence;
}

bool Liveness::present(const std::string& name, Clock::time_point now) const {
  const auto it = parties_.find(name);
  if (it == parties_.end() || !it->second.up) return false;
  if (!link_up(now)) return true;  // cut off: it cannot tell, the last view stands
  return now - it->second.heard < kSilence || now - reconnected_ < kRejoinGrace;
}

std::string Liveness::session_of(const std::string& name) const {
  const auto it = parties_.find(name);
  return it == parties_.end() ? std::string() : it->second.session;
}

}  // namespace mars::net
