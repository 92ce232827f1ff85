// The UDP joint-command protocol: the byte layout of docs/motor_protocol.md, round trips of
// every packet kind, and bad bytes (truncated, corrupted, padded, foreign, non-finite,
// random) refused with the exact reason, never a crash or a read past the buffer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim::motor_system::udp;
using ::testing::HasSubstr;

namespace {

Packet command(std::vector<double> positions, std::uint64_t sequence = 7) {
  Packet p;
  p.kind = PacketKind::Command;
  p.sequence = sequence;
  p.sender_time = 12.5;
  p.positions = std::move(positions);
  p.guard_sequence = 41;
  p.flags = kCommandHold;
  return p;
}

Packet state() {
  Packet p;
  p.kind = PacketKind::State;
  p.sequence = 3;
  p.sender_time = 99.25;
  p.positions = {0.1, -0.2, 0.3};
  p.velocities = {1.0, 0.0, -1.5};
  p.status.flags = kStateHolding | kStateApplied;
  p.status.applied_sequence = 1000;
  p.status.applied_guard_sequence = 250;
  p.status.received = 1100;
  p.status.applied = 990;
  p.status.stale = 4;
  p.status.duplicates = 5;
  p.status.gaps = 6;
  p.status.malformed = 7;
  return p;
}

std::uint64_t read_le(const std::vector<std::uint8_t>& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}

void write_le(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Recomputes the checksum after a deliberate edit, so the edit itself is what decode sees.
void reseal(std::vector<std::uint8_t>& b) {
  const std::uint32_t crc = crc32_of(std::span<const std::uint8_t>(b.data(), b.size() - 4));
  write_le(b, b.size() - 4, crc, 4);
}

PacketError error_of(const std::vector<std::uint8_t>& b) { return decode(b).error; }

}  // namespace

TEST(UdpProtocol, ChecksumIsZlibCrc32) {
  const std::string check = "123456789";
  EXPECT_EQ(crc32_of(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
            0xCBF43926u);  // the CRC-32 check value
}

TEST(UdpProtocol, CommandLayoutIsLittleEndianAsDocumented) {
  const std::vector<std::uint8_t> b = encode(command({1.0, -2.0}, 0x0102030405060708ull));
  ASSERT_EQ(b.size(), kHeaderSize + 2 * 8 + kCommandTrailerSize + kChecksumSize);
  ASSERT_EQ(b.size(), packet_size(PacketKind::Command, 2));
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "SSMC");
  EXPECT_EQ(read_le(b, 4, 2), kProtocolVersion);
  EXPECT_EQ(read_le(b, 6, 2), 2u);  // command
  EXPECT_EQ(read_le(b, 8, 8), 0x0102030405060708ull);
  EXPECT_EQ(b[8], 0x08);  // least significant byte first
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 16, 8)), 12.5);
  EXPECT_EQ(read_le(b, 24, 4), 2u);
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 28, 8)), 1.0);
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 36, 8)), -2.0);
  EXPECT_EQ(read_le(b, 44, 8), 41u);           // guard sequence
  EXPECT_EQ(read_le(b, 52, 4), kCommandHold);  // flags
  EXPECT_EQ(read_le(b, 56, 4), crc32_of(std::span<const std::uint8_t>(b.data(), 56)));
}

TEST(UdpProtocol, StateLayoutAsDocumented) {
  const std::vector<std::uint8_t> b = encode(state());
  ASSERT_EQ(b.size(), kHeaderSize + 3 * 16 + kStateStatusSize + kChecksumSize);
  EXPECT_EQ(read_le(b, 6, 2), 4u);
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 28 + 3 * 8, 8)), 1.0);  // the first velocity
  const std::size_t status = 28 + 3 * 16;
  EXPECT_EQ(read_le(b, status, 4), kStateHolding | kStateApplied);
  EXPECT_EQ(read_le(b, status + 4, 8), 1000u);   // applied sequence
  EXPECT_EQ(read_le(b, status + 12, 8), 250u);   // applied guard sequence
  EXPECT_EQ(read_le(b, status + 20, 8), 1100u);  // received
  EXPECT_EQ(read_le(b, status + 60, 8), 7u);     // malformed
}

TEST(UdpProtocol, EveryKindRoundTrips) {
  const DecodeResult c = decode(encode(command({0.5, std::numeric_limits<double>::denorm_min(), -1e300})));
  ASSERT_TRUE(c.ok()) << c.detail;
  EXPECT_EQ(c.packet.kind, PacketKind::Command);
  EXPECT_EQ(c.packet.sequence, 7u);
  EXPECT_EQ(c.packet.sender_time, 12.5);
  EXPECT_EQ(c.packet.joints, 3u);
  EXPECT_EQ(c.packet.positions, (std::vector<double>{0.5, std::numeric_limits<double>::denorm_min(), -1e300}));
  EXPECT_EQ(c.packet.guard_sequence, 41u);
  EXPECT_EQ(c.packet.flags, kCommandHold);

  const Packet original = state();
  const DecodeResult s = decode(encode(original));
  ASSERT_TRUE(s.ok()) << s.detail;
  EXPECT_EQ(s.packet.positions, original.positions);
  EXPECT_EQ(s.packet.velocities, original.velocities);
  EXPECT_TRUE(s.packet.status.holding());
  EXPECT_EQ(s.packet.status.applied_sequence, 1000u);
  EXPECT_EQ(s.packet.status.applied_guard_sequence, 250u);
  EXPECT_EQ(s.packet.status.received, 1100u);
  EXPECT_EQ(s.packet.status.applied, 990u);
  EXPECT_EQ(s.packet.status.stale, 4u);
  EXPECT_EQ(s.packet.status.duplicates, 5u);
  EXPECT_EQ(s.packet.status.gaps, 6u);
  EXPECT_EQ(s.packet.status.malformed, 7u);

  for (PacketKind kind : {PacketKind::Hello, PacketKind::Heartbeat}) {
    Packet p;
    p.kind = kind;
    p.sequence = 9;
    p.joints = 63;
    const std::vector<std::uint8_t> b = encode(p);
    EXPECT_EQ(b.size(), kHeaderSize + kChecksumSize);
    const DecodeResult d = decode(b);
    ASSERT_TRUE(d.ok()) << d.detail;
    EXPECT_EQ(d.packet.kind, kind);
    EXPECT_EQ(d.packet.joints, 63u);
    EXPECT_TRUE(d.packet.positions.empty());
  }
}

TEST(UdpProtocol, EveryTruncationIsRefusedWithItsReason) {
  for (const std::vector<std::uint8_t>& full : {encode(command({1, 2, 3, 4, 5, 6})), encode(state())}) {
    for (std::size_t n = 0; n < full.size(); ++n) {
      const std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
      const DecodeResult d = decode(cut);
      EXPECT_EQ(d.error, n < kHeaderSize + kChecksumSize ? PacketError::TooShort : PacketError::LengthMismatch)
          << n << " bytes: " << d.detail;
    }
  }
  const std::vector<std::uint8_t> full = encode(command({1, 2}));
  const DecodeResult d = decode(std::vector<std::uint8_t>(full.begin(), full.end() - 1));
  EXPECT_EQ(d.detail, "a command packet for 2 joints has 60 bytes, this one has 59");
  EXPECT_THAT(decode(std::vector<std::uint8_t>(5, 0)).detail,
              HasSubstr("a packet of 5 bytes is shorter than the 32-byte header and checksum"));
}

TEST(UdpProtocol, PaddingIsALengthMismatch) {
  std::vector<std::uint8_t> b = encode(command({1, 2}));
  b.push_back(0);
  EXPECT_EQ(error_of(b), PacketError::LengthMismatch);
}

TEST(UdpProtocol, ForeignAndFutureHeadersAreRefused) {
  const std::vector<std::uint8_t> good = encode(command({1, 2}));
  std::vector<std::uint8_t> b = good;
  b[0] = 'X';
  EXPECT_EQ(error_of(b), PacketError::BadMagic);

  b = good;
  write_le(b, 4, 2, 2);  // version 2
  reseal(b);
  const DecodeResult version = decode(b);
  EXPECT_EQ(version.error, PacketError::BadVersion);
  EXPECT_THAT(version.detail, HasSubstr("protocol version 2, this end speaks version 1"));

  b = good;
  write_le(b, 6, 9, 2);  // kind 9
  reseal(b);
  EXPECT_EQ(error_of(b), PacketError::UnknownKind);

  b = good;
  write_le(b, 24, 0xFFFFFFFFu, 4);  // joints: a length computation would overflow a naive reader
  reseal(b);
  EXPECT_EQ(error_of(b), PacketError::TooManyJoints);

  b = good;
  write_le(b, 24, 3, 4);  // claims a joint more than it carries
  reseal(b);
  EXPECT_EQ(error_of(b), PacketError::LengthMismatch);
}

TEST(UdpProtocol, AnyCorruptedByteIsCaught) {
  const std::vector<std::uint8_t> good = encode(state());
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (std::uint8_t flip : {std::uint8_t{0x01}, std::uint8_t{0x80}}) {
      std::vector<std::uint8_t> b = good;
      b[i] ^= flip;
      const DecodeResult d = decode(b);
      EXPECT_FALSE(d.ok()) << "byte " << i;
      if ((i >= 8 && i < 24) || i >= 28) {  // sequence, time, values and CRC: only the checksum tells
        EXPECT_EQ(d.error, PacketError::BadChecksum) << "byte " << i;
      }
    }
  }
}

TEST(UdpProtocol, NonFiniteValuesAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const DecodeResult c = decode(encode(command({0.0, nan})));
  EXPECT_EQ(c.error, PacketError::NonFinite);
  EXPECT_EQ(c.detail, "the command's position 1 is not finite");

  Packet s = state();
  s.velocities[2] = -inf;
  const DecodeResult sv = decode(encode(s));
  EXPECT_EQ(sv.error, PacketError::NonFinite);
  EXPECT_EQ(sv.detail, "the state's velocity 2 is not finite");

  Packet t = command({1.0});
  t.sender_time = inf;
  EXPECT_EQ(decode(encode(t)).error, PacketError::NonFinite);
}

TEST(UdpProtocol, RandomBytesNeverDecodeNorCrash) {
  std::mt19937_64 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> length(0, 2000);
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> b(length(rng));
    for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
    if (i % 2 == 0 && b.size() >= 8) std::copy(kMagic.begin(), kMagic.end(), b.begin());  // get past the magic
    if (i % 4 == 0 && b.size() >= 8) write_le(b, 4, kProtocolVersion, 2);
    EXPECT_FALSE(decode(b).ok());
  }
  // Mutations of a valid packet: one to four random bytes changed.
  const std::vector<std::uint8_t> good = encode(command({0.1, 0.2, 0.3, 0.4}));
  std::uniform_int_distribution<std::size_t> at(0, good.size() - 1);
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> b = good;
    const int edits = 1 + i % 4;
    bool changed = false;
    for (int e = 0; e < edits; ++e) {
      const std::size_t k = at(rng);
      const auto v = static_cast<std::uint8_t>(byte(rng));
      changed |= b[k] != v;
      b[k] = v;
    }
    if (changed && b != good) {
      EXPECT_FALSE(decode(b).ok());
    }
  }
}

TEST(UdpProtocol, EncodeRefusesInconsistentPackets) {
  Packet s = state();
  s.velocities.pop_back();
  EXPECT_THROW((void)encode(s), selfsim::Error);
  Packet big = command(std::vector<double>(kMaxJoints + 1, 0.0));
  EXPECT_THROW((void)encode(big), selfsim::Error);
}

TEST(UdpProtocol, ReasonsHaveStableNames) {
  std::vector<std::string> names;
  for (PacketError e : all_packet_errors()) names.push_back(to_string(e));
  EXPECT_THAT(names, ::testing::ElementsAre("too_short", "bad_magic", "bad_version", "unknown_kind", "too_many_joints",
                                            "length_mismatch", "bad_checksum", "non_finite"));
}
