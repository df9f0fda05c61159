// The in-process transport: every party in one thread. A party that waits (Control for the
// end of a tick, an agent for a help answer) runs the others: each message waiting for a
// party that is not itself waiting is handed to that party's handler, in the order sent,
// until a message for the waiting party arrives. So the run is the same chain of messages
// a broker would carry, decided in the same order, with no threads.
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "reactive/transport/messages.h"

namespace mars::reactive {

class InProcessBus : public Transport {
 public:
  using Handler = std::function<void(const Message&)>;
  // Every message sent is also handed to `log` (the events file), in the order sent.
  explicit InProcessBus(std::function<void(const Message&)> log = {}) : log_(std::move(log)) {}

  // `name` takes part. With a handler, its messages are handed to it when another party
  // waits; without one, it takes them itself with receive().
  void join(const std::string& name, Handler handler = {});

  void send(Message message) override;  // "all": every party but the sender
  std::optional<Message> receive(const std::string& me, std::chrono::milliseconds timeout) override;
  void settle() override;
  // receive() ran every party until none had a message waiting, and nothing else runs in
  // this thread: a message that has not come will not come.
  bool may_deliver_later() const override { return false; }

 private:
  struct Party {
    std::string name;
    Handler handler;
    std::deque<Message> inbox;
    bool busy = false;  // inside its handler (it may be waiting there)
  };
  Party* find(const std::string& name);
  bool run_one_other(const std::string& me);

  std::function<void(const Message&)> log_;
  std::vector<Party> parties_;  // in the order they joined: the order handlers run in
  std::map<std::string, long long> sent_by_;
};

}  // namespace mars::reactive
