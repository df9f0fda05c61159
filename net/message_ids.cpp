#include "net/message_ids.h"

#include <fmt/format.h>

#include <algorithm>
#include <random>

namespace mars::net {

std::string new_session_id() {
  std::random_device random;
  const std::uint64_t id = (static_cast<std::uint64_t>(random()) << 32) ^ random();
  return fmt::format("{:016x}", id);
}

std::optional<long long> message_number(const std::string& id, const std::string& from) {
  if (id.size() <= from.size() + 1 || id.compare(0, from.size(), from) != 0 ||
      id[from.size()] != '#')
    return std::nullopt;
  long long n = 0;
  for (std::size_t k = from.size() + 1; k < id.size(); ++k) {
    if (id[k] < '0' || id[k] > '9' || n > (1LL << 53)) return std::nullopt;
    n = n * 10 + (id[k] - '0');
  }
  if (n < 1) return std::nullopt;
  return n;
}

namespace {

constexpr std::size_t kWords = DuplicateFilter::kWindow / 64;

bool test_bit(const std::vector<std::uint64_t>& bits, long long k) {
  return (bits[static_cast<std::size_t>(k) / 64] >> (k % 64)) & 1;
}

void set_bit(std::vector<std::uint64_t>& bits, long long k) {
  bits[static_cast<std::size_t>(k) / 64] |= std::uint64_t{1} << (k % 64);
}

// The window moved up by `by` numbers: bit k becomes bit k + by.
void shift_up(std::vector<std::uint64_t>& bits, long long by) {
  if (by >= DuplicateFilter::kWindow) {
    std::fill(bits.begin(), bits.end(), 0);
    return;
  }
  const auto words = static_cast<std::size_t>(by / 64);
  const int rest = static_cast<int>(by % 64);
  for (std::size_t w = kWords; w-- > 0;) {
    std::uint64_t v = w >= words ? bits[w - words] << rest : 0;
    if (rest && w >= words + 1) v |= bits[w - words - 1] >> (64 - rest);
    bits[w] = v;
  }
}

}  // namespace

DuplicateFilter::Verdict DuplicateFilter::take(const std::string& from, const std::string& session,
                                               long long n, long long* gap) {
  if (gap) *gap = 0;
  std::deque<Session>& sessions = senders_[from];
  auto it = std::find_if(sessions.begin(), sessions.end(),
                         [&](const Session& s) { return s.id == session; });
  if (it == sessions.end()) {
    sessions.push_front({session, 0, std::vector<std::uint64_t>(kWords, 0)});
    if (sessions.size() > kSessionsPerSender) sessions.pop_back();
    it = sessions.begin();
  }
  Session& s = *it;
  if (n > s.highest) {
    if (gap) *gap = n - s.highest - 1;
    shift_up(s.seen, n - s.highest);
    s.highest = n;
    set_bit(s.seen, 0);
    return Verdict::New;
  }
  const long long k = s.highest - n;
  if (k >= kWindow || test_bit(s.seen, k)) return Verdict::Copy;
  set_bit(s.seen, k);
  if (gap) *gap = -1;  // late, but new: it fills a gap counted before
  return Verdict::New;
}

}  // namespace mars::net
