// The line between mars and one executor outside it, whatever carries it: a child process's
// stdin and stdout (control/child_executor.h) or an agent's MQTT topics
// (net/mqtt_executors.h). It carries the executor protocol's objects
// (reactive/transport/executor_protocol.h) as text, one object per line, and says when the
// executor is gone (it exited, its last will was published), so that no wait is longer
// than its deadline.
#pragma once

#include <chrono>
#include <string>

namespace mars::reactive {

class ExecutorLink {
 public:
  virtual ~ExecutorLink() = default;

  // Who is at the other end, for messages: "`python3 robot.py` (pid 812)".
  virtual std::string describe() const = 0;
  // Waits until the executor can take messages (a child at once; over MQTT, once its
  // presence is up); false when `timeout` came first or it is gone.
  virtual bool wait_connected(std::chrono::milliseconds timeout) = 0;
  // Sends one object (without its newline). Never blocks on the executor for long; a send
  // to an executor that is gone is lost, and the next receive() says it is gone. Throws
  // UnavailableError when the carrier itself cannot take it (a broker's client that
  // refuses the publish, net/mqtt_connection.h).
  virtual void send(const std::string& line) = 0;

  struct Received {
    enum class Status { Line, Timeout, Gone } status = Status::Timeout;
    std::string line;  // Line: one object as the executor wrote it
    std::string why;   // Gone: what became of it ("exited with code 3")
  };
  // The next line from the executor, waiting at most `timeout`.
  virtual Received receive(std::chrono::milliseconds timeout) = 0;
  // The run is over, or mars gives up on it: lets it end (a child gets its stdin closed and
  // `grace` to exit, then is terminated).
  virtual void close(std::chrono::milliseconds grace) = 0;
};

}  // namespace mars::reactive
