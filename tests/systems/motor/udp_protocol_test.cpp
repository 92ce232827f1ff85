// The UDP joint-command protocol: the byte layout of docs/motor_protocol.md, round trips of
// every packet kind, and bad bytes (truncated, corrupted, padded, foreign, non-finite,
// random) refused with the exact reason, never a crash or a read past the buffer; a
// corrupted tag (which decode() does not check) fails authentic().
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim::motor_system::udp;
using ::testing::HasSubstr;

namespace {

Packet command(std::vector<double> positions, std::uint64_t sequence = 7) {
  Packet p;
  p.kind = PacketKind::Command;
  p.session = 0x1122334455667788ull;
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
  p.status.unauthenticated = 8;
  p.status.rejected = 9;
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
  const std::size_t at = b.size() - kTagSize - kChecksumSize;
  const std::uint32_t crc = crc32_of(std::span<const std::uint8_t>(b.data(), at));
  write_le(b, at, crc, 4);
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
  ASSERT_EQ(b.size(), kHeaderSize + 2 * 8 + kCommandTrailerSize + kChecksumSize + kTagSize);
  ASSERT_EQ(b.size(), 100u);
  ASSERT_EQ(b.size(), packet_size(PacketKind::Command, 2));
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "SSMC");
  EXPECT_EQ(read_le(b, 4, 2), 2u);                     // protocol version 2
  EXPECT_EQ(read_le(b, 6, 2), 2u);                     // command
  EXPECT_EQ(read_le(b, 8, 8), 0x1122334455667788ull);  // session
  EXPECT_EQ(read_le(b, 16, 8), 0x0102030405060708ull);
  EXPECT_EQ(b[16], 0x08);  // least significant byte first
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 24, 8)), 12.5);
  EXPECT_EQ(read_le(b, 32, 4), 2u);
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 36, 8)), 1.0);
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 44, 8)), -2.0);
  EXPECT_EQ(read_le(b, 52, 8), 41u);           // guard sequence
  EXPECT_EQ(read_le(b, 60, 4), kCommandHold);  // flags
  EXPECT_EQ(read_le(b, 64, 4), crc32_of(std::span<const std::uint8_t>(b.data(), 64)));
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin() + 68, b.end()), std::vector<std::uint8_t>(32, 0));  // not sealed yet
  // seal() writes the tag: HMAC-SHA512-256 of the 68 bytes before it.
  std::vector<std::uint8_t> sealed = b;
  std::array<std::uint8_t, kKeySize> bytes{};
  bytes[0] = 1;
  const Key key(bytes);
  seal(sealed, key);
  EXPECT_TRUE(std::equal(b.begin(), b.begin() + 68, sealed.begin()));
  EXPECT_NE(std::vector<std::uint8_t>(sealed.begin() + 68, sealed.end()), std::vector<std::uint8_t>(32, 0));
  EXPECT_TRUE(authentic(sealed, key));
}

TEST(UdpProtocol, StateLayoutAsDocumented) {
  const std::vector<std::uint8_t> b = encode(state());
  ASSERT_EQ(b.size(), kHeaderSize + 3 * 16 + kStateStatusSize + kChecksumSize + kTagSize);
  EXPECT_EQ(read_le(b, 6, 2), 4u);
  EXPECT_EQ(std::bit_cast<double>(read_le(b, 36 + 3 * 8, 8)), 1.0);  // the first velocity
  const std::size_t status = 36 + 3 * 16;
  EXPECT_EQ(read_le(b, status, 4), kStateHolding | kStateApplied);
  EXPECT_EQ(read_le(b, status + 4, 8), 1000u);   // applied sequence
  EXPECT_EQ(read_le(b, status + 12, 8), 250u);   // applied guard sequence
  EXPECT_EQ(read_le(b, status + 20, 8), 1100u);  // received
  EXPECT_EQ(read_le(b, status + 60, 8), 7u);     // malformed
  EXPECT_EQ(read_le(b, status + 68, 8), 8u);     // unauthenticated
  EXPECT_EQ(read_le(b, status + 76, 8), 9u);     // rejected
  EXPECT_EQ(read_le(b, status + 84, 4), crc32_of(std::span<const std::uint8_t>(b.data(), status + 84)));
}

TEST(UdpProtocol, HandshakeLayoutAsDocumented) {
  Packet hello;
  hello.kind = PacketKind::Hello;
  hello.joints = 63;
  for (std::size_t i = 0; i < kNonceSize; ++i) hello.driver_nonce[i] = static_cast<std::uint8_t>(i + 1);
  const std::vector<std::uint8_t> h = encode(hello);
  ASSERT_EQ(h.size(), kHeaderSize + kNonceSize + kChecksumSize + kTagSize);
  EXPECT_EQ(read_le(h, 6, 2), 1u);
  EXPECT_EQ(h[36], 1u);  // the nonce follows the header
  EXPECT_EQ(h[67], 32u);

  Packet welcome = state();
  welcome.kind = PacketKind::Welcome;
  welcome.driver_nonce = hello.driver_nonce;
  welcome.server_nonce.fill(0xAB);
  const std::vector<std::uint8_t> w = encode(welcome);
  ASSERT_EQ(w.size(), kHeaderSize + 2 * kNonceSize + 3 * 16 + kStateStatusSize + kChecksumSize + kTagSize);
  EXPECT_EQ(read_le(w, 6, 2), 5u);
  EXPECT_EQ(w[36], 1u);                                       // driver nonce
  EXPECT_EQ(w[68], 0xABu);                                    // server nonce
  EXPECT_EQ(std::bit_cast<double>(read_le(w, 100, 8)), 0.1);  // then the state's positions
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
  EXPECT_EQ(s.packet.status.unauthenticated, 8u);
  EXPECT_EQ(s.packet.status.rejected, 9u);
  EXPECT_EQ(c.packet.session, 0x1122334455667788ull);

  for (PacketKind kind : {PacketKind::Hello, PacketKind::Heartbeat}) {
    Packet p;
    p.kind = kind;
    p.session = 5;
    p.sequence = 9;
    p.joints = 63;
    p.driver_nonce.fill(kind == PacketKind::Hello ? 0x5A : 0);
    const std::vector<std::uint8_t> b = encode(p);
    EXPECT_EQ(b.size(), kHeaderSize + (kind == PacketKind::Hello ? kNonceSize : 0) + kChecksumSize + kTagSize);
    const DecodeResult d = decode(b);
    ASSERT_TRUE(d.ok()) << d.detail;
    EXPECT_EQ(d.packet.kind, kind);
    EXPECT_EQ(d.packet.session, 5u);
    EXPECT_EQ(d.packet.joints, 63u);
    EXPECT_EQ(d.packet.driver_nonce, p.driver_nonce);
    EXPECT_TRUE(d.packet.positions.empty());
  }

  Packet welcome = state();
  welcome.kind = PacketKind::Welcome;
  welcome.driver_nonce.fill(1);
  welcome.server_nonce.fill(2);
  const DecodeResult w = decode(encode(welcome));
  ASSERT_TRUE(w.ok()) << w.detail;
  EXPECT_EQ(w.packet.kind, PacketKind::Welcome);
  EXPECT_EQ(w.packet.driver_nonce, welcome.driver_nonce);
  EXPECT_EQ(w.packet.server_nonce, welcome.server_nonce);
  EXPECT_EQ(w.packet.positions, welcome.positions);
  EXPECT_EQ(w.packet.status.applied_sequence, 1000u);
}

TEST(UdpProtocol, EveryTruncationIsRefusedWithItsReason) {
  for (const std::vector<std::uint8_t>& full : {encode(command({1, 2, 3, 4, 5, 6})), encode(state())}) {
    for (std::size_t n = 0; n < full.size(); ++n) {
      const std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
      const DecodeResult d = decode(cut);
      EXPECT_EQ(d.error,
                n < kHeaderSize + kChecksumSize + kTagSize ? PacketError::TooShort : PacketError::LengthMismatch)
          << n << " bytes: " << d.detail;
    }
  }
  const std::vector<std::uint8_t> full = encode(command({1, 2}));
  const DecodeResult d = decode(std::vector<std::uint8_t>(full.begin(), full.end() - 1));
  EXPECT_EQ(d.detail, "a command packet for 2 joints has 100 bytes, this one has 99");
  EXPECT_THAT(decode(std::vector<std::uint8_t>(5, 0)).detail,
              HasSubstr("a packet of 5 bytes is shorter than the 72-byte header, checksum and tag"));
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
  write_le(b, 4, 1, 2);  // version 1: before authentication
  reseal(b);
  const DecodeResult version = decode(b);
  EXPECT_EQ(version.error, PacketError::BadVersion);
  EXPECT_THAT(version.detail, HasSubstr("protocol version 1, this end speaks version 2"));

  b = good;
  write_le(b, 6, 9, 2);  // kind 9
  reseal(b);
  EXPECT_EQ(error_of(b), PacketError::UnknownKind);

  b = good;
  write_le(b, 32, 0xFFFFFFFFu, 4);  // joints: a length computation would overflow a naive reader
  reseal(b);
  EXPECT_EQ(error_of(b), PacketError::TooManyJoints);

  b = good;
  write_le(b, 32, 3, 4);  // claims a joint more than it carries
  reseal(b);
  EXPECT_EQ(error_of(b), PacketError::LengthMismatch);
}

TEST(UdpProtocol, AnyCorruptedByteIsCaught) {
  std::array<std::uint8_t, kKeySize> bytes{};
  bytes.fill(7);
  const Key key(bytes);
  const std::vector<std::uint8_t> good = encode_sealed(state(), key);
  ASSERT_TRUE(decode(good).ok());
  ASSERT_TRUE(authentic(good, key));
  const std::size_t tag = good.size() - kTagSize;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (std::uint8_t flip : {std::uint8_t{0x01}, std::uint8_t{0x80}}) {
      std::vector<std::uint8_t> b = good;
      b[i] ^= flip;
      EXPECT_FALSE(authentic(b, key)) << "byte " << i;
      const DecodeResult d = decode(b);
      if (i >= tag) {  // the tag: only authentic() tells
        EXPECT_TRUE(d.ok()) << "byte " << i;
        continue;
      }
      EXPECT_FALSE(d.ok()) << "byte " << i;
      if ((i >= 8 && i < 32) || i >= 36) {  // session, sequence, time, values and CRC: only the checksum tells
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
  // Mutations of a valid packet: one to four random bytes changed; what still decodes (a
  // changed tag) is not authentic.
  std::array<std::uint8_t, kKeySize> bytes{};
  bytes.fill(3);
  const Key key(bytes);
  const std::vector<std::uint8_t> good = encode_sealed(command({0.1, 0.2, 0.3, 0.4}), key);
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
      EXPECT_FALSE(decode(b).ok() && authentic(b, key));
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
