// One NXT brick behind a Transport: direct commands as method calls.
// Not thread-safe; callers serialise access (NxtDriver holds a mutex).
#ifndef FACTORY_DRIVERS_NXT_BRICK_H
#define FACTORY_DRIVERS_NXT_BRICK_H

#include <memory>

#include "factory_drivers/nxt_protocol.h"
#include "factory_drivers/transport.h"

namespace factory_drivers
{
namespace nxt
{
class NxtBrick
{
public:
  NxtBrick(std::unique_ptr<Transport> transport, double reply_timeout_s = 0.5);

  void connect();  // opens the transport
  void disconnect();
  bool connected() const { return transport_->isOpen(); }
  std::string describe() const { return transport_->describe(); }

  // Each throws TransportError (link) or ProtocolError (reply).
  void playTone(uint16_t frequency_hz, uint16_t duration_ms);
  void setOutputState(const OutputCommand& command, bool reply = true);
  OutputState getOutputState(uint8_t port);
  uint16_t getBatteryLevel();  // [mV]
  uint32_t keepAlive();        // [ms] sleep time limit

  Transport& transport() { return *transport_; }

private:
  // Sends the request and returns the reply to `opcode`. Stale replies to
  // other opcodes (left over from a timed-out request) are skipped, at most
  // two of them.
  Bytes transact(const Bytes& request, uint8_t opcode);

  std::unique_ptr<Transport> transport_;
  double reply_timeout_s_;
};

}  // namespace nxt
}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_NXT_BRICK_H
