// Byte transports for NXT telegrams: serial/RFCOMM tty or pty (each telegram
// with a 2-byte little-endian length prefix) and USB (libusb-1.0, no prefix).
// send()/receive() move whole telegrams; framing is the transport's job.
#ifndef FACTORY_DRIVERS_TRANSPORT_H
#define FACTORY_DRIVERS_TRANSPORT_H

#include <memory>
#include <stdexcept>
#include <string>

#include "factory_drivers/nxt_protocol.h"

namespace factory_drivers
{
namespace nxt
{
// A link-level failure. NOT_FOUND / PERMISSION: the device cannot be opened;
// CLOSED: the other side went away (EOF, hang-up, I/O error); TIMEOUT: no
// (complete) telegram in time; FRAMING: a bad length prefix (input flushed).
class TransportError : public std::runtime_error
{
public:
  enum class Kind
  {
    NOT_FOUND,
    PERMISSION,
    CLOSED,
    TIMEOUT,
    FRAMING,
    IO,
  };
  TransportError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

private:
  Kind kind_;
};

class Transport
{
public:
  virtual ~Transport() = default;
  // Opens the link; TransportError with what is wrong and how to fix it.
  virtual void open() = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  // Sends one telegram (type byte first, no length prefix).
  virtual void send(const Bytes& telegram) = 0;
  // Receives one telegram, waiting at most timeout_s.
  virtual Bytes receive(double timeout_s) = 0;
  // Drops whatever is buffered on the input (after garbage or a timeout).
  virtual void flushInput() = 0;
  // "serial /dev/rfcomm0", "usb 0694:0002" …, for messages.
  virtual std::string describe() const = 0;
};

// Serial port, Bluetooth RFCOMM tty or pseudo-terminal. The device may be a
// symlink (it is re-resolved on every open(), so a re-created pty is found).
class SerialTransport : public Transport
{
public:
  explicit SerialTransport(std::string device, int baud = 115200);
  ~SerialTransport() override;
  void open() override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  void send(const Bytes& telegram) override;
  Bytes receive(double timeout_s) override;
  void flushInput() override;
  std::string describe() const override { return "serial " + device_; }

private:
  // Reads exactly n bytes before the deadline (steady clock, seconds).
  void readExact(uint8_t* out, size_t n, double deadline, const char* what);

  std::string device_;
  int baud_;
  int fd_ = -1;
};

struct UsbSettings
{
  uint16_t vendor_id = 0x0694;   // LEGO
  uint16_t product_id = 0x0002;  // NXT
  uint8_t endpoint_out = 0x01;
  uint8_t endpoint_in = 0x82;
  int interface = 0;
  int index = 0;  // which NXT if several are plugged in (0 = first)
};

// USB bulk transport through libusb-1.0. Telegrams go unframed.
class UsbTransport : public Transport
{
public:
  explicit UsbTransport(UsbSettings settings = UsbSettings());
  ~UsbTransport() override;
  void open() override;
  void close() override;
  bool isOpen() const override;
  void send(const Bytes& telegram) override;
  Bytes receive(double timeout_s) override;
  void flushInput() override;
  std::string describe() const override;

private:
  struct Impl;
  UsbSettings settings_;
  std::unique_ptr<Impl> impl_;
};

// "usb" or "usb:N" (N-th NXT on USB) -> UsbTransport; anything else is a
// device path -> SerialTransport. std::invalid_argument for an empty spec.
std::unique_ptr<Transport> makeTransport(const std::string& device);

}  // namespace nxt
}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_TRANSPORT_H
