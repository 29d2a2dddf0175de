#include "factory_drivers/nxt_protocol.h"

#include <cstdio>
#include <sstream>

namespace factory_drivers
{
namespace nxt
{
namespace
{
std::string hex8(unsigned value)
{
  char buf[8];
  std::snprintf(buf, sizeof(buf), "0x%02X", value & 0xFFu);
  return buf;
}

void checkPort(uint8_t port, bool allow_all, const char* command)
{
  if (port <= PORT_C || (allow_all && port == PORT_ALL))
    return;
  std::ostringstream os;
  os << command << ": output port " << static_cast<unsigned>(port) << " is invalid; use 0 (A), 1 (B), 2 (C)"
     << (allow_all ? " or 255 (all)" : "");
  throw std::invalid_argument(os.str());
}

void checkRange(int value, int low, int high, const char* command, const char* field)
{
  if (value >= low && value <= high)
    return;
  std::ostringstream os;
  os << command << ": " << field << " " << value << " is out of range [" << low << ", " << high << "]";
  throw std::invalid_argument(os.str());
}

Bytes header(uint8_t opcode, bool reply)
{
  return Bytes{ static_cast<uint8_t>(reply ? DIRECT_REPLY : DIRECT_NO_REPLY), opcode };
}
}  // namespace

std::string opcodeName(uint8_t opcode)
{
  switch (opcode)
  {
    case PLAY_TONE: return "PLAYTONE";
    case SET_OUTPUT_STATE: return "SETOUTPUTSTATE";
    case SET_INPUT_MODE: return "SETINPUTMODE";
    case GET_OUTPUT_STATE: return "GETOUTPUTSTATE";
    case GET_INPUT_VALUES: return "GETINPUTVALUES";
    case RESET_MOTOR_POSITION: return "RESETMOTORPOSITION";
    case GET_BATTERY_LEVEL: return "GETBATTERYLEVEL";
    case STOP_SOUND_PLAYBACK: return "STOPSOUNDPLAYBACK";
    case KEEP_ALIVE: return "KEEPALIVE";
    default: return "opcode " + hex8(opcode);
  }
}

std::string statusName(uint8_t status)
{
  switch (status)
  {
    case STATUS_SUCCESS: return "SUCCESS";
    case STATUS_PENDING: return "PENDING";
    case STATUS_QUEUE_EMPTY: return "QUEUE_EMPTY";
    case STATUS_REQUEST_FAILED: return "REQUEST_FAILED";
    case STATUS_UNKNOWN_OPCODE: return "UNKNOWN_OPCODE";
    case STATUS_INSANE_PACKET: return "INSANE_PACKET";
    case STATUS_OUT_OF_RANGE: return "OUT_OF_RANGE";
    case STATUS_COMM_BUS_ERROR: return "COMM_BUS_ERROR";
    case STATUS_NO_FREE_MEMORY: return "NO_FREE_MEMORY";
    case STATUS_INVALID_CONNECTION: return "INVALID_CONNECTION";
    case STATUS_NOT_CONFIGURED: return "NOT_CONFIGURED";
    case STATUS_NO_ACTIVE_PROGRAM: return "NO_ACTIVE_PROGRAM";
    case STATUS_ILLEGAL_SIZE: return "ILLEGAL_SIZE";
    case STATUS_ILLEGAL_MAILBOX: return "ILLEGAL_MAILBOX";
    case STATUS_INVALID_FIELD: return "INVALID_FIELD";
    case STATUS_BAD_IO: return "BAD_IO";
    case STATUS_INSUFFICIENT_MEMORY: return "INSUFFICIENT_MEMORY";
    case STATUS_BAD_ARGUMENTS: return "BAD_ARGUMENTS";
    default: return "status " + hex8(status);
  }
}

std::string statusDescription(uint8_t status)
{
  switch (status)
  {
    case STATUS_SUCCESS: return "success";
    case STATUS_PENDING: return "pending communication transaction in progress";
    case STATUS_QUEUE_EMPTY: return "specified mailbox queue is empty";
    case STATUS_REQUEST_FAILED: return "request failed (e.g. specified file not found)";
    case STATUS_UNKNOWN_OPCODE: return "unknown command opcode";
    case STATUS_INSANE_PACKET: return "insane packet";
    case STATUS_OUT_OF_RANGE: return "data contains out-of-range values";
    case STATUS_COMM_BUS_ERROR: return "communication bus error";
    case STATUS_NO_FREE_MEMORY: return "no free memory in communication buffer";
    case STATUS_INVALID_CONNECTION: return "specified channel/connection is not valid";
    case STATUS_NOT_CONFIGURED: return "specified channel/connection not configured or busy";
    case STATUS_NO_ACTIVE_PROGRAM: return "no active program";
    case STATUS_ILLEGAL_SIZE: return "illegal size specified";
    case STATUS_ILLEGAL_MAILBOX: return "illegal mailbox queue ID specified";
    case STATUS_INVALID_FIELD: return "attempted to access invalid field of a structure";
    case STATUS_BAD_IO: return "bad input or output specified";
    case STATUS_INSUFFICIENT_MEMORY: return "insufficient memory available";
    case STATUS_BAD_ARGUMENTS: return "bad arguments";
    default: return "undocumented status code";
  }
}

std::string hexDump(const Bytes& bytes, size_t max_bytes)
{
  std::string out;
  for (size_t i = 0; i < bytes.size() && i < max_bytes; ++i)
  {
    if (i)
      out += ' ';
    out += hex8(bytes[i]);
  }
  if (bytes.size() > max_bytes)
    out += " …";
  if (bytes.empty())
    out = "(empty)";
  return out;
}

void putU16(Bytes& out, uint16_t value)
{
  out.push_back(static_cast<uint8_t>(value & 0xFF));
  out.push_back(static_cast<uint8_t>((value >> 8) & 0xFF));
}

void putU32(Bytes& out, uint32_t value)
{
  for (int i = 0; i < 4; ++i)
    out.push_back(static_cast<uint8_t>((value >> (8 * i)) & 0xFF));
}

uint16_t getU16(const Bytes& in, size_t offset)
{
  return static_cast<uint16_t>(in.at(offset) | (in.at(offset + 1) << 8));
}

uint32_t getU32(const Bytes& in, size_t offset)
{
  uint32_t value = 0;
  for (int i = 3; i >= 0; --i)
    value = (value << 8) | in.at(offset + i);
  return value;
}

Bytes encodePlayTone(uint16_t frequency_hz, uint16_t duration_ms, bool reply)
{
  checkRange(frequency_hz, 200, 14000, "PLAYTONE", "frequency [Hz]");
  Bytes out = header(PLAY_TONE, reply);
  putU16(out, frequency_hz);
  putU16(out, duration_ms);
  return out;
}

Bytes encodeSetOutputState(const OutputCommand& c, bool reply)
{
  checkPort(c.port, true, "SETOUTPUTSTATE");
  checkRange(c.power, -100, 100, "SETOUTPUTSTATE", "power");
  checkRange(c.turn_ratio, -100, 100, "SETOUTPUTSTATE", "turn ratio");
  if (c.mode & ~(MODE_MOTOR_ON | MODE_BRAKE | MODE_REGULATED))
    throw std::invalid_argument("SETOUTPUTSTATE: mode " + hex8(c.mode) +
                                " has unknown bits; combine MOTORON 0x01, BRAKE 0x02, REGULATED 0x04");
  if (c.regulation > REGULATION_MOTOR_SYNC)
    throw std::invalid_argument("SETOUTPUTSTATE: regulation mode " + hex8(c.regulation) +
                                " is invalid; use 0x00 idle, 0x01 motor speed, 0x02 motor sync");
  if (c.run_state != RUN_STATE_IDLE && c.run_state != RUN_STATE_RAMP_UP && c.run_state != RUN_STATE_RUNNING &&
      c.run_state != RUN_STATE_RAMP_DOWN)
    throw std::invalid_argument("SETOUTPUTSTATE: run state " + hex8(c.run_state) +
                                " is invalid; use 0x00 idle, 0x10 ramp-up, 0x20 running, 0x40 ramp-down");
  Bytes out = header(SET_OUTPUT_STATE, reply);
  out.push_back(c.port);
  out.push_back(static_cast<uint8_t>(c.power));
  out.push_back(c.mode);
  out.push_back(c.regulation);
  out.push_back(static_cast<uint8_t>(c.turn_ratio));
  out.push_back(c.run_state);
  putU32(out, c.tacho_limit);
  return out;
}

Bytes encodeGetOutputState(uint8_t port)
{
  checkPort(port, false, "GETOUTPUTSTATE");
  Bytes out = header(GET_OUTPUT_STATE, true);
  out.push_back(port);
  return out;
}

Bytes encodeResetMotorPosition(uint8_t port, bool relative, bool reply)
{
  checkPort(port, false, "RESETMOTORPOSITION");
  Bytes out = header(RESET_MOTOR_POSITION, reply);
  out.push_back(port);
  out.push_back(relative ? 1 : 0);
  return out;
}

Bytes encodeGetBatteryLevel()
{
  return header(GET_BATTERY_LEVEL, true);
}

Bytes encodeStopSoundPlayback(bool reply)
{
  return header(STOP_SOUND_PLAYBACK, reply);
}

Bytes encodeKeepAlive(bool reply)
{
  return header(KEEP_ALIVE, reply);
}

void checkReply(const Bytes& reply, uint8_t opcode, size_t expected_size)
{
  const std::string name = opcodeName(opcode);
  if (reply.size() < STATUS_REPLY_SIZE)
    throw ProtocolError(ProtocolError::Kind::MALFORMED,
                        name + " reply too short: " + std::to_string(reply.size()) +
                            " bytes, a reply has at least 3 (type 0x02, opcode, status); got " + hexDump(reply));
  if (reply[0] != REPLY)
    throw ProtocolError(ProtocolError::Kind::MALFORMED, name + " reply is not a reply telegram: byte 0 is " +
                                                            hex8(reply[0]) + ", expected 0x02; got " + hexDump(reply));
  if (reply[1] != opcode)
    throw ProtocolError(ProtocolError::Kind::WRONG_OPCODE, "expected a reply to " + name + " (" + hex8(opcode) +
                                                               ") but got one to " + opcodeName(reply[1]) + " (" +
                                                               hex8(reply[1]) + ")");
  if (reply[2] != STATUS_SUCCESS)
    throw ProtocolError(ProtocolError::Kind::STATUS,
                        name + " failed on the brick: status " + hex8(reply[2]) + " " + statusName(reply[2]) + " (" +
                            statusDescription(reply[2]) + ")",
                        reply[2]);
  if (reply.size() != expected_size)
    throw ProtocolError(ProtocolError::Kind::MALFORMED, name + " reply has " + std::to_string(reply.size()) +
                                                            " bytes, expected " + std::to_string(expected_size) +
                                                            " (truncated or padded); got " + hexDump(reply));
}

void decodeStatusReply(const Bytes& reply, uint8_t opcode)
{
  checkReply(reply, opcode, STATUS_REPLY_SIZE);
}

OutputState decodeGetOutputState(const Bytes& reply)
{
  checkReply(reply, GET_OUTPUT_STATE, GET_OUTPUT_STATE_REPLY_SIZE);
  OutputState s;
  s.port = reply[3];
  if (s.port > PORT_C)
    throw ProtocolError(ProtocolError::Kind::MALFORMED,
                        "GETOUTPUTSTATE reply names output port " + std::to_string(s.port) + "; ports are 0..2");
  s.power = static_cast<int8_t>(reply[4]);
  s.mode = reply[5];
  s.regulation = reply[6];
  s.turn_ratio = static_cast<int8_t>(reply[7]);
  s.run_state = reply[8];
  s.tacho_limit = getU32(reply, 9);
  s.tacho_count = static_cast<int32_t>(getU32(reply, 13));
  s.block_tacho_count = static_cast<int32_t>(getU32(reply, 17));
  s.rotation_count = static_cast<int32_t>(getU32(reply, 21));
  return s;
}

uint16_t decodeGetBatteryLevel(const Bytes& reply)
{
  checkReply(reply, GET_BATTERY_LEVEL, GET_BATTERY_LEVEL_REPLY_SIZE);
  return getU16(reply, 3);
}

uint32_t decodeKeepAlive(const Bytes& reply)
{
  checkReply(reply, KEEP_ALIVE, KEEP_ALIVE_REPLY_SIZE);
  return getU32(reply, 3);
}

Bytes addLengthPrefix(const Bytes& telegram)
{
  if (telegram.empty() || telegram.size() > MAX_TELEGRAM_SIZE)
    throw std::invalid_argument("NXT telegram of " + std::to_string(telegram.size()) +
                                " bytes cannot be sent; size must be 1.." + std::to_string(MAX_TELEGRAM_SIZE));
  Bytes out;
  out.reserve(telegram.size() + 2);
  putU16(out, static_cast<uint16_t>(telegram.size()));
  out.insert(out.end(), telegram.begin(), telegram.end());
  return out;
}

size_t parseLengthPrefix(uint8_t low, uint8_t high)
{
  const size_t n = static_cast<size_t>(low) | (static_cast<size_t>(high) << 8);
  if (n == 0 || n > MAX_TELEGRAM_SIZE)
    throw ProtocolError(ProtocolError::Kind::MALFORMED,
                        "length prefix " + hex8(low) + " " + hex8(high) + " announces " + std::to_string(n) +
                            " bytes; an NXT telegram has 1.." + std::to_string(MAX_TELEGRAM_SIZE) +
                            " (garbage on the line, or not an NXT?)");
  return n;
}

}  // namespace nxt
}  // namespace factory_drivers
