#include "selfsim/motor_system/udp_auth.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "selfsim/util/error.hpp"

namespace selfsim::motor_system::udp {

static_assert(crypto_auth_KEYBYTES == kKeySize, "the link key is a crypto_auth key");
static_assert(crypto_auth_BYTES == kTagSize, "the tag is a crypto_auth tag");
static_assert(crypto_auth_BYTES == kKeySize, "a session key is a crypto_auth output");

namespace {

// libsodium must be initialised once before use; sodium_init() may be called again and
// from any thread.
void ensure_sodium() {
  static const int ready = sodium_init();
  if (ready < 0) throw Error("libsodium could not be initialised (sodium_init failed)");
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string mode_text(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

// crypto_auth(label || driver || server) with `key`.
std::array<std::uint8_t, kTagSize> derive(const Key& key, std::string_view label, const Nonce& driver,
                                          const Nonce& server) {
  std::vector<std::uint8_t> message(label.begin(), label.end());
  message.insert(message.end(), driver.begin(), driver.end());
  message.insert(message.end(), server.begin(), server.end());
  std::array<std::uint8_t, kTagSize> out{};
  crypto_auth(out.data(), message.data(), message.size(), key.bytes().data());
  return out;
}

}  // namespace

Key::Key(std::span<const std::uint8_t, kKeySize> bytes) { std::memcpy(bytes_.data(), bytes.data(), kKeySize); }

Key::~Key() { sodium_memzero(bytes_.data(), bytes_.size()); }

Key Key::generate() {
  ensure_sodium();
  std::array<std::uint8_t, kKeySize> bytes{};
  crypto_auth_keygen(bytes.data());
  Key key(bytes);
  sodium_memzero(bytes.data(), bytes.size());
  return key;
}

Key Key::parse(const std::string& text, const std::string& where) {
  std::optional<Key> key;
  int line_number = 0;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string_view line(text.data() + at, end - at);
    at = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    const std::string here = "the motor link key file '" + where + "' line " + std::to_string(line_number);
    if (key) throw Error(here + ": a second key line; a key file holds one key (64 hexadecimal digits)");
    if (line.size() != 2 * kKeySize) {
      throw Error(here + ": expected 64 hexadecimal digits (a " + std::to_string(kKeySize) + "-byte key), found " +
                  std::to_string(line.size()) + " characters");
    }
    std::array<std::uint8_t, kKeySize> bytes{};
    for (std::size_t i = 0; i < line.size(); ++i) {
      const int v = hex_value(line[i]);
      if (v < 0) {
        throw Error(here + ", column " + std::to_string(i + 1) + ": '" + std::string(1, line[i]) +
                    "' is not a hexadecimal digit");
      }
      bytes[i / 2] = static_cast<std::uint8_t>(bytes[i / 2] << 4 | v);
    }
    key.emplace(bytes);
    sodium_memzero(bytes.data(), bytes.size());
  }
  if (!key) {
    throw Error("the motor link key file '" + where +
                "' holds no key: expected one line of 64 hexadecimal digits (comment lines start with '#')");
  }
  return *key;
}

Key Key::load(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    std::string message = "cannot read the motor link key file '" + path + "': " + std::strerror(error);
    if (error == ENOENT) message += " (make one with `selfsim motor-server --new-key " + path + "`)";
    throw Error(message);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error("the motor link key file '" + path + "' is not a regular file");
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    throw Error("the motor link key file '" + path + "' has permissions " + mode_text(st.st_mode) +
                ", wider than 0600: group or others may read or change it; make it its owner's only (chmod 600 '" +
                path + "')");
  }
  if (st.st_size > 4096) {
    ::close(fd);
    throw Error("the motor link key file '" + path + "' has " + std::to_string(st.st_size) +
                " bytes; a key file is one line of 64 hexadecimal digits and a few comment lines");
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(got);
  Key key = parse(text, path);
  sodium_memzero(text.data(), text.size());
  return key;
}

std::string key_file_text(const Key& key) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (std::uint8_t b : key.bytes()) {
    hex += kHex[b >> 4];
    hex += kHex[b & 0xF];
  }
  return "# selfsim motor link key: HMAC-SHA512-256 (libsodium crypto_auth), 32 bytes in hexadecimal.\n"
         "# `selfsim motor-server --key FILE` and actuator.udp_motor's `key` share it; keep it mode 0600.\n" +
         hex + "\n";
}

void write_new_key_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int error = errno;
    if (error == EEXIST) {
      throw Error("refusing to overwrite '" + path +
                  "': it exists (a key is never overwritten; remove the file first to replace it, then give the new "
                  "key to both the driver and the server)");
    }
    throw Error("cannot create the motor link key file '" + path + "': " + std::strerror(error));
  }
  std::string text = key_file_text(Key::generate());
  bool ok = ::fchmod(fd, 0600) == 0;
  std::size_t written = 0;
  while (ok && written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) written += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  const int error = errno;
  ok = ::close(fd) == 0 && ok;
  sodium_memzero(text.data(), text.size());
  if (!ok) {
    ::unlink(path.c_str());
    throw Error("cannot write the motor link key file '" + path + "': " + std::strerror(error));
  }
}

Nonce random_nonce() {
  ensure_sodium();
  Nonce nonce{};
  randombytes_buf(nonce.data(), nonce.size());
  return nonce;
}

Session derive_session(const Key& link_key, const Nonce& driver, const Nonce& server) {
  std::array<std::uint8_t, kTagSize> key = derive(link_key, "selfsim motor session key", driver, server);
  const std::array<std::uint8_t, kTagSize> id = derive(link_key, "selfsim motor session id", driver, server);
  Session session;
  session.key = Key(key);
  sodium_memzero(key.data(), key.size());
  for (int i = 0; i < 8; ++i) session.id |= static_cast<std::uint64_t>(id[static_cast<std::size_t>(i)]) << (8 * i);
  if (session.id == 0) session.id = 1;  // 0 means "no session"
  return session;
}

void seal(std::vector<std::uint8_t>& datagram, const Key& key) {
  if (datagram.size() < kTagSize) {
    throw Error("cannot seal a datagram of " + std::to_string(datagram.size()) + " bytes: it has no room for the " +
                std::to_string(kTagSize) + "-byte tag");
  }
  const std::size_t body = datagram.size() - kTagSize;
  crypto_auth(datagram.data() + body, datagram.data(), body, key.bytes().data());
}

void encode_sealed(const Packet& packet, const Key& key, std::vector<std::uint8_t>& out) {
  encode(packet, out);
  seal(out, key);
}

std::vector<std::uint8_t> encode_sealed(const Packet& packet, const Key& key) {
  std::vector<std::uint8_t> out;
  encode_sealed(packet, key, out);
  return out;
}

bool authentic(std::span<const std::uint8_t> datagram, const Key& key) {
  if (datagram.size() < kTagSize) return false;
  const std::size_t body = datagram.size() - kTagSize;
  return crypto_auth_verify(datagram.data() + body, datagram.data(), body, key.bytes().data()) == 0;
}

Handshake::Handshake(Key link_key) : link_key_(std::move(link_key)), nonce_(random_nonce()) {}

std::vector<std::uint8_t> Handshake::hello(std::uint32_t joints, std::uint64_t sequence, double time) const {
  Packet p;
  p.kind = PacketKind::Hello;
  p.session = 0;
  p.sequence = sequence;
  p.sender_time = time;
  p.joints = joints;
  p.driver_nonce = nonce_;
  return encode_sealed(p, link_key_);
}

Handshake::Result Handshake::accept(std::span<const std::uint8_t> datagram, const Packet& packet) const {
  Result r;
  if (packet.kind != PacketKind::Welcome) return r;
  if (!authentic(datagram, link_key_)) {
    r.outcome = Outcome::BadTag;
    return r;
  }
  if (sodium_memcmp(packet.driver_nonce.data(), nonce_.data(), kNonceSize) != 0) {
    r.outcome = Outcome::OtherHello;
    return r;
  }
  Session session = derive_session(link_key_, nonce_, packet.server_nonce);
  if (session.id != packet.session) {
    r.outcome = Outcome::WrongSession;
    return r;
  }
  r.outcome = Outcome::Accepted;
  r.session = std::move(session);
  return r;
}

}  // namespace selfsim::motor_system::udp
