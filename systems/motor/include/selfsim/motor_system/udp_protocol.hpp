// The UDP joint-command protocol between a motor driver (actuator.udp_motor) and a motor
// controller (`selfsim motor-server`, or real hardware that speaks it). docs/motor_protocol.md
// has the byte layout.
//
// One packet is one datagram: a fixed little-endian header (magic "SSMC", protocol version,
// packet kind, sequence, sender time, joint count), the values of its kind, and a CRC-32
// (zlib's) over every byte before it. decode() never throws on bad bytes and never reads
// past the buffer: it says exactly why a packet was refused, so a receiver can count
// drops by reason.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace selfsim::motor_system::udp {

inline constexpr std::array<std::uint8_t, 4> kMagic = {'S', 'S', 'M', 'C'};
inline constexpr std::uint16_t kProtocolVersion = 1;
// magic 4 + version 2 + kind 2 + sequence 8 + sender time 8 + joint count 4.
inline constexpr std::size_t kHeaderSize = 28;
inline constexpr std::size_t kChecksumSize = 4;
// Command trailer: guard sequence 8 + flags 4.
inline constexpr std::size_t kCommandTrailerSize = 12;
// State status block: flags 4 + applied sequence 8 + applied guard sequence 8 + six counters 8.
inline constexpr std::size_t kStateStatusSize = 68;
// A joint count above this is refused before any length arithmetic (a state packet for
// it still fits one datagram).
inline constexpr std::uint32_t kMaxJoints = 1024;

enum class PacketKind : std::uint16_t {
  Hello = 1,      // driver -> controller: "are you there?"; answered with a state
  Command = 2,    // driver -> controller: joint positions to apply
  Heartbeat = 3,  // driver -> controller while idle; answered with a state
  State = 4,      // controller -> driver: where the joints are, and the controller's counters
};

// "hello", "command", "heartbeat", "state".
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

  [[nodiscard]] bool holding() const { return (flags & kStateHolding) != 0; }
};

// One decoded (or to-be-encoded) packet. Which fields mean something depends on `kind`:
//   hello, heartbeat: `joints` is the number of joints the sender drives; no values.
//   command: `positions` (joints = positions.size()), `guard_sequence`, `flags`.
//   state: `positions`, `velocities` (same size), `status` (with its flags).
struct Packet {
  PacketKind kind = PacketKind::Heartbeat;
  std::uint64_t sequence = 0;  // per sender and kind; commands: strictly increasing
  double sender_time = 0.0;    // seconds on the sender's steady clock
  std::uint32_t joints = 0;
  std::vector<double> positions;
  std::vector<double> velocities;
  std::uint64_t guard_sequence = 0;  // command: the guard sequence of the command it samples
  std::uint32_t flags = 0;           // command only: kCommandHold (a state's flags are status.flags)
  ControllerStatus status;           // state only
};

// Why decode() refused a packet, in the order it checks.
enum class PacketError : std::uint8_t {
  None,
  TooShort,        // fewer bytes than a header and a checksum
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

// The exact datagram size of a packet of `kind` with `joints` joints.
[[nodiscard]] std::size_t packet_size(PacketKind kind, std::uint32_t joints);

// Encodes `packet` into `out` (resized; its capacity is reused). For command and state,
// the joint count is positions.size(). Throws selfsim::Error if a state's velocities do
// not match its positions or there are more than kMaxJoints joints.
void encode(const Packet& packet, std::vector<std::uint8_t>& out);
[[nodiscard]] std::vector<std::uint8_t> encode(const Packet& packet);

// Decodes one datagram. Never throws on bad bytes and never reads outside `bytes`.
[[nodiscard]] DecodeResult decode(std::span<const std::uint8_t> bytes);

// zlib's CRC-32 of `bytes` (what the checksum field holds).
[[nodiscard]] std::uint32_t crc32_of(std::span<const std::uint8_t> bytes);

}  // namespace selfsim::motor_system::udp
