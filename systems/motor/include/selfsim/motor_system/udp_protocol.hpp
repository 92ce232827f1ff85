// The UDP joint-command protocol between a motor driver (actuator.udp_motor) and a motor
// controller (`selfsim motor-server`, or real hardware that speaks it). docs/motor_protocol.md
// has the byte layout.
//
// One packet is one datagram: a fixed little-endian header (magic "SSMC", protocol version,
// packet kind, session, sequence, sender time, joint count), the values of its kind, a
// CRC-32 (zlib's) over every byte before it, and a 32-byte authentication tag over every
// byte before that (udp_auth.hpp: encode() leaves it zero, seal() writes it, authentic()
// checks it). decode() checks everything but the tag; it never throws on bad bytes and
// never reads past the buffer: it says exactly why a packet was refused, so a receiver can
// count drops by reason.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace selfsim::motor_system::udp {

inline constexpr std::array<std::uint8_t, 4> kMagic = {'S', 'S', 'M', 'C'};
inline constexpr std::uint16_t kProtocolVersion = 2;
// magic 4 + version 2 + kind 2 + session 8 + sequence 8 + sender time 8 + joint count 4.
inline constexpr std::size_t kHeaderSize = 36;
inline constexpr std::size_t kChecksumSize = 4;
// The authentication tag (crypto_auth, HMAC-SHA512-256) that ends every packet.
inline constexpr std::size_t kTagSize = 32;
// A handshake nonce (randombytes_buf).
inline constexpr std::size_t kNonceSize = 32;
// Command trailer: guard sequence 8 + flags 4.
inline constexpr std::size_t kCommandTrailerSize = 12;
// State status block: flags 4 + applied sequence 8 + applied guard sequence 8 + eight counters 8.
inline constexpr std::size_t kStateStatusSize = 84;
// Command sequence numbers are per session, from 1. This one is never applied (refused as
// sequence_exhausted): numbering cannot wrap, and a session that has used every number
// below it needs a new handshake.
inline constexpr std::uint64_t kSequenceEnd = std::numeric_limits<std::uint64_t>::max();
// A joint count above this is refused before any length arithmetic (a state packet for
// it still fits one datagram).
inline constexpr std::uint32_t kMaxJoints = 1024;

enum class PacketKind : std::uint16_t {
  Hello = 1,      // driver -> controller: a new session, please (its nonce; tag: the link key)
  Command = 2,    // driver -> controller: joint positions to apply (tag: the session key)
  Heartbeat = 3,  // driver -> controller while idle; answered with a state (tag: the session key)
  State = 4,      // controller -> driver: where the joints are, and its counters (tag: the session key)
  Welcome = 5,    // controller -> driver: the answer to a hello (both nonces and a state; tag: the link key)
};

using Nonce = std::array<std::uint8_t, kNonceSize>;

// "hello", "command", "heartbeat", "state", "welcome".
[[nodiscard]] const char* to_string(PacketKind kind);

// Command flags.
inline constexpr std::uint32_t kCommandHold = 1u << 0;  // the guard's hold of the last safe pose
// State flags.
inline constexpr std::uint32_t kStateHolding = 1u << 0;  // no command for the hold time: holding position
inline constexpr std::uint32_t kStateApplied = 1u << 1;  // at least one command was applied

// What a controller reports about itself in each state packet.
struct ControllerStatus {
  std::uint32_t flags = 0;
  std::uint64_t applied_sequence = 0;        // packet sequence of the last applied command (0: none)
  std::uint64_t applied_guard_sequence = 0;  // its guard sequence
  std::uint64_t received = 0;                // datagrams received
  std::uint64_t applied = 0;                 // commands applied
  std::uint64_t stale = 0;                   // commands older than the last applied (dropped)
  std::uint64_t duplicates = 0;              // commands equal to the last applied (dropped)
  std::uint64_t gaps = 0;                    // sequence numbers skipped by the applied commands
  std::uint64_t malformed = 0;               // datagrams decode() refused
  std::uint64_t unauthenticated = 0;         // datagrams refused for their tag, session or sender
  std::uint64_t rejected = 0;                // well-formed, authentic commands it would not apply

  [[nodiscard]] bool holding() const { return (flags & kStateHolding) != 0; }
};

// One decoded (or to-be-encoded) packet. Which fields mean something depends on `kind`:
//   hello: `joints` is the number of joints the sender drives, `driver_nonce`; session 0.
//   heartbeat: `joints` as for hello; no values.
//   command: `positions` (joints = positions.size()), `guard_sequence`, `flags`.
//   state: `positions`, `velocities` (same size), `status` (with its flags).
//   welcome: `driver_nonce` (the hello's), `server_nonce`, and what a state carries.
struct Packet {
  PacketKind kind = PacketKind::Heartbeat;
  std::uint64_t session = 0;   // the session's id (udp_auth.hpp); 0 in a hello
  std::uint64_t sequence = 0;  // per session, sender and kind; commands: strictly increasing
  double sender_time = 0.0;    // seconds on the sender's steady clock
  std::uint32_t joints = 0;
  std::vector<double> positions;
  std::vector<double> velocities;
  std::uint64_t guard_sequence = 0;  // command: the guard sequence of the command it samples
  std::uint32_t flags = 0;           // command only: kCommandHold (a state's flags are status.flags)
  ControllerStatus status;           // state and welcome
  Nonce driver_nonce{};              // hello and welcome
  Nonce server_nonce{};              // welcome
};

// Why decode() refused a packet, in the order it checks.
enum class PacketError : std::uint8_t {
  None,
  TooShort,        // fewer bytes than a header, a checksum and a tag
  BadMagic,        // not "SSMC"
  BadVersion,      // another protocol version
  UnknownKind,     // a kind this version does not define
  TooManyJoints,   // joint count above kMaxJoints
  LengthMismatch,  // the length does not match the kind and joint count (truncated or padded)
  BadChecksum,     // CRC-32 mismatch (corrupted)
  NonFinite,       // a NaN or infinite value (sender time, a position or a velocity)
};

// Stable names for counters and JSON keys: "too_short", "bad_magic", "bad_version",
// "unknown_kind", "too_many_joints", "length_mismatch", "bad_checksum", "non_finite" ("ok").
[[nodiscard]] const char* to_string(PacketError error);
// Every refusal reason, for tables of counters.
[[nodiscard]] std::span<const PacketError> all_packet_errors();

struct DecodeResult {
  PacketError error = PacketError::None;
  std::string detail;  // a sentence saying what was wrong (empty when ok)
  Packet packet;       // meaningful only when ok()

  [[nodiscard]] bool ok() const { return error == PacketError::None; }
};

// The exact datagram size of a packet of `kind` with `joints` joints (tag included).
[[nodiscard]] std::size_t packet_size(PacketKind kind, std::uint32_t joints);

// Encodes `packet` into `out` (resized; its capacity is reused), with a zero tag: seal()
// it (udp_auth.hpp) before sending. For command, state and welcome, the joint count is
// positions.size(). Throws selfsim::Error if the velocities of a state or welcome do not
// match its positions or there are more than kMaxJoints joints.
void encode(const Packet& packet, std::vector<std::uint8_t>& out);
[[nodiscard]] std::vector<std::uint8_t> encode(const Packet& packet);

// Decodes one datagram: everything but its tag, which only a receiver that knows the key
// can check (authentic(), udp_auth.hpp). Never throws on bad bytes and never reads outside
// `bytes`.
[[nodiscard]] DecodeResult decode(std::span<const std::uint8_t> bytes);

// zlib's CRC-32 of `bytes` (what the checksum field holds).
[[nodiscard]] std::uint32_t crc32_of(std::span<const std::uint8_t> bytes);

}  // namespace selfsim::motor_system::udp
