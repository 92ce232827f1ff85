// Authentication of the UDP motor link (udp_protocol.hpp) with libsodium's crypto_auth
// (HMAC-SHA512-256): the link key the driver and the controller share (a key file), the
// handshake that gives each session its own key and id, and the tag that ends every
// datagram. docs/motor_protocol.md describes the handshake.
//
// A hello and its welcome are tagged with the link key; every other packet with the key of
// its session, which both ends derive from the link key and the two nonces of the
// handshake, so a packet recorded in one session is worthless in the next.
//
// Key file: text; lines starting with '#' and blank lines are ignored; exactly one line of
// 64 hexadecimal digits, the 32 key bytes. It must be readable by its owner only (no group
// or other permission bits: mode 0600 or 0400). write_new_key_file() makes one.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "selfsim/motor_system/udp_protocol.hpp"

namespace selfsim::motor_system::udp {

inline constexpr std::size_t kKeySize = 32;

// A 32-byte crypto_auth key, wiped from memory when it goes.
class Key {
 public:
  Key() = default;  // all zero until one is assigned (generate, load, parse); never seals anything
  explicit Key(std::span<const std::uint8_t, kKeySize> bytes);
  Key(const Key& other) = default;
  Key& operator=(const Key& other) = default;
  ~Key();

  // A fresh random key (crypto_auth_keygen).
  [[nodiscard]] static Key generate();
  // Reads a key file. Throws selfsim::Error naming the file and what is wrong with it:
  // missing or unreadable, not a regular file, readable or writable by group or others
  // (with its mode), or not exactly one line of 64 hexadecimal digits (with the line).
  [[nodiscard]] static Key load(const std::string& path);
  // The key in a key file's text; `where` names the file in errors (as load() does).
  [[nodiscard]] static Key parse(const std::string& text, const std::string& where);

  [[nodiscard]] std::span<const std::uint8_t, kKeySize> bytes() const { return bytes_; }

 private:
  std::array<std::uint8_t, kKeySize> bytes_{};
};

// The text of a key file holding `key` (two comment lines, then the key in hex).
[[nodiscard]] std::string key_file_text(const Key& key);

// Writes a fresh key to `path`, readable and writable by its owner only (0600 whatever the
// umask). Throws selfsim::Error if the file exists (it never overwrites a key) or cannot
// be written.
void write_new_key_file(const std::string& path);

// A fresh random nonce (randombytes_buf).
[[nodiscard]] Nonce random_nonce();

// One session of the link: its id (the `session` of every packet in it, never 0) and its key.
struct Session {
  std::uint64_t id = 0;
  Key key;
};

// The session a handshake with these nonces establishes under `link_key`: the key is
// crypto_auth("selfsim motor session key" || driver || server) with the link key, the id
// the first 8 bytes (little-endian) of crypto_auth("selfsim motor session id" || driver ||
// server).
[[nodiscard]] Session derive_session(const Key& link_key, const Nonce& driver, const Nonce& server);

// Writes the tag of an encode()d datagram into its last kTagSize bytes: crypto_auth of
// every byte before them with `key`. Throws selfsim::Error for fewer bytes than a tag.
void seal(std::vector<std::uint8_t>& datagram, const Key& key);
// encode() then seal().
void encode_sealed(const Packet& packet, const Key& key, std::vector<std::uint8_t>& out);
[[nodiscard]] std::vector<std::uint8_t> encode_sealed(const Packet& packet, const Key& key);
// Whether the datagram ends with the tag `key` gives the bytes before it (compared in
// constant time). False for fewer bytes than a tag.
[[nodiscard]] bool authentic(std::span<const std::uint8_t> datagram, const Key& key);

// The driver's end of one handshake: a fresh nonce, the hello that carries it, and the
// session that the controller's welcome to that hello establishes.
class Handshake {
 public:
  enum class Outcome {
    Accepted,      // a welcome to this hello: `session` is the new session
    NotAWelcome,   // another kind of packet
    BadTag,        // its tag is not the link key's (a controller with another key, or forged)
    OtherHello,    // an authentic welcome to another hello (an older handshake)
    WrongSession,  // authentic, but its session id is not the one the nonces give
  };
  struct Result {
    Outcome outcome = Outcome::NotAWelcome;
    Session session;  // when Accepted
  };

  explicit Handshake(Key link_key);

  [[nodiscard]] const Nonce& nonce() const { return nonce_; }
  // The sealed hello datagram for a driver of `joints` joints.
  [[nodiscard]] std::vector<std::uint8_t> hello(std::uint32_t joints, std::uint64_t sequence, double time) const;
  // Checks a datagram that decode() accepted as `packet`.
  [[nodiscard]] Result accept(std::span<const std::uint8_t> datagram, const Packet& packet) const;

 private:
  Key link_key_;
  Nonce nonce_{};
};

}  // namespace selfsim::motor_system::udp
