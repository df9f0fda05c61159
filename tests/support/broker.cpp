#include "tests/support/broker.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace mars::test {

namespace {

using Clock = std::chrono::steady_clock;

sockaddr_in loopback(int port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return address;
}

bool accepts_connections(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  const sockaddr_in address = loopback(port);
  const bool ok = connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  close(fd);
  return ok;
}

// Waits at most `timeout` for `pid` to end; true when it did (and was reaped).
bool reaped_within(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid || done < 0) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace

std::optional<std::filesystem::path> TestBroker::binary() {
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    for (std::size_t start = 0; start <= dirs.size();) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const std::filesystem::path candidate =
          std::filesystem::path(dirs.substr(start, end - start)) / "mosquitto";
      if (end > start && access(candidate.c_str(), X_OK) == 0) return candidate;
      start = end + 1;
    }
  }
  if (access("/usr/sbin/mosquitto", X_OK) == 0) return "/usr/sbin/mosquitto";
  return std::nullopt;
}

int TestBroker::free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("no socket for a free port");
  sockaddr_in address = loopback(0);
  socklen_t size = sizeof address;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), size) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) != 0) {
    close(fd);
    throw std::runtime_error("could not bind a loopback port");
  }
  close(fd);
  return ntohs(address.sin_port);
}

bool TestBroker::can_secure() {
  return std::system("openssl version >/dev/null 2>&1") == 0 &&
         std::system("command -v mosquitto_passwd >/dev/null 2>&1") == 0;
}

TestBroker::TestBroker() {
  configure("allow_anonymous true\n");
  start();
}

TestBroker::TestBroker(const BrokerSecurity& security) {
  tls_ = true;
  make_certificates(security);
  const std::string d = dir_.path().string() + "/";
  std::string acl = "pattern write mars/" + security.team + "/from/%u/#\n";
  for (const char* read : {"from/+/to/%u", "from/+/to/all", "from/+/presence", "from/+/alive"})
    acl += "pattern read mars/" + security.team + "/" + read + "\n";
  acl += "user control\ntopic read mars/" + security.team + "/#\n";
  write_text(dir_ / "acl", acl);
  std::string extra = "allow_anonymous false\ncafile " + d + "ca.crt\ncertfile " + d +
                      "broker.crt\nkeyfile " + d + "broker.key\nacl_file " + d + "acl\n";
  if (security.client_certificates)
    extra += "require_certificate true\nuse_identity_as_username true\n";
  else
    extra += "password_file " + d + "passwd\n";
  configure(extra);
  start();
}

namespace {

void run_or_throw(const std::string& command, const std::filesystem::path& log) {
  if (std::system((command + " >>'" + log.string() + "' 2>&1").c_str()) != 0)
    throw std::runtime_error("failed: " + command + "\n" + read_text(log));
}

}  // namespace

void TestBroker::make_certificates(const BrokerSecurity& security) {
  const std::filesystem::path log = dir_ / "openssl.log";
  const std::string d = "'" + dir_.path().string() + "/";
  const std::string ec = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
  run_or_throw("openssl req -x509" + ec + " -keyout " + d + "ca.key' -out " + d +
                   "ca.crt' -days 1 -subj /CN=mars-test-ca",
               log);
  write_text(dir_ / "san.ext", "subjectAltName=IP:127.0.0.1,DNS:localhost\n");
  std::vector<std::string> names = security.users;
  names.push_back("broker");
  for (const std::string& name : names) {
    run_or_throw("openssl req" + ec + " -keyout " + d + name + ".key' -out " + d + name +
                     ".csr' -subj /CN=" + name,
                 log);
    run_or_throw("openssl x509 -req -in " + d + name + ".csr' -CA " + d + "ca.crt' -CAkey " + d +
                     "ca.key' -CAcreateserial -days 1 -out " + d + name + ".crt'" +
                     (name == "broker" ? " -extfile " + d + "san.ext'" : std::string()),
                 log);
  }
  for (std::size_t k = 0; k < security.users.size(); ++k) {
    const std::string& user = security.users[k];
    write_text(password_file(user), password_of(user) + "\n");
    run_or_throw(std::string("mosquitto_passwd -b ") + (k == 0 ? "-c " : "") + d + "passwd' '" +
                     user + "' '" + password_of(user) + "'",
                 log);
  }
}

void TestBroker::configure(const std::string& extra) {
  const auto found = binary();
  if (!found) throw std::runtime_error("no mosquitto binary (apt-get install mosquitto)");
  binary_ = *found;
  port_ = free_port();
  std::string config = "listener " + std::to_string(port_) + " 127.0.0.1\n" + extra +
                       "set_tcp_nodelay true\n" + "persistence true\n" + "persistence_location " +
                       dir_.path().string() + "/\n" + "log_dest stderr\n" + "log_type all\n";
  // As root, mosquitto would switch to the user `mosquitto`, who cannot write in our
  // temporary directory (mode 0700, root's): stay root instead.
  if (geteuid() == 0) config += "user root\n";
  write_text(dir_ / "mosquitto.conf", config);
}

TestBroker::~TestBroker() { stop(); }

std::string TestBroker::url() const {
  return (tls_ ? "mqtts://127.0.0.1:" : "mqtt://127.0.0.1:") + std::to_string(port_);
}

std::string TestBroker::log() const {
  return std::filesystem::exists(dir_ / "mosquitto.log") ? read_text(dir_ / "mosquitto.log") : "";
}

void TestBroker::start() {
  const std::string config = (dir_ / "mosquitto.conf").string();
  const std::string log_file = (dir_ / "mosquitto.log").string();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int log = open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (log >= 0) {
      dup2(log, STDOUT_FILENO);
      dup2(log, STDERR_FILENO);
    }
    execl(binary_.c_str(), "mosquitto", "-c", config.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (!accepts_connections(port_)) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("mosquitto ended at start:\n" + log());
    }
    if (Clock::now() >= deadline) {
      stop();
      throw std::runtime_error("mosquitto did not listen within 5 s:\n" + log());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void TestBroker::stop() {
  if (pid_ < 0) return;
  kill(pid_, SIGTERM);
  if (!reaped_within(pid_, std::chrono::seconds(5))) {
    kill(pid_, SIGKILL);
    reaped_within(pid_, std::chrono::seconds(5));
  }
  pid_ = -1;
}

void TestBroker::restart(bool forget) {
  stop();
  if (forget) std::filesystem::remove(dir_ / "mosquitto.db");
  start();
}

}  // namespace mars::test
