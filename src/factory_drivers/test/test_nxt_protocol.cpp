// NXT telegrams against byte vectors written from the LEGO Bluetooth
// Developer Kit (appendix 2, direct commands), and reply rejection.
#include <gtest/gtest.h>

#include "factory_drivers/nxt_protocol.h"

using namespace factory_drivers::nxt;

namespace
{
std::string errorOf(const std::function<void()>& fn)
{
  try
  {
    fn();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(NxtEncode, PlayTone)
{
  // 440 Hz = 0x01B8, 500 ms = 0x01F4, little-endian.
  EXPECT_EQ(encodePlayTone(440, 500), (Bytes{ 0x00, 0x03, 0xB8, 0x01, 0xF4, 0x01 }));
  EXPECT_EQ(encodePlayTone(14000, 0, false), (Bytes{ 0x80, 0x03, 0xB0, 0x36, 0x00, 0x00 }));
  EXPECT_THROW(encodePlayTone(199, 10), std::invalid_argument);
  EXPECT_NE(errorOf([] { encodePlayTone(20000, 10); }).find("200, 14000"), std::string::npos);
}

TEST(NxtEncode, SetOutputState)
{
  OutputCommand c;
  c.port = PORT_B;
  c.power = -75;  // 0xB5
  c.mode = MODE_MOTOR_ON | MODE_REGULATED;
  c.regulation = REGULATION_MOTOR_SPEED;
  c.turn_ratio = 0;
  c.run_state = RUN_STATE_RUNNING;
  c.tacho_limit = 360;  // 0x00000168
  EXPECT_EQ(encodeSetOutputState(c), (Bytes{ 0x00, 0x04, 0x01, 0xB5, 0x05, 0x01, 0x00, 0x20, 0x68, 0x01, 0x00, 0x00 }));
  c.port = PORT_ALL;
  c.power = 100;
  c.mode = MODE_MOTOR_ON | MODE_BRAKE;
  c.regulation = REGULATION_MOTOR_SYNC;
  c.turn_ratio = -50;  // 0xCE
  c.run_state = RUN_STATE_RAMP_UP;
  c.tacho_limit = 0x12345678;
  EXPECT_EQ(encodeSetOutputState(c, false),
            (Bytes{ 0x80, 0x04, 0xFF, 0x64, 0x03, 0x02, 0xCE, 0x10, 0x78, 0x56, 0x34, 0x12 }));
  EXPECT_EQ(encodeSetOutputState(c).size(), 12u);
}

TEST(NxtEncode, SetOutputStateRejectsBadArguments)
{
  OutputCommand c;
  c.port = 3;
  EXPECT_NE(errorOf([&] { encodeSetOutputState(c); }).find("port 3 is invalid"), std::string::npos);
  c.port = PORT_A;
  c.power = 101;
  EXPECT_NE(errorOf([&] { encodeSetOutputState(c); }).find("power 101"), std::string::npos);
  c.power = 0;
  c.mode = 0x08;
  EXPECT_THROW(encodeSetOutputState(c), std::invalid_argument);
  c.mode = MODE_MOTOR_ON;
  c.regulation = 3;
  EXPECT_THROW(encodeSetOutputState(c), std::invalid_argument);
  c.regulation = REGULATION_IDLE;
  c.run_state = 0x30;
  EXPECT_THROW(encodeSetOutputState(c), std::invalid_argument);
}

TEST(NxtEncode, OtherCommands)
{
  EXPECT_EQ(encodeGetOutputState(PORT_C), (Bytes{ 0x00, 0x06, 0x02 }));
  EXPECT_THROW(encodeGetOutputState(PORT_ALL), std::invalid_argument);
  EXPECT_EQ(encodeResetMotorPosition(PORT_A, true), (Bytes{ 0x00, 0x0A, 0x00, 0x01 }));
  EXPECT_EQ(encodeResetMotorPosition(PORT_B, false, false), (Bytes{ 0x80, 0x0A, 0x01, 0x00 }));
  EXPECT_EQ(encodeGetBatteryLevel(), (Bytes{ 0x00, 0x0B }));
  EXPECT_EQ(encodeStopSoundPlayback(), (Bytes{ 0x00, 0x0C }));
  EXPECT_EQ(encodeKeepAlive(), (Bytes{ 0x00, 0x0D }));
  EXPECT_EQ(encodeKeepAlive(false), (Bytes{ 0x80, 0x0D }));
}

TEST(NxtDecode, StatusReplies)
{
  EXPECT_NO_THROW(decodeStatusReply({ 0x02, 0x03, 0x00 }, PLAY_TONE));
  EXPECT_NO_THROW(decodeStatusReply({ 0x02, 0x04, 0x00 }, SET_OUTPUT_STATE));
  EXPECT_NO_THROW(decodeStatusReply({ 0x02, 0x0A, 0x00 }, RESET_MOTOR_POSITION));
}

TEST(NxtDecode, BatteryAndKeepAlive)
{
  EXPECT_EQ(decodeGetBatteryLevel({ 0x02, 0x0B, 0x00, 0x2C, 0x1F }), 7980);  // 0x1F2C mV
  EXPECT_EQ(decodeKeepAlive({ 0x02, 0x0D, 0x00, 0x60, 0xEA, 0x00, 0x00 }), 60000u);
}

TEST(NxtDecode, GetOutputState)
{
  const Bytes reply{ 0x02, 0x06, 0x00,
                     0x01,                      // port B
                     0x32,                      // power 50
                     0x07,                      // MOTORON | BRAKE | REGULATED
                     0x01,                      // speed regulation
                     0x9C,                      // turn ratio -100
                     0x20,                      // running
                     0x00, 0x00, 0x00, 0x00,    // tacho limit 0
                     0xF6, 0xFF, 0xFF, 0xFF,    // tacho count -10
                     0xD0, 0x02, 0x00, 0x00,    // block tacho count 720
                     0xA0, 0x86, 0x01, 0x00 };  // rotation count 100000
  const OutputState s = decodeGetOutputState(reply);
  EXPECT_EQ(s.port, 1);
  EXPECT_EQ(s.power, 50);
  EXPECT_EQ(s.mode, 0x07);
  EXPECT_EQ(s.regulation, 0x01);
  EXPECT_EQ(s.turn_ratio, -100);
  EXPECT_EQ(s.run_state, 0x20);
  EXPECT_EQ(s.tacho_limit, 0u);
  EXPECT_EQ(s.tacho_count, -10);
  EXPECT_EQ(s.block_tacho_count, 720);
  EXPECT_EQ(s.rotation_count, 100000);
}

TEST(NxtDecode, RejectsShortReplies)
{
  const std::string e = errorOf([] { decodeGetBatteryLevel({ 0x02, 0x0B }); });
  EXPECT_NE(e.find("too short"), std::string::npos) << e;
  EXPECT_THROW(decodeStatusReply({}, KEEP_ALIVE), ProtocolError);
  // Truncated: status success but fewer bytes than a GETOUTPUTSTATE reply.
  const std::string t = errorOf([] { decodeGetOutputState({ 0x02, 0x06, 0x00, 0x01, 0x32, 0x07, 0x01, 0, 0x20, 0 }); });
  EXPECT_NE(t.find("10 bytes, expected 25"), std::string::npos) << t;
  // Padded.
  EXPECT_THROW(decodeGetBatteryLevel({ 0x02, 0x0B, 0x00, 0x2C, 0x1F, 0x00 }), ProtocolError);
}

TEST(NxtDecode, RejectsMalformedReplies)
{
  // Not a reply telegram.
  std::string e = errorOf([] { decodeGetBatteryLevel({ 0x00, 0x0B, 0x00, 0x2C, 0x1F }); });
  EXPECT_NE(e.find("byte 0 is 0x00, expected 0x02"), std::string::npos) << e;
  // Reply to another opcode.
  try
  {
    decodeGetBatteryLevel({ 0x02, 0x0D, 0x00, 0x60, 0xEA });
    FAIL();
  }
  catch (const ProtocolError& p)
  {
    EXPECT_EQ(p.kind(), ProtocolError::Kind::WRONG_OPCODE);
    EXPECT_NE(std::string(p.what()).find("GETBATTERYLEVEL"), std::string::npos);
    EXPECT_NE(std::string(p.what()).find("KEEPALIVE"), std::string::npos);
  }
  // Port out of range in GETOUTPUTSTATE.
  Bytes r(25, 0);
  r[0] = 0x02;
  r[1] = 0x06;
  r[3] = 0x07;
  EXPECT_THROW(decodeGetOutputState(r), ProtocolError);
}

TEST(NxtDecode, RejectsEveryErrorStatus)
{
  const std::vector<std::pair<uint8_t, std::string>> codes{
    { 0x20, "PENDING" },
    { 0x40, "QUEUE_EMPTY" },
    { 0xBD, "REQUEST_FAILED" },
    { 0xBE, "UNKNOWN_OPCODE" },
    { 0xBF, "INSANE_PACKET" },
    { 0xC0, "OUT_OF_RANGE" },
    { 0xDD, "COMM_BUS_ERROR" },
    { 0xDE, "NO_FREE_MEMORY" },
    { 0xDF, "INVALID_CONNECTION" },
    { 0xE0, "NOT_CONFIGURED" },
    { 0xEC, "NO_ACTIVE_PROGRAM" },
    { 0xED, "ILLEGAL_SIZE" },
    { 0xEE, "ILLEGAL_MAILBOX" },
    { 0xEF, "INVALID_FIELD" },
    { 0xF0, "BAD_IO" },
    { 0xFB, "INSUFFICIENT_MEMORY" },
    { 0xFF, "BAD_ARGUMENTS" },
  };
  for (const auto& c : codes)
  {
    try
    {
      // Error replies may be short (status only): the status is reported, not the size.
      decodeGetOutputState({ 0x02, 0x06, c.first });
      FAIL() << statusName(c.first);
    }
    catch (const ProtocolError& p)
    {
      EXPECT_EQ(p.kind(), ProtocolError::Kind::STATUS);
      EXPECT_EQ(p.status(), c.first);
      EXPECT_NE(std::string(p.what()).find(c.second), std::string::npos) << p.what();
      EXPECT_NE(statusDescription(c.first), "undocumented status code");
    }
  }
  EXPECT_EQ(statusName(0x13), "status 0x13");
  EXPECT_EQ(opcodeName(0x42), "opcode 0x42");
}

TEST(NxtFraming, LengthPrefix)
{
  EXPECT_EQ(addLengthPrefix({ 0x00, 0x0B }), (Bytes{ 0x02, 0x00, 0x00, 0x0B }));
  EXPECT_EQ(addLengthPrefix(encodeGetOutputState(PORT_A)), (Bytes{ 0x03, 0x00, 0x00, 0x06, 0x00 }));
  EXPECT_EQ(parseLengthPrefix(0x19, 0x00), 25u);
  EXPECT_EQ(parseLengthPrefix(0x40, 0x00), 64u);
  EXPECT_THROW(parseLengthPrefix(0x00, 0x00), ProtocolError);
  EXPECT_THROW(parseLengthPrefix(0x41, 0x00), ProtocolError);
  const std::string e = errorOf([] { parseLengthPrefix(0x00, 0x01); });
  EXPECT_NE(e.find("256 bytes"), std::string::npos) << e;
  EXPECT_THROW(addLengthPrefix(Bytes(65, 0)), std::invalid_argument);
  EXPECT_THROW(addLengthPrefix({}), std::invalid_argument);
}

TEST(NxtFraming, LittleEndianHelpers)
{
  Bytes b;
  putU16(b, 0xBEEF);
  putU32(b, 0xDEADBEEF);
  EXPECT_EQ(b, (Bytes{ 0xEF, 0xBE, 0xEF, 0xBE, 0xAD, 0xDE }));
  EXPECT_EQ(getU16(b, 0), 0xBEEF);
  EXPECT_EQ(getU32(b, 2), 0xDEADBEEFu);
  EXPECT_EQ(hexDump({ 0x02, 0x0B }), "0x02 0x0B");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
