// UdpSocket: a non-blocking IPv4 UDP socket connected to one peer (the motor server),
// closed when it goes out of scope. Connected, so it only receives from that peer and
// learns (ECONNREFUSED) when nothing listens on the peer's port.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

#include "selfsim/util/error.hpp"

namespace selfsim::actuators {

class UdpSocket {
 public:
  UdpSocket() = default;
  // Throws selfsim::Error naming `who` and the peer if the socket cannot be opened.
  UdpSocket(const std::string& who, const std::string& host, std::uint16_t port) {
    sockaddr_in peer{};
    peer.sin_family = AF_INET;
    peer.sin_port = htons(port);
    if (::inet_pton(AF_INET, host.c_str(), &peer.sin_addr) != 1) {
      throw Error(who + ": '" + host + "' is not an IPv4 address such as 127.0.0.1");
    }
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw Error(who + ": cannot open a UDP socket: " + std::strerror(errno));
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) != 0) {
      const int error = errno;
      ::close(fd_);
      fd_ = -1;
      throw Error(who + ": cannot address the motor server at " + host + ":" + std::to_string(port) + ": " +
                  std::strerror(error));
    }
  }
  ~UdpSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  UdpSocket& operator=(UdpSocket&& other) noexcept {
    if (this != &other) {
      if (fd_ >= 0) ::close(fd_);
      fd_ = other.fd_;
      other.fd_ = -1;
    }
    return *this;
  }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

  // True if the whole datagram went out.
  [[nodiscard]] bool send(std::span<const std::uint8_t> bytes) const {
    return ::send(fd_, bytes.data(), bytes.size(), 0) == static_cast<ssize_t>(bytes.size());
  }

  enum class Received { Datagram, Nothing, Refused };
  // One datagram into `buffer` (resized to it), Nothing when none is waiting, Refused when
  // the peer's host said nothing listens there.
  [[nodiscard]] Received receive(std::span<std::uint8_t> buffer, std::size_t& size) const {
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    if (n >= 0) {
      size = static_cast<std::size_t>(n);
      return Received::Datagram;
    }
    return errno == ECONNREFUSED ? Received::Refused : Received::Nothing;
  }

  // Waits up to `timeout_s` for a datagram; true if one is waiting. Nanosecond timeout
  // (ppoll): packets are due every few milliseconds.
  [[nodiscard]] bool wait_readable(double timeout_s) const {
    pollfd p{fd_, POLLIN, 0};
    timespec timeout{};
    if (timeout_s > 0.0) {
      const double whole = std::floor(timeout_s);
      timeout.tv_sec = static_cast<time_t>(whole);
      timeout.tv_nsec = static_cast<long>((timeout_s - whole) * 1e9);
    }
    return ::ppoll(&p, 1, &timeout, nullptr) > 0;
  }

 private:
  int fd_ = -1;
};

}  // namespace selfsim::actuators
