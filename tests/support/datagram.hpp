// Test support: the next UDP datagram on a socket, for tests that speak a protocol by hand.
#pragma once

#include <poll.h>
#include <sys/socket.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace selfsim::test_support {

// The next datagram on `fd`, whatever it is, or nothing within `timeout_s`.
inline std::optional<std::vector<std::uint8_t>> receive_datagram(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) != 1) return std::nullopt;
  std::vector<std::uint8_t> buffer(65536);
  const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), 0);
  if (n < 0) return std::nullopt;
  buffer.resize(static_cast<std::size_t>(n));
  return buffer;
}

}  // namespace selfsim::test_support
