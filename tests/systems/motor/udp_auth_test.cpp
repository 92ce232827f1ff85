// The motor link's authentication (udp_auth.hpp): key files (a new one is 0600 and never
// overwrites, a wrong size, a bad digit or wide permissions are clear errors), sealing and
// checking tags, and the driver's end of the handshake (a welcome under another key, to
// another hello or with a session id the nonces do not give is not accepted).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "../../support/files.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim::motor_system::udp;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

fs::path scratch() { return selfsim::test_support::scratch_dir("udp_auth"); }

// A file with `text` and permissions `mode`.
fs::path file_with(const std::string& name, const std::string& text, fs::perms mode) {
  const fs::path path = scratch() / name;
  fs::remove(path);
  std::ofstream(path) << text;
  fs::permissions(path, mode);
  return path;
}

std::string load_error(const fs::path& path) {
  try {
    (void)Key::load(path.string());
  } catch (const selfsim::Error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kHex = "00112233445566778899aabbccddeeff00112233445566778899AABBCCDDEEFF";
constexpr fs::perms kOwnerOnly = fs::perms::owner_read | fs::perms::owner_write;

}  // namespace

TEST(UdpAuth, NewKeyFileIsOwnerOnlyAndNeverOverwritten) {
  const fs::path path = scratch() / "new.key";
  fs::remove(path);
  write_new_key_file(path.string());
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const std::string text = selfsim::test_support::read_text(path);
  EXPECT_THAT(text, HasSubstr("# selfsim motor link key"));
  const Key key = Key::load(path.string());
  EXPECT_EQ(key_file_text(key), text);

  try {
    write_new_key_file(path.string());
    FAIL() << "overwrote a key file";
  } catch (const selfsim::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("refusing to overwrite '" + path.string() + "'"));
  }
  EXPECT_EQ(selfsim::test_support::read_text(path), text);  // unchanged

  // Two new keys differ.
  const fs::path other = scratch() / "other.key";
  fs::remove(other);
  write_new_key_file(other.string());
  const Key second = Key::load(other.string());
  EXPECT_FALSE(std::equal(key.bytes().begin(), key.bytes().end(), second.bytes().begin()));
}

TEST(UdpAuth, KeyFileFormat) {
  const fs::path good = file_with("good.key", "# a comment\n\n  " + kHex + "  \r\n# another\n", kOwnerOnly);
  const Key key = Key::load(good.string());
  EXPECT_EQ(key.bytes()[0], 0x00);
  EXPECT_EQ(key.bytes()[1], 0x11);
  EXPECT_EQ(key.bytes()[31], 0xFF);
  // What key_file_text writes, parse reads.
  const Key again = Key::parse(key_file_text(key), "text");
  EXPECT_TRUE(std::equal(key.bytes().begin(), key.bytes().end(), again.bytes().begin()));
  EXPECT_EQ(Key::load(file_with("readonly.key", kHex + "\n", fs::perms::owner_read).string()).bytes()[2], 0x22);
}

TEST(UdpAuth, BadKeyFilesSayWhatIsWrong) {
  EXPECT_THAT(load_error(file_with("short.key", "# key\n" + kHex.substr(2) + "\n", kOwnerOnly)),
              HasSubstr("short.key' line 2: expected 64 hexadecimal digits (a 32-byte key), found 62 characters"));
  EXPECT_THAT(load_error(file_with("long.key", kHex + "00\n", kOwnerOnly)), HasSubstr("found 66 characters"));
  std::string bad = kHex;
  bad[4] = 'g';
  EXPECT_THAT(load_error(file_with("digit.key", bad + "\n", kOwnerOnly)),
              HasSubstr("line 1, column 5: 'g' is not a hexadecimal digit"));
  EXPECT_THAT(load_error(file_with("two.key", kHex + "\n" + kHex + "\n", kOwnerOnly)),
              HasSubstr("line 2: a second key line"));
  EXPECT_THAT(load_error(file_with("empty.key", "# nothing\n", kOwnerOnly)), HasSubstr("holds no key"));
  const fs::path wide = file_with("wide.key", kHex + "\n", kOwnerOnly | fs::perms::group_read | fs::perms::others_read);
  EXPECT_THAT(load_error(wide), HasSubstr("wide.key' has permissions 0644, wider than 0600"));
  EXPECT_THAT(load_error(wide), HasSubstr("chmod 600"));
  EXPECT_THAT(load_error(file_with("group.key", kHex + "\n", kOwnerOnly | fs::perms::group_write)),
              HasSubstr("has permissions 0620, wider than 0600"));
  EXPECT_THAT(load_error(scratch() / "missing.key"),
              HasSubstr("missing.key': No such file or directory (make one with `selfsim motor-server --new-key"));
  EXPECT_THAT(load_error(scratch()), HasSubstr("is not a regular file"));
}

TEST(UdpAuth, SealedDatagramsVerifyOnlyUnderTheirKey) {
  const Key a = Key::generate();
  const Key b = Key::generate();
  Packet p;
  p.kind = PacketKind::Heartbeat;
  p.session = 9;
  p.sequence = 3;
  const std::vector<std::uint8_t> sealed = encode_sealed(p, a);
  EXPECT_TRUE(authentic(sealed, a));
  EXPECT_FALSE(authentic(sealed, b));
  EXPECT_FALSE(authentic(encode(p), a));  // unsealed: a zero tag
  EXPECT_FALSE(authentic(std::vector<std::uint8_t>(10, 0), a));
  std::vector<std::uint8_t> tiny(5, 0);
  EXPECT_THROW(seal(tiny, a), selfsim::Error);
}

TEST(UdpAuth, SessionsDependOnBothNoncesAndTheKey) {
  const Key key = Key::generate();
  const Nonce d = random_nonce();
  const Nonce s = random_nonce();
  EXPECT_NE(d, s);
  const Session one = derive_session(key, d, s);
  const Session same = derive_session(key, d, s);
  EXPECT_EQ(one.id, same.id);
  EXPECT_NE(one.id, 0u);
  EXPECT_TRUE(std::equal(one.key.bytes().begin(), one.key.bytes().end(), same.key.bytes().begin()));
  EXPECT_NE(derive_session(key, d, random_nonce()).id, one.id);
  EXPECT_NE(derive_session(key, random_nonce(), s).id, one.id);
  EXPECT_NE(derive_session(Key::generate(), d, s).id, one.id);
  // The session key is not the link key.
  EXPECT_FALSE(std::equal(one.key.bytes().begin(), one.key.bytes().end(), key.bytes().begin()));
}

TEST(UdpAuth, TheDriversHandshakeAcceptsOnlyTheWelcomeToItsHello) {
  const Key key = Key::generate();
  const Handshake handshake(key);
  const DecodeResult hello = decode(handshake.hello(3, 1, 0.5));
  ASSERT_TRUE(hello.ok()) << hello.detail;
  EXPECT_EQ(hello.packet.kind, PacketKind::Hello);
  EXPECT_EQ(hello.packet.session, 0u);
  EXPECT_EQ(hello.packet.driver_nonce, handshake.nonce());
  EXPECT_TRUE(authentic(handshake.hello(3, 1, 0.5), key));

  // The controller's answer.
  auto welcome_for = [&](const Nonce& driver, const Key& sealed_with, std::uint64_t session_offset = 0) {
    Packet w;
    w.kind = PacketKind::Welcome;
    w.driver_nonce = driver;
    w.server_nonce = random_nonce();
    w.session = derive_session(key, driver, w.server_nonce).id + session_offset;
    w.positions = {0.0, 0.1, 0.2};
    w.velocities = {0.0, 0.0, 0.0};
    const std::vector<std::uint8_t> bytes = encode_sealed(w, sealed_with);
    return std::make_pair(bytes, decode(bytes).packet);
  };
  const auto [good, good_packet] = welcome_for(handshake.nonce(), key);
  const Handshake::Result accepted = handshake.accept(good, good_packet);
  ASSERT_EQ(accepted.outcome, Handshake::Outcome::Accepted);
  EXPECT_EQ(accepted.session.id, good_packet.session);
  const Session server_side = derive_session(key, handshake.nonce(), good_packet.server_nonce);
  EXPECT_TRUE(
      std::equal(server_side.key.bytes().begin(), server_side.key.bytes().end(), accepted.session.key.bytes().begin()));

  const auto [forged, forged_packet] = welcome_for(handshake.nonce(), Key::generate());
  EXPECT_EQ(handshake.accept(forged, forged_packet).outcome, Handshake::Outcome::BadTag);
  const auto [other, other_packet] = welcome_for(random_nonce(), key);
  EXPECT_EQ(handshake.accept(other, other_packet).outcome, Handshake::Outcome::OtherHello);
  const auto [wrong, wrong_packet] = welcome_for(handshake.nonce(), key, 1);
  EXPECT_EQ(handshake.accept(wrong, wrong_packet).outcome, Handshake::Outcome::WrongSession);
  EXPECT_EQ(handshake.accept(good, hello.packet).outcome, Handshake::Outcome::NotAWelcome);
}
