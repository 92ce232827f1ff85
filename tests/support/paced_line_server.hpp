// Test support: a loopback TCP server for one client, as motion-capture software streams
// BVH: it sends a header, then one line at a time, never more than `window` lines ahead of
// what the test says it has received (acknowledge()). A reader that keeps a bounded queue
// (sensor.bvh_stream keeps the newest 1000 frames) then loses nothing however the
// machine schedules the threads, so "none lost" is an assertion, not a race. The
// connection stays open until the server goes (a close would be a drop to the reader).
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace selfsim::test_support {

// A socket that closes itself.
class SocketFd {
 public:
  SocketFd() = default;
  explicit SocketFd(int fd) : fd_(fd) {}
  SocketFd(SocketFd&& other) noexcept : fd_(other.release()) {}
  SocketFd& operator=(SocketFd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = other.release();
    }
    return *this;
  }
  SocketFd(const SocketFd&) = delete;
  SocketFd& operator=(const SocketFd&) = delete;
  ~SocketFd() { reset(); }

  [[nodiscard]] int get() const { return fd_; }
  [[nodiscard]] bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

class PacedLineServer {
 public:
  // Listens on 127.0.0.1 at a free port; throws std::runtime_error if it cannot.
  PacedLineServer(std::string header, std::vector<std::string> lines, std::size_t window)
      : header_(std::move(header)), lines_(std::move(lines)), window_(window == 0 ? 1 : window) {
    listener_ = SocketFd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (!listener_.valid()) throw std::runtime_error(std::string("cannot make a TCP socket: ") + std::strerror(errno));
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    socklen_t length = sizeof address;
    if (::bind(listener_.get(), reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        ::getsockname(listener_.get(), reinterpret_cast<sockaddr*>(&address), &length) != 0 ||
        ::listen(listener_.get(), 1) != 0) {
      throw std::runtime_error(std::string("cannot listen on a loopback TCP port: ") + std::strerror(errno));
    }
    port_ = ntohs(address.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  PacedLineServer(const PacedLineServer&) = delete;
  PacedLineServer& operator=(const PacedLineServer&) = delete;
  ~PacedLineServer() {
    stop_.store(true);
    thread_.join();
  }

  [[nodiscard]] int port() const { return port_; }
  // The test has received this many lines' worth of frames: the server may send on.
  void acknowledge(std::size_t received) { acknowledged_.store(received); }
  [[nodiscard]] std::size_t sent() const { return sent_.load(); }
  [[nodiscard]] int connections() const { return connections_.load(); }

 private:
  void serve() {
    SocketFd client;
    while (!stop_.load() && !client.valid()) {
      pollfd p{listener_.get(), POLLIN, 0};
      if (::poll(&p, 1, 20) == 1) client = SocketFd(::accept4(listener_.get(), nullptr, nullptr, SOCK_CLOEXEC));
    }
    if (!client.valid()) return;
    connections_.fetch_add(1);
    if (!send_all(client.get(), header_)) return;
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      while (!stop_.load() && i >= acknowledged_.load() + window_) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (stop_.load() || !send_all(client.get(), lines_[i] + "\n")) return;
      sent_.store(i + 1);
    }
    while (!stop_.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  // Sends all of `text`, waiting for room in short polls so that stop is never missed.
  bool send_all(int fd, const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
      if (stop_.load()) return false;
      pollfd p{fd, POLLOUT, 0};
      const int ready = ::poll(&p, 1, 20);
      if (ready < 0) return false;
      if (ready == 0) continue;
      const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
        return false;
      }
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  std::string header_;
  std::vector<std::string> lines_;
  std::size_t window_;
  SocketFd listener_;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> acknowledged_{0};
  std::atomic<std::size_t> sent_{0};
  std::atomic<int> connections_{0};
  std::thread thread_;  // last: started once everything it uses exists
};

}  // namespace selfsim::test_support
