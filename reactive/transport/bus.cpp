#include "reactive/transport/bus.h"

#include "core/error.h"

namespace mars::reactive {

void InProcessBus::join(const std::string& name, Handler handler) {
  if (find(name)) throw InternalError("two parties named '" + name + "' on the bus");
  parties_.push_back({name, std::move(handler), {}, false});
}

InProcessBus::Party* InProcessBus::find(const std::string& name) {
  for (Party& p : parties_)
    if (p.name == name) return &p;
  return nullptr;
}

void InProcessBus::send(Message message) {
  message.id = message.from + "#" + std::to_string(++sent_by_[message.from]);
  if (log_) log_(message);
  if (message.to == "all") {
    for (Party& p : parties_)
      if (p.name != message.from) p.inbox.push_back(message);
  } else if (Party* p = find(message.to)) {
    p->inbox.push_back(std::move(message));
  }
  // A message to a party that is not on the bus is only logged, as a broker would drop it.
}

bool InProcessBus::run_one_other(const std::string& me) {
  for (std::size_t i = 0; i < parties_.size(); ++i) {
    if (parties_[i].name == me || !parties_[i].handler || parties_[i].busy ||
        parties_[i].inbox.empty())
      continue;
    Message m = std::move(parties_[i].inbox.front());
    parties_[i].inbox.pop_front();
    parties_[i].busy = true;
    // The handler may join or send, which can move parties_: index, not reference.
    const Handler handler = parties_[i].handler;
    try {
      handler(m);
    } catch (...) {
      parties_[i].busy = false;
      throw;
    }
    parties_[i].busy = false;
    return true;
  }
  return false;
}

void InProcessBus::settle() {
  while (run_one_other("")) {
  }
}

std::optional<Message> InProcessBus::receive(const std::string& me,
                                             std::chrono::milliseconds timeout) {
  (void)timeout;  // in one thread nothing arrives while we wait: no message is no message
  for (;;) {
    if (Party* p = find(me); p && !p->inbox.empty()) {
      Message m = std::move(p->inbox.front());
      p->inbox.pop_front();
      return m;
    }
    if (!run_one_other(me)) return std::nullopt;
  }
}

}  // namespace mars::reactive
