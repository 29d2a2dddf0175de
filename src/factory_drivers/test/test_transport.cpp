// SerialTransport on a real pseudo-terminal: framing, garbage, truncation,
// hang-up, missing device; USB transport error paths that need no device.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include "factory_drivers/nxt_brick.h"
#include "factory_drivers/transport.h"

using namespace factory_drivers::nxt;

namespace
{
class Pty
{
public:
  Pty()
  {
    int slave = -1;
    char name[256];
    if (openpty(&master_, &slave, name, nullptr, nullptr) != 0)
      throw std::runtime_error("openpty failed");
    struct termios tio;
    tcgetattr(slave, &tio);
    cfmakeraw(&tio);
    tcsetattr(slave, TCSANOW, &tio);
    slave_keep_ = slave;  // keep one slave fd so the master sees no hang-up
    path_ = name;
  }
  ~Pty()
  {
    closeMaster();
    if (slave_keep_ >= 0)
      ::close(slave_keep_);
  }
  void write(const Bytes& b) { ASSERT_EQ(::write(master_, b.data(), b.size()), static_cast<ssize_t>(b.size())); }
  Bytes read(size_t n)
  {
    Bytes b(n);
    size_t got = 0;
    for (int i = 0; i < 100 && got < n; ++i)
    {
      const ssize_t r = ::read(master_, b.data() + got, n - got);
      if (r > 0)
        got += r;
      else
        usleep(10000);
    }
    b.resize(got);
    return b;
  }
  void closeMaster()
  {
    if (master_ >= 0)
      ::close(master_);
    master_ = -1;
  }
  void closeSlaveKeep()
  {
    if (slave_keep_ >= 0)
      ::close(slave_keep_);
    slave_keep_ = -1;
  }
  const std::string& path() const { return path_; }

private:
  int master_ = -1, slave_keep_ = -1;
  std::string path_;
};
}  // namespace

TEST(SerialTransport, SendsWithLengthPrefix)
{
  Pty pty;
  SerialTransport t(pty.path());
  t.open();
  t.send(encodeGetBatteryLevel());
  EXPECT_EQ(pty.read(4), (Bytes{ 0x02, 0x00, 0x00, 0x0B }));
}

TEST(SerialTransport, ReceivesFramedReply)
{
  Pty pty;
  SerialTransport t(pty.path());
  t.open();
  pty.write({ 0x05, 0x00, 0x02, 0x0B, 0x00, 0x2C, 0x1F });
  EXPECT_EQ(decodeGetBatteryLevel(t.receive(1.0)), 7980);
}

TEST(SerialTransport, BrickRoundTrip)
{
  Pty pty;
  NxtBrick brick(std::unique_ptr<Transport>(new SerialTransport(pty.path())), 1.0);
  brick.connect();
  pty.write({ 0x07, 0x00, 0x02, 0x0D, 0x00, 0x60, 0xEA, 0x00, 0x00 });
  EXPECT_EQ(brick.keepAlive(), 60000u);
  EXPECT_EQ(pty.read(4), (Bytes{ 0x02, 0x00, 0x00, 0x0D }));
  // A stale reply to another opcode is skipped.
  pty.write({ 0x03, 0x00, 0x02, 0x03, 0x00, 0x05, 0x00, 0x02, 0x0B, 0x00, 0x10, 0x27 });
  EXPECT_EQ(brick.getBatteryLevel(), 10000);
}

TEST(SerialTransport, RejectsGarbageLengthPrefix)
{
  Pty pty;
  SerialTransport t(pty.path());
  t.open();
  pty.write({ 0xA5, 0x5A, 0x13, 0x37 });
  try
  {
    t.receive(0.5);
    FAIL();
  }
  catch (const TransportError& e)
  {
    EXPECT_EQ(e.kind(), TransportError::Kind::FRAMING);
    EXPECT_NE(std::string(e.what()).find("length prefix"), std::string::npos) << e.what();
  }
}

TEST(SerialTransport, RejectsTruncatedTelegram)
{
  Pty pty;
  SerialTransport t(pty.path());
  t.open();
  pty.write({ 0x19, 0x00, 0x02, 0x06, 0x00 });  // announces 25, sends 3
  try
  {
    t.receive(0.3);
    FAIL();
  }
  catch (const TransportError& e)
  {
    EXPECT_EQ(e.kind(), TransportError::Kind::FRAMING);
    EXPECT_NE(std::string(e.what()).find("got 3 of 25"), std::string::npos) << e.what();
  }
}

TEST(SerialTransport, TimesOutWithoutReply)
{
  Pty pty;
  SerialTransport t(pty.path());
  t.open();
  try
  {
    t.receive(0.1);
    FAIL();
  }
  catch (const TransportError& e)
  {
    EXPECT_EQ(e.kind(), TransportError::Kind::TIMEOUT);
  }
}

TEST(SerialTransport, DetectsHangUp)
{
  Pty pty;
  SerialTransport t(pty.path());
  t.open();
  pty.closeSlaveKeep();
  pty.closeMaster();
  try
  {
    t.receive(1.0);
    FAIL();
  }
  catch (const TransportError& e)
  {
    EXPECT_EQ(e.kind(), TransportError::Kind::CLOSED) << e.what();
    EXPECT_FALSE(t.isOpen());
  }
}

TEST(SerialTransport, MissingDeviceNamesPathAndFix)
{
  SerialTransport t("/tmp/no_such_nxt_device_xyz");
  try
  {
    t.open();
    FAIL();
  }
  catch (const TransportError& e)
  {
    EXPECT_EQ(e.kind(), TransportError::Kind::NOT_FOUND);
    EXPECT_NE(std::string(e.what()).find("/tmp/no_such_nxt_device_xyz"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rfcomm"), std::string::npos);
  }
}

TEST(SerialTransport, RegularFileIsNotATty)
{
  char name[] = "/tmp/nxt_not_tty_XXXXXX";
  const int fd = mkstemp(name);
  ASSERT_GE(fd, 0);
  ::close(fd);
  SerialTransport t(name);
  EXPECT_THROW(t.open(), TransportError);
  ::unlink(name);
  EXPECT_THROW(SerialTransport("/dev/null", 12345), std::invalid_argument);
}

TEST(MakeTransport, PicksBackend)
{
  EXPECT_NE(makeTransport("usb")->describe().find("usb 0694:0002"), std::string::npos);
  EXPECT_NE(makeTransport("usb:1")->describe().find("#1"), std::string::npos);
  EXPECT_EQ(makeTransport("/dev/rfcomm0")->describe(), "serial /dev/rfcomm0");
  EXPECT_THROW(makeTransport(""), std::invalid_argument);
  EXPECT_THROW(makeTransport("usb:x"), std::invalid_argument);
}

TEST(UsbTransport, NoBrickGivesClearError)
{
  UsbSettings s;
  s.vendor_id = 0x0694;
  s.product_id = 0x0002;
  UsbTransport t(s);
  try
  {
    t.open();
    // A real NXT is plugged in: nothing to check here.
    t.close();
  }
  catch (const TransportError& e)
  {
    EXPECT_FALSE(std::string(e.what()).empty());
    EXPECT_FALSE(t.isOpen());
  }
  EXPECT_THROW(t.send({ 0x00, 0x0B }), TransportError);
  EXPECT_THROW(t.receive(0.01), TransportError);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
