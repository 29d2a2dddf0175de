#include "factory_drivers/nxt_brick.h"

namespace factory_drivers
{
namespace nxt
{
NxtBrick::NxtBrick(std::unique_ptr<Transport> transport, double reply_timeout_s)
  : transport_(std::move(transport)), reply_timeout_s_(reply_timeout_s)
{
  if (!transport_)
    throw std::invalid_argument("NxtBrick needs a transport");
}

void NxtBrick::connect()
{
  transport_->open();
}

void NxtBrick::disconnect()
{
  transport_->close();
}

Bytes NxtBrick::transact(const Bytes& request, uint8_t opcode)
{
  transport_->send(request);
  for (int attempt = 0;; ++attempt)
  {
    Bytes reply = transport_->receive(reply_timeout_s_);
    if (attempt < 2 && reply.size() >= 2 && reply[0] == REPLY && reply[1] != opcode)
      continue;  // stale reply to an earlier request
    return reply;
  }
}

void NxtBrick::playTone(uint16_t frequency_hz, uint16_t duration_ms)
{
  decodeStatusReply(transact(encodePlayTone(frequency_hz, duration_ms, true), PLAY_TONE), PLAY_TONE);
}

void NxtBrick::setOutputState(const OutputCommand& command, bool reply)
{
  if (!reply)
  {
    transport_->send(encodeSetOutputState(command, false));
    return;
  }
  decodeStatusReply(transact(encodeSetOutputState(command, true), SET_OUTPUT_STATE), SET_OUTPUT_STATE);
}

OutputState NxtBrick::getOutputState(uint8_t port)
{
  const OutputState s = decodeGetOutputState(transact(encodeGetOutputState(port), GET_OUTPUT_STATE));
  if (s.port != port)
    throw ProtocolError(ProtocolError::Kind::WRONG_OPCODE, "GETOUTPUTSTATE for port " + std::to_string(port) +
                                                               " answered for port " + std::to_string(s.port));
  return s;
}

uint16_t NxtBrick::getBatteryLevel()
{
  return decodeGetBatteryLevel(transact(encodeGetBatteryLevel(), GET_BATTERY_LEVEL));
}

uint32_t NxtBrick::keepAlive()
{
  return decodeKeepAlive(transact(encodeKeepAlive(true), KEEP_ALIVE));
}

}  // namespace nxt
}  // namespace factory_drivers
