// ARCOS packets against byte sequences worked by hand from the protocol description
// (docs/arcos.md, "Wire format"): header FA FB, count, payload, checksum of big-endian pairs.
#include "sim/arcos/packet.hpp"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "sim/arcos/commands.hpp"
#include "sim/arcos/sip.hpp"

namespace twistbench::arcos {
namespace {

using B = Bytes;

TEST(PacketTest, EncodesCommandsAsWorkedByHand) {
  // one payload byte: the odd byte XORed into a zero sum
  EXPECT_EQ(EncodeCommand(kSync0), (B{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
  EXPECT_EQ(EncodeCommand(kOpen), (B{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
  // ENABLE 1: 0x043B + 0x0100 = 0x053B
  EXPECT_EQ(EncodeIntCommand(kEnable, 1),
            (B{0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
  // VEL 300 = 0x012C, little-endian: 0x0B3B + 0x2C01 = 0x373C
  EXPECT_EQ(EncodeIntCommand(kVel, 300), (B{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0x2C, 0x01, 0x37, 0x3C}));
  // RVEL -10: 0x1B and |-10|: 0x151B + 0x0A00 = 0x1F1B
  EXPECT_EQ(EncodeIntCommand(kRVel, -10),
            (B{0xFA, 0xFB, 0x06, 0x15, 0x1B, 0x0A, 0x00, 0x1F, 0x1B}));
  // a string "hi" (odd payload): 0x0F2B + 0x0268 = 0x1193, then ^ 0x69 = 0x11FA
  EXPECT_EQ(EncodeStringCommand(15, "hi"),
            (B{0xFA, 0xFB, 0x07, 0x0F, 0x2B, 0x02, 0x68, 0x69, 0x11, 0xFA}));
}

TEST(PacketTest, ChecksumWrapsModulo16Bits) {
  // 0xFFFF + 0x0002 = 0x10001 -> 0x0001
  const B payload = {0xFF, 0xFF, 0x00, 0x02};
  EXPECT_EQ(Checksum(payload), 0x0001);
}

TEST(PacketTest, DecodesIntAndStringArguments) {
  const B vel = EncodeIntCommand(kVel, -1234);
  const auto c = DecodeCommand(std::span(vel).subspan(3, vel.size() - 5));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->number, kVel);
  EXPECT_EQ(c->arg, Command::Arg::kInt);
  EXPECT_EQ(c->value, -1234);
  const B say = EncodeStringCommand(15, "hello");
  const auto s = DecodeCommand(std::span(say).subspan(3, say.size() - 5));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->arg, Command::Arg::kString);
  EXPECT_EQ(s->text, "hello");
  const B bad = {kVel, 0x3B, 0x01};  // int argument one byte short
  EXPECT_EQ(DecodeCommand(bad)->arg, Command::Arg::kMalformed);
}

TEST(PacketReceiverTest, ReassemblesPacketsSplitAtEveryByte) {
  B stream;
  for (int v : {0, 1, 300, -300, 32767}) {
    const B p = EncodeIntCommand(kVel, v);
    stream.insert(stream.end(), p.begin(), p.end());
  }
  PacketReceiver r;
  std::vector<int> got;
  for (std::uint8_t b : stream) {
    r.Feed(std::span(&b, 1));
    while (auto p = r.Next()) got.push_back(DecodeCommand(*p)->value);
  }
  EXPECT_EQ(got, (std::vector<int>{0, 1, 300, -300, 32767}));
  EXPECT_EQ(r.stats().packets, 5);
  EXPECT_EQ(r.stats().skipped_bytes, 0);
}

TEST(PacketReceiverTest, DropsAndCountsBadPacketsThenParsesAGoodOne) {
  B stream = {0x01, 0x02, 0x03};  // 3 random bytes
  B bad_sum = EncodeIntCommand(kVel, 100);
  bad_sum.back() ^= 0xFF;                  // checksum broken
  B bad_count = {0xFA, 0xFB, 0x01, 0x00};  // count below 3
  B cut = EncodeIntCommand(kVel, 200);
  cut.resize(cut.size() - 3);  // truncated, the next packet follows
  const B good = EncodeIntCommand(kVel, 321);
  for (const B* part : std::initializer_list<const B*>{&bad_sum, &bad_count, &cut, &good}) {
    stream.insert(stream.end(), part->begin(), part->end());
  }
  PacketReceiver r;
  r.Feed(stream);
  std::vector<int> got;
  while (auto p = r.Next()) got.push_back(DecodeCommand(*p)->value);
  EXPECT_EQ(got, std::vector<int>{321});
  EXPECT_EQ(r.stats().bad_checksums, 1);
  EXPECT_EQ(r.stats().bad_counts, 1);
  EXPECT_EQ(r.stats().truncated, 1);
  EXPECT_GE(r.stats().skipped_bytes, 3);
}

TEST(PacketReceiverTest, RandomBytesNeverDesynchroniseForGood) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 300);
  PacketReceiver r;
  std::vector<bool> seen(2000, false);
  const auto drain = [&] {
    while (auto q = r.Next()) {
      const auto c = DecodeCommand(*q);
      if (c && c->number == kVel && c->arg == Command::Arg::kInt && c->value >= 0 &&
          c->value < 2000) {
        seen[static_cast<std::size_t>(c->value)] = true;
      }
    }
  };
  // bounded: 2000 rounds of noise, each followed by one good packet
  for (int round = 0; round < 2000; ++round) {
    B noise(static_cast<std::size_t>(len(rng)));
    for (auto& b : noise) {
      b = static_cast<std::uint8_t>(byte(rng));
      if (b == kVel) b = 0;  // the noise never forges the packets looked for
    }
    r.Feed(noise);
    drain();
    r.Feed(EncodeIntCommand(kVel, round));
    drain();
  }
  // a pending claim of noise covers at most 255 bytes: zeros (never a header) settle it
  r.Feed(B(300, 0));
  drain();
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), 2000);
  EXPECT_GT(r.stats().bad_checksums + r.stats().truncated, 0);
  EXPECT_GT(r.stats().skipped_bytes, 0);
}

TEST(SipTest, RoundTripsAndWraps15BitPositions) {
  Sip sip;
  sip.moving = true;
  sip.x_mm = -5;  // goes on the wire as 32763
  sip.y_mm = 40000;
  sip.theta = -1024;
  sip.left_mm_s = -250;
  sip.right_mm_s = 250;
  sip.rot_vel_ddeg_s = 873;
  sip.flags = 1;
  const B payload = BuildSipPayload(sip);
  EXPECT_EQ(payload[0], kSipMoving);
  const auto back = ParseSipPayload(payload);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->x_mm, 32763);
  EXPECT_EQ(back->y_mm, 40000 & 0x7FFF);
  EXPECT_EQ(back->theta, -1024);
  EXPECT_EQ(back->left_mm_s, -250);
  EXPECT_EQ(back->right_mm_s, 250);
  EXPECT_EQ(back->rot_vel_ddeg_s, 873);
  EXPECT_EQ(back->flags, 1);
  EXPECT_EQ(Wrap15Delta(32760, 5), 13);   // forward across the wrap
  EXPECT_EQ(Wrap15Delta(5, 32760), -13);  // backward across it
  EXPECT_FALSE(ParseSipPayload(B{kSipMoving, 0x01}));
}

}  // namespace
}  // namespace twistbench::arcos
