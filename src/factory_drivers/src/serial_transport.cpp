#include "factory_drivers/transport.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace factory_drivers
{
namespace nxt
{
namespace
{
double steadyNow()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

speed_t baudConstant(int baud)
{
  switch (baud)
  {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default:
      throw std::invalid_argument("serial baud rate " + std::to_string(baud) +
                                  " is not supported; use one of 9600, 19200, 38400, 57600, 115200, 230400, "
                                  "460800, 921600");
  }
}
}  // namespace

SerialTransport::SerialTransport(std::string device, int baud) : device_(std::move(device)), baud_(baud)
{
  baudConstant(baud_);  // validate early
}

SerialTransport::~SerialTransport()
{
  close();
}

void SerialTransport::open()
{
  close();
  const int fd = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
  {
    const int err = errno;
    if (err == ENOENT || err == ENXIO || err == ENODEV)
      throw TransportError(TransportError::Kind::NOT_FOUND,
                           "cannot open NXT device " + device_ + ": " + std::strerror(err) +
                               "; is the brick on, paired and bound (rfcomm bind), or the mock brick running?");
    if (err == EACCES || err == EPERM)
      throw TransportError(TransportError::Kind::PERMISSION,
                           "cannot open NXT device " + device_ + ": " + std::strerror(err) +
                               "; add the user to the dialout group or fix the udev rule");
    throw TransportError(TransportError::Kind::IO, "cannot open NXT device " + device_ + ": " + std::strerror(err));
  }
  struct termios tio;
  if (::tcgetattr(fd, &tio) == 0)
  {
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    const speed_t speed = baudConstant(baud_);
    ::cfsetispeed(&tio, speed);
    ::cfsetospeed(&tio, speed);
    if (::tcsetattr(fd, TCSANOW, &tio) != 0)
    {
      const int err = errno;
      ::close(fd);
      throw TransportError(TransportError::Kind::IO,
                           "cannot configure NXT device " + device_ + " as a raw tty: " + std::strerror(err));
    }
  }
  else
  {
    const int err = errno;
    ::close(fd);
    throw TransportError(TransportError::Kind::IO, "NXT device " + device_ + " is not a tty (" + std::strerror(err) +
                                                       "); give a serial port, /dev/rfcommN or a pty");
  }
  fd_ = fd;
  flushInput();
}

void SerialTransport::close()
{
  if (fd_ >= 0)
    ::close(fd_);
  fd_ = -1;
}

void SerialTransport::send(const Bytes& telegram)
{
  if (fd_ < 0)
    throw TransportError(TransportError::Kind::CLOSED, "NXT link " + device_ + " is not open");
  const Bytes framed = addLengthPrefix(telegram);
  size_t done = 0;
  const double deadline = steadyNow() + 1.0;
  while (done < framed.size())
  {
    const ssize_t n = ::write(fd_, framed.data() + done, framed.size() - done);
    if (n > 0)
    {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR))
    {
      if (steadyNow() > deadline)
        throw TransportError(TransportError::Kind::TIMEOUT, "writing to NXT link " + device_ + " blocked for 1 s");
      struct pollfd p = { fd_, POLLOUT, 0 };
      ::poll(&p, 1, 20);
      continue;
    }
    const int err = errno;
    close();
    throw TransportError(TransportError::Kind::CLOSED,
                         "NXT link " + device_ + " lost while writing: " + std::strerror(err));
  }
}

void SerialTransport::readExact(uint8_t* out, size_t n, double deadline, const char* what)
{
  size_t done = 0;
  while (done < n)
  {
    const double left = deadline - steadyNow();
    if (left <= 0)
      throw TransportError(TransportError::Kind::TIMEOUT, std::string("no ") + what + " from NXT on " + device_ +
                                                              " in time (got " + std::to_string(done) + " of " +
                                                              std::to_string(n) + " bytes)");
    struct pollfd p = { fd_, POLLIN, 0 };
    const int r = ::poll(&p, 1, static_cast<int>(left * 1000.0) + 1);
    if (r < 0)
    {
      if (errno == EINTR)
        continue;
      throw TransportError(TransportError::Kind::IO, std::string("poll on ") + device_ + ": " + std::strerror(errno));
    }
    if (r == 0)
      continue;
    if (p.revents & POLLIN)
    {
      const ssize_t got = ::read(fd_, out + done, n - done);
      if (got > 0)
      {
        done += static_cast<size_t>(got);
        continue;
      }
      if (got < 0 && (errno == EAGAIN || errno == EINTR))
        continue;
      const std::string why = got == 0 ? std::string("end of file") : std::string(std::strerror(errno));
      close();
      throw TransportError(TransportError::Kind::CLOSED, "NXT link " + device_ + " lost: " + why);
    }
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL))
    {
      close();
      throw TransportError(TransportError::Kind::CLOSED,
                           "NXT link " + device_ + " lost: the other side hung up (brick off or out of range?)");
    }
  }
}

Bytes SerialTransport::receive(double timeout_s)
{
  if (fd_ < 0)
    throw TransportError(TransportError::Kind::CLOSED, "NXT link " + device_ + " is not open");
  const double deadline = steadyNow() + timeout_s;
  uint8_t prefix[2];
  readExact(prefix, 2, deadline, "reply");
  size_t n = 0;
  try
  {
    n = parseLengthPrefix(prefix[0], prefix[1]);
  }
  catch (const ProtocolError& e)
  {
    flushInput();
    throw TransportError(TransportError::Kind::FRAMING, std::string("NXT on ") + device_ + ": " + e.what());
  }
  Bytes body(n);
  try
  {
    readExact(body.data(), n, deadline, "reply body");
  }
  catch (const TransportError& e)
  {
    if (e.kind() == TransportError::Kind::TIMEOUT)
    {
      flushInput();
      throw TransportError(TransportError::Kind::FRAMING, std::string(e.what()) + "; the length prefix announced " +
                                                              std::to_string(n) + " bytes (truncated telegram)");
    }
    throw;
  }
  return body;
}

void SerialTransport::flushInput()
{
  if (fd_ < 0)
    return;
  ::tcflush(fd_, TCIFLUSH);
  uint8_t buf[256];
  while (::read(fd_, buf, sizeof(buf)) > 0)
  {
  }
}

std::unique_ptr<Transport> makeTransport(const std::string& device)
{
  if (device.empty())
    throw std::invalid_argument("NXT device is empty; set ~nxt/device to a tty (/dev/rfcomm0, /dev/ttyUSB0, a pty "
                                "link) or to usb / usb:N");
  if (device == "usb" || device.rfind("usb:", 0) == 0)
  {
    UsbSettings s;
    if (device.size() > 4)
    {
      try
      {
        s.index = std::stoi(device.substr(4));
      }
      catch (const std::exception&)
      {
        throw std::invalid_argument("NXT device '" + device + "': expected usb or usb:N with N = 0, 1, …");
      }
    }
    return std::unique_ptr<Transport>(new UsbTransport(s));
  }
  return std::unique_ptr<Transport>(new SerialTransport(device));
}

}  // namespace nxt
}  // namespace factory_drivers
