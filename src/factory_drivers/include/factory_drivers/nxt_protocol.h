// LEGO MINDSTORMS NXT direct-command protocol: telegram encoding and reply
// decoding (LEGO MINDSTORMS NXT Bluetooth Developer Kit, appendix 2).
// ROS-free; no I/O here (see transport.h and nxt_brick.h).
#ifndef FACTORY_DRIVERS_NXT_PROTOCOL_H
#define FACTORY_DRIVERS_NXT_PROTOCOL_H

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace factory_drivers
{
namespace nxt
{
using Bytes = std::vector<uint8_t>;

// Byte 0 of a telegram.
enum CommandType : uint8_t
{
  DIRECT_REPLY = 0x00,     // direct command, reply required
  SYSTEM_REPLY = 0x01,     // system command, reply required
  REPLY = 0x02,            // reply telegram
  DIRECT_NO_REPLY = 0x80,  // direct command, no reply
  SYSTEM_NO_REPLY = 0x81,  // system command, no reply
};

// Byte 1 of a direct-command telegram.
enum Opcode : uint8_t
{
  PLAY_TONE = 0x03,
  SET_OUTPUT_STATE = 0x04,
  SET_INPUT_MODE = 0x05,
  GET_OUTPUT_STATE = 0x06,
  GET_INPUT_VALUES = 0x07,
  RESET_MOTOR_POSITION = 0x0A,
  GET_BATTERY_LEVEL = 0x0B,
  STOP_SOUND_PLAYBACK = 0x0C,
  KEEP_ALIVE = 0x0D,
};

// Byte 2 of a reply telegram.
enum Status : uint8_t
{
  STATUS_SUCCESS = 0x00,
  STATUS_PENDING = 0x20,
  STATUS_QUEUE_EMPTY = 0x40,
  STATUS_REQUEST_FAILED = 0xBD,
  STATUS_UNKNOWN_OPCODE = 0xBE,
  STATUS_INSANE_PACKET = 0xBF,
  STATUS_OUT_OF_RANGE = 0xC0,
  STATUS_COMM_BUS_ERROR = 0xDD,
  STATUS_NO_FREE_MEMORY = 0xDE,
  STATUS_INVALID_CONNECTION = 0xDF,
  STATUS_NOT_CONFIGURED = 0xE0,
  STATUS_NO_ACTIVE_PROGRAM = 0xEC,
  STATUS_ILLEGAL_SIZE = 0xED,
  STATUS_ILLEGAL_MAILBOX = 0xEE,
  STATUS_INVALID_FIELD = 0xEF,
  STATUS_BAD_IO = 0xF0,
  STATUS_INSUFFICIENT_MEMORY = 0xFB,
  STATUS_BAD_ARGUMENTS = 0xFF,
};

// Output ports.
constexpr uint8_t PORT_A = 0x00;
constexpr uint8_t PORT_B = 0x01;
constexpr uint8_t PORT_C = 0x02;
constexpr uint8_t PORT_ALL = 0xFF;

// Output mode bits.
constexpr uint8_t MODE_MOTOR_ON = 0x01;
constexpr uint8_t MODE_BRAKE = 0x02;
constexpr uint8_t MODE_REGULATED = 0x04;

// Regulation modes.
constexpr uint8_t REGULATION_IDLE = 0x00;
constexpr uint8_t REGULATION_MOTOR_SPEED = 0x01;
constexpr uint8_t REGULATION_MOTOR_SYNC = 0x02;

// Run states.
constexpr uint8_t RUN_STATE_IDLE = 0x00;
constexpr uint8_t RUN_STATE_RAMP_UP = 0x10;
constexpr uint8_t RUN_STATE_RUNNING = 0x20;
constexpr uint8_t RUN_STATE_RAMP_DOWN = 0x40;

// Largest telegram (without the Bluetooth length prefix) the brick accepts.
constexpr size_t MAX_TELEGRAM_SIZE = 64;

// Reply sizes, type + opcode + status included.
constexpr size_t STATUS_REPLY_SIZE = 3;
constexpr size_t GET_OUTPUT_STATE_REPLY_SIZE = 25;
constexpr size_t GET_BATTERY_LEVEL_REPLY_SIZE = 5;
constexpr size_t KEEP_ALIVE_REPLY_SIZE = 7;

// A reply that is malformed, does not answer the request, or reports a
// failure. kind() tells which; status() is the brick's status byte for
// Kind::STATUS.
class ProtocolError : public std::runtime_error
{
public:
  enum class Kind
  {
    MALFORMED,     // wrong type byte, wrong size, garbage
    WRONG_OPCODE,  // a valid reply, but to another request
    STATUS,        // the brick answered with a non-success status
  };
  ProtocolError(Kind kind, const std::string& what, uint8_t status = STATUS_SUCCESS)
    : std::runtime_error(what), kind_(kind), status_(status)
  {
  }
  Kind kind() const { return kind_; }
  uint8_t status() const { return status_; }

private:
  Kind kind_;
  uint8_t status_;
};

// "GETOUTPUTSTATE" for 0x06, "opcode 0x42" for unknown ones.
std::string opcodeName(uint8_t opcode);
// "SUCCESS", "OUT_OF_RANGE", …; "status 0x13" for unknown ones.
std::string statusName(uint8_t status);
// Human-readable meaning of a status byte, from the LEGO documentation.
std::string statusDescription(uint8_t status);
// "0x02 0x06 0x00" style dump, for error messages and debug logs.
std::string hexDump(const Bytes& bytes, size_t max_bytes = 32);

// Arguments of SETOUTPUTSTATE (0x04).
struct OutputCommand
{
  uint8_t port = PORT_A;  // 0..2 or PORT_ALL
  int8_t power = 0;       // -100..100
  uint8_t mode = MODE_MOTOR_ON | MODE_BRAKE | MODE_REGULATED;
  uint8_t regulation = REGULATION_MOTOR_SPEED;
  int8_t turn_ratio = 0;  // -100..100
  uint8_t run_state = RUN_STATE_RUNNING;
  uint32_t tacho_limit = 0;  // [deg] 0 = run forever
};

// Decoded GETOUTPUTSTATE (0x06) reply.
struct OutputState
{
  uint8_t port = 0;
  int8_t power = 0;
  uint8_t mode = 0;
  uint8_t regulation = 0;
  int8_t turn_ratio = 0;
  uint8_t run_state = 0;
  uint32_t tacho_limit = 0;       // [deg]
  int32_t tacho_count = 0;        // [deg] since the last reset of the motor counter
  int32_t block_tacho_count = 0;  // [deg] relative to the last programmed movement
  int32_t rotation_count = 0;     // [deg] since the last absolute RESETMOTORPOSITION
};

// ---- command telegrams (no length prefix); std::invalid_argument names a
// ---- bad argument, its range and the value found.
Bytes encodePlayTone(uint16_t frequency_hz, uint16_t duration_ms, bool reply = true);
Bytes encodeSetOutputState(const OutputCommand& command, bool reply = true);
Bytes encodeGetOutputState(uint8_t port);
Bytes encodeResetMotorPosition(uint8_t port, bool relative, bool reply = true);
Bytes encodeGetBatteryLevel();
Bytes encodeStopSoundPlayback(bool reply = true);
Bytes encodeKeepAlive(bool reply = true);

// ---- reply decoding; ProtocolError with the reason if the reply is not a
// ---- success reply of the expected size to `opcode`.
// Checks type byte, opcode, status and the exact size; returns nothing.
void checkReply(const Bytes& reply, uint8_t opcode, size_t expected_size);
// For commands whose reply carries only a status (PLAYTONE, SETOUTPUTSTATE, …).
void decodeStatusReply(const Bytes& reply, uint8_t opcode);
OutputState decodeGetOutputState(const Bytes& reply);
uint16_t decodeGetBatteryLevel(const Bytes& reply);  // [mV]
uint32_t decodeKeepAlive(const Bytes& reply);        // [ms] current sleep time limit

// ---- Bluetooth / serial framing: 2-byte little-endian length prefix.
Bytes addLengthPrefix(const Bytes& telegram);
// Length from the two prefix bytes; ProtocolError(MALFORMED) if 0 or larger
// than MAX_TELEGRAM_SIZE.
size_t parseLengthPrefix(uint8_t low, uint8_t high);

// Little-endian helpers (exposed for tests and the mock).
void putU16(Bytes& out, uint16_t value);
void putU32(Bytes& out, uint32_t value);
uint16_t getU16(const Bytes& in, size_t offset);
uint32_t getU32(const Bytes& in, size_t offset);

}  // namespace nxt
}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_NXT_PROTOCOL_H
