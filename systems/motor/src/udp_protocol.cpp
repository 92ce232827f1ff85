#include "selfsim/motor_system/udp_protocol.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "selfsim/util/error.hpp"

namespace selfsim::motor_system::udp {

namespace {

// Little-endian writer into a buffer sized beforehand.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }
  void bytes(std::span<const std::uint8_t> b) {
    std::memcpy(out_.data() + at_, b.data(), b.size());
    at_ += b.size();
  }
  [[nodiscard]] std::size_t at() const { return at_; }

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_[at_++] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::vector<std::uint8_t>& out_;
  std::size_t at_ = 0;
};

// Little-endian reader; the caller has checked the length, so reads stay inside `in`.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  double f64() { return std::bit_cast<double>(get(8)); }
  void skip(std::size_t n) { at_ += n; }
  void bytes(std::span<std::uint8_t> out) {
    std::memcpy(out.data(), in_.data() + at_, out.size());
    at_ += out.size();
  }

 private:
  std::uint64_t get(int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(in_[at_++]) << (8 * i);
    return v;
  }
  std::span<const std::uint8_t> in_;
  std::size_t at_ = 0;
};

std::size_t values_size(PacketKind kind, std::uint32_t joints) {
  const std::size_t n = joints;
  switch (kind) {
    case PacketKind::Hello:
      return kNonceSize;
    case PacketKind::Heartbeat:
      return 0;
    case PacketKind::Command:
      return 8 * n + kCommandTrailerSize;
    case PacketKind::State:
      return 16 * n + kStateStatusSize;
    case PacketKind::Welcome:
      return 2 * kNonceSize + 16 * n + kStateStatusSize;
  }
  return 0;
}

bool known_kind(std::uint16_t kind) { return kind >= 1 && kind <= 5; }

bool carries_state(PacketKind kind) { return kind == PacketKind::State || kind == PacketKind::Welcome; }

DecodeResult refuse(PacketError error, std::string detail) {
  DecodeResult r;
  r.error = error;
  r.detail = std::move(detail);
  return r;
}

}  // namespace

const char* to_string(PacketKind kind) {
  switch (kind) {
    case PacketKind::Hello:
      return "hello";
    case PacketKind::Command:
      return "command";
    case PacketKind::Heartbeat:
      return "heartbeat";
    case PacketKind::State:
      return "state";
    case PacketKind::Welcome:
      return "welcome";
  }
  return "unknown";
}

const char* to_string(PacketError error) {
  switch (error) {
    case PacketError::None:
      return "ok";
    case PacketError::TooShort:
      return "too_short";
    case PacketError::BadMagic:
      return "bad_magic";
    case PacketError::BadVersion:
      return "bad_version";
    case PacketError::UnknownKind:
      return "unknown_kind";
    case PacketError::TooManyJoints:
      return "too_many_joints";
    case PacketError::LengthMismatch:
      return "length_mismatch";
    case PacketError::BadChecksum:
      return "bad_checksum";
    case PacketError::NonFinite:
      return "non_finite";
  }
  return "unknown";
}

std::span<const PacketError> all_packet_errors() {
  static constexpr std::array<PacketError, 8> kAll = {
      PacketError::TooShort,      PacketError::BadMagic,       PacketError::BadVersion,  PacketError::UnknownKind,
      PacketError::TooManyJoints, PacketError::LengthMismatch, PacketError::BadChecksum, PacketError::NonFinite};
  return kAll;
}

std::size_t packet_size(PacketKind kind, std::uint32_t joints) {
  return kHeaderSize + values_size(kind, joints) + kChecksumSize + kTagSize;
}

std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  // zlib takes a uInt length; datagrams are far below its range, but stay correct anyway.
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, std::numeric_limits<uInt>::max());
    crc = ::crc32(crc, bytes.data() + at, static_cast<uInt>(n));
    at += n;
  }
  return static_cast<std::uint32_t>(crc);
}

void encode(const Packet& packet, std::vector<std::uint8_t>& out) {
  const bool has_values = packet.kind == PacketKind::Command || carries_state(packet.kind);
  const std::size_t count = has_values ? packet.positions.size() : packet.joints;
  if (count > kMaxJoints) {
    throw Error("a " + std::string(to_string(packet.kind)) + " packet for " + std::to_string(count) +
                " joints exceeds the protocol's limit of " + std::to_string(kMaxJoints));
  }
  if (carries_state(packet.kind) && packet.velocities.size() != packet.positions.size()) {
    throw Error("a " + std::string(to_string(packet.kind)) + " packet has " + std::to_string(packet.positions.size()) +
                " positions but " + std::to_string(packet.velocities.size()) + " velocities");
  }
  const auto joints = static_cast<std::uint32_t>(count);
  out.resize(packet_size(packet.kind, joints));
  Writer w(out);
  w.bytes(kMagic);
  w.u16(kProtocolVersion);
  w.u16(static_cast<std::uint16_t>(packet.kind));
  w.u64(packet.session);
  w.u64(packet.sequence);
  w.f64(packet.sender_time);
  w.u32(joints);
  if (packet.kind == PacketKind::Hello) {
    w.bytes(packet.driver_nonce);
  } else if (packet.kind == PacketKind::Command) {
    for (double q : packet.positions) w.f64(q);
    w.u64(packet.guard_sequence);
    w.u32(packet.flags);
  } else if (carries_state(packet.kind)) {
    if (packet.kind == PacketKind::Welcome) {
      w.bytes(packet.driver_nonce);
      w.bytes(packet.server_nonce);
    }
    for (double q : packet.positions) w.f64(q);
    for (double v : packet.velocities) w.f64(v);
    const ControllerStatus& s = packet.status;
    w.u32(s.flags);
    w.u64(s.applied_sequence);
    w.u64(s.applied_guard_sequence);
    w.u64(s.received);
    w.u64(s.applied);
    w.u64(s.stale);
    w.u64(s.duplicates);
    w.u64(s.gaps);
    w.u64(s.malformed);
    w.u64(s.unauthenticated);
    w.u64(s.rejected);
  }
  const std::uint32_t crc = crc32_of(std::span<const std::uint8_t>(out.data(), w.at()));
  w.u32(crc);
  std::fill(out.begin() + static_cast<std::ptrdiff_t>(w.at()), out.end(),
            std::uint8_t{0});  // the tag: seal() writes it
}

std::vector<std::uint8_t> encode(const Packet& packet) {
  std::vector<std::uint8_t> out;
  encode(packet, out);
  return out;
}

DecodeResult decode(std::span<const std::uint8_t> bytes) {
  const std::size_t minimum = kHeaderSize + kChecksumSize + kTagSize;
  if (bytes.size() < minimum) {
    return refuse(PacketError::TooShort, "a packet of " + std::to_string(bytes.size()) + " bytes is shorter than the " +
                                             std::to_string(minimum) + "-byte header, checksum and tag");
  }
  if (!std::equal(kMagic.begin(), kMagic.end(), bytes.begin())) {
    return refuse(PacketError::BadMagic, "the packet does not start with the magic \"SSMC\"");
  }
  Reader r(bytes);
  r.skip(kMagic.size());
  const std::uint16_t version = r.u16();
  if (version != kProtocolVersion) {
    return refuse(PacketError::BadVersion, "the packet speaks protocol version " + std::to_string(version) +
                                               ", this end speaks version " + std::to_string(kProtocolVersion));
  }
  const std::uint16_t kind_value = r.u16();
  if (!known_kind(kind_value)) {
    return refuse(PacketError::UnknownKind,
                  "packet kind " + std::to_string(kind_value) +
                      " is not one of hello (1), command (2), heartbeat (3), state (4), welcome (5)");
  }
  const auto kind = static_cast<PacketKind>(kind_value);
  const std::uint64_t session = r.u64();
  const std::uint64_t sequence = r.u64();
  const double sender_time = r.f64();
  const std::uint32_t joints = r.u32();
  if (joints > kMaxJoints) {
    return refuse(PacketError::TooManyJoints, "the packet claims " + std::to_string(joints) +
                                                  " joints, more than the protocol's limit of " +
                                                  std::to_string(kMaxJoints));
  }
  const std::size_t expected = packet_size(kind, joints);
  if (bytes.size() != expected) {
    return refuse(PacketError::LengthMismatch, "a " + std::string(to_string(kind)) + " packet for " +
                                                   std::to_string(joints) + " joints has " + std::to_string(expected) +
                                                   " bytes, this one has " + std::to_string(bytes.size()));
  }
  const std::size_t body = expected - kChecksumSize - kTagSize;
  Reader crc_reader(bytes.subspan(body, kChecksumSize));
  const std::uint32_t stated = crc_reader.u32();
  const std::uint32_t actual = crc32_of(bytes.first(body));
  if (stated != actual) {
    return refuse(PacketError::BadChecksum, "the packet's CRC-32 does not match its contents (corrupted)");
  }

  DecodeResult result;
  Packet& p = result.packet;
  p.kind = kind;
  p.session = session;
  p.sequence = sequence;
  p.sender_time = sender_time;
  p.joints = joints;
  if (!std::isfinite(sender_time)) return refuse(PacketError::NonFinite, "the packet's sender time is not finite");
  auto read_values = [&](std::vector<double>& values, const char* what) -> std::string {
    values.resize(joints);
    std::string problem;
    for (std::uint32_t i = 0; i < joints; ++i) {
      values[i] = r.f64();
      if (problem.empty() && !std::isfinite(values[i])) {
        problem = std::string(what) + " " + std::to_string(i) + " is not finite";
      }
    }
    return problem;
  };
  if (kind == PacketKind::Hello) {
    r.bytes(p.driver_nonce);
  } else if (kind == PacketKind::Command) {
    if (auto problem = read_values(p.positions, "position"); !problem.empty()) {
      return refuse(PacketError::NonFinite, "the command's " + problem);
    }
    p.guard_sequence = r.u64();
    p.flags = r.u32();
  } else if (carries_state(kind)) {
    if (kind == PacketKind::Welcome) {
      r.bytes(p.driver_nonce);
      r.bytes(p.server_nonce);
    }
    const std::string whose = "the " + std::string(to_string(kind)) + "'s ";
    if (auto problem = read_values(p.positions, "position"); !problem.empty()) {
      return refuse(PacketError::NonFinite, whose + problem);
    }
    if (auto problem = read_values(p.velocities, "velocity"); !problem.empty()) {
      return refuse(PacketError::NonFinite, whose + problem);
    }
    ControllerStatus& s = p.status;
    s.flags = r.u32();
    s.applied_sequence = r.u64();
    s.applied_guard_sequence = r.u64();
    s.received = r.u64();
    s.applied = r.u64();
    s.stale = r.u64();
    s.duplicates = r.u64();
    s.gaps = r.u64();
    s.malformed = r.u64();
    s.unauthenticated = r.u64();
    s.rejected = r.u64();
  }
  return result;
}

}  // namespace selfsim::motor_system::udp
