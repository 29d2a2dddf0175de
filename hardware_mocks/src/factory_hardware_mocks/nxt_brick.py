"""A simulated LEGO MINDSTORMS NXT brick that answers direct commands.

`BrickSim` turns request telegrams into reply telegrams (written from the LEGO
Bluetooth Developer Kit, independently of the C++ driver). `PtyLink` serves a
BrickSim on a pseudo-terminal with the Bluetooth framing (2-byte
little-endian length prefix) and keeps a symlink pointing at the pty, so any
NXT client (the factory driver, nxt-python's devfile backend, …) can open it.
ROS-free.
"""
import math
import os
import select
import struct
import threading
import time
import tty
from typing import Callable, List, Optional

from .faults import Faults

DIRECT_REPLY, SYSTEM_REPLY, REPLY, DIRECT_NO_REPLY, SYSTEM_NO_REPLY = 0x00, 0x01, 0x02, 0x80, 0x81
PLAY_TONE, SET_OUTPUT_STATE, SET_INPUT_MODE, GET_OUTPUT_STATE, GET_INPUT_VALUES = 0x03, 0x04, 0x05, 0x06, 0x07
RESET_INPUT_SCALED, RESET_MOTOR_POSITION, GET_BATTERY_LEVEL, STOP_SOUND, KEEP_ALIVE = 0x08, 0x0A, 0x0B, 0x0C, 0x0D
GET_FIRMWARE_VERSION, GET_DEVICE_INFO = 0x88, 0x9B
SUCCESS, INSANE_PACKET, UNKNOWN_OPCODE, OUT_OF_RANGE, BAD_IO = 0x00, 0xBF, 0xBE, 0xC0, 0xF0
MOTOR_ON, BRAKE, REGULATED = 0x01, 0x02, 0x04
RUN_IDLE, RUN_RUNNING = 0x00, 0x20
MAX_TELEGRAM = 64

# Expected request sizes (type + opcode + arguments).
REQUEST_SIZE = {
    PLAY_TONE: 6, SET_OUTPUT_STATE: 12, SET_INPUT_MODE: 5, GET_OUTPUT_STATE: 3, GET_INPUT_VALUES: 3,
    RESET_INPUT_SCALED: 3, RESET_MOTOR_POSITION: 4, GET_BATTERY_LEVEL: 2, STOP_SOUND: 2, KEEP_ALIVE: 2,
}


class Motor:
    def __init__(self) -> None:
        self.power = 0
        self.mode = 0
        self.regulation = 0
        self.turn_ratio = 0
        self.run_state = RUN_IDLE
        self.tacho_limit = 0
        self.position = 0.0        # [deg] absolute
        self.tacho_base = 0.0      # position at the last movement command / reset
        self.block_base = 0.0
        self.rotation_base = 0.0
        self.speed = 0.0           # [deg/s]


class BrickSim:
    """Motors with speed regulation and first-order dynamics, a draining
    battery, sound, keep-alive; fault injection from a Faults object."""

    def __init__(self, name: str = 'NXT', battery_mv: float = 8200.0, drain_mv_per_s: float = 0.5,
                 load_drain_mv_per_s: float = 2.0, max_motor_speed_dps: float = 800.0, tau_s: float = 0.05,
                 faults: Optional[Faults] = None, clock: Callable[[], float] = time.monotonic) -> None:
        self.name = name
        self.battery_mv = float(battery_mv)
        self.drain = drain_mv_per_s
        self.load_drain = load_drain_mv_per_s
        self.max_dps = max_motor_speed_dps
        self.tau = tau_s
        self.faults = faults or Faults()
        self.clock = clock
        self.motors = [Motor(), Motor(), Motor()]
        self.tones: List[tuple] = []
        self.requests = 0
        self.lock = threading.RLock()
        self.last = clock()
        self.faults.started(self.last)

    # ------------------------------------------------------------ simulation
    def step(self, now: Optional[float] = None) -> None:
        with self.lock:
            now = self.clock() if now is None else now
            dt = max(0.0, now - self.last)
            self.last = now
            if dt == 0.0:
                return
            stalled = self.faults.active('stall_at', now)
            slow = self.faults.get('slow_factor', 0.2) if self.faults.active('slow_at', now) else 1.0
            load = 0.0
            for m in self.motors:
                on = bool(m.mode & MOTOR_ON) and m.run_state != RUN_IDLE
                if on:
                    if m.mode & REGULATED and m.regulation == 0x01:
                        target = m.power / 100.0 * self.max_dps
                    else:  # unregulated: speed follows the battery voltage
                        target = m.power / 100.0 * self.max_dps * min(1.0, self.battery_mv / 9000.0)
                    tau = self.tau
                else:
                    target, tau = 0.0, (self.tau if m.mode & BRAKE else 4 * self.tau)
                if not on and m.mode & BRAKE and m.mode & MOTOR_ON:
                    tau = self.tau
                target *= slow
                m.speed += (target - m.speed) * min(1.0, dt / tau)
                if stalled:
                    m.speed = 0.0
                m.position += m.speed * dt
                load += abs(m.power) / 100.0
                if m.tacho_limit and abs(m.position - m.tacho_base) >= m.tacho_limit and on:
                    m.power, m.run_state = 0, RUN_IDLE
            self.battery_mv -= (self.drain + self.load_drain * load) * dt
            self.battery_mv = max(self.battery_mv, 4000.0)

    def battery(self, now: float) -> int:
        if self.faults.active('low_battery_at', now):
            return int(self.faults.get('low_battery_mv', 5900.0))
        return int(self.battery_mv)

    # ------------------------------------------------------------ protocol
    def handle(self, telegram: bytes) -> Optional[bytes]:
        """Reply telegram for a request telegram, or None (no reply asked)."""
        with self.lock:
            now = self.clock()
            self.step(now)
            self.requests += 1
            if len(telegram) < 2:
                return None  # the brick cannot even tell which command it was
            kind, op = telegram[0], telegram[1]
            want_reply = kind in (DIRECT_REPLY, SYSTEM_REPLY)
            if kind in (DIRECT_REPLY, DIRECT_NO_REPLY):
                status, payload = self._direct(op, telegram, now)
            elif kind in (SYSTEM_REPLY, SYSTEM_NO_REPLY):
                status, payload = self._system(op, telegram)
            else:
                return None
            if not want_reply:
                return None
            return bytes([REPLY, op, status]) + (payload if status == SUCCESS else b'')

    def _system(self, op: int, t: bytes):
        if op == GET_DEVICE_INFO:
            name = self.name.encode('ascii', 'replace')[:14].ljust(15, b'\0')
            bt = bytes([0x00, 0x16, 0x53, 0x0F, 0xAC, 0x70, 0x00])
            return SUCCESS, name + bt + struct.pack('<II', 0, 64000)
        if op == GET_FIRMWARE_VERSION:
            return SUCCESS, bytes([124, 1, 31, 1])  # protocol 1.124, firmware 1.31
        return UNKNOWN_OPCODE, b''

    def _direct(self, op: int, t: bytes, now: float):
        size = REQUEST_SIZE.get(op)
        if size is None:
            return UNKNOWN_OPCODE, b''
        if len(t) != size:
            return INSANE_PACKET, b''
        if op == PLAY_TONE:
            freq, dur = struct.unpack_from('<HH', t, 2)
            if not 200 <= freq <= 14000:
                return OUT_OF_RANGE, b''
            self.tones.append((freq, dur))
            return SUCCESS, b''
        if op == SET_OUTPUT_STATE:
            port, power, mode, reg, turn, run, limit = struct.unpack_from('<BbBBbBI', t, 2)
            if not (port <= 2 or port == 0xFF) or not -100 <= power <= 100 or reg > 2:
                return OUT_OF_RANGE, b''
            for i in (range(3) if port == 0xFF else [port]):
                m = self.motors[i]
                m.power, m.mode, m.regulation, m.turn_ratio, m.run_state = power, mode, reg, turn, run
                if limit != m.tacho_limit or limit:
                    m.tacho_base = m.position
                m.tacho_limit = limit
            if power != 0:
                self.faults.motion(now)
            return SUCCESS, b''
        if op == GET_OUTPUT_STATE:
            port = t[2]
            if port > 2:
                return OUT_OF_RANGE, b''
            m = self.motors[port]
            p = m.position
            return SUCCESS, struct.pack('<BbBBbBIiii', port, m.power, m.mode, m.regulation, m.turn_ratio,
                                        m.run_state, m.tacho_limit, int(round(p - m.tacho_base)),
                                        int(round(p - m.block_base)), int(round(p - m.rotation_base)))
        if op == RESET_MOTOR_POSITION:
            port, relative = t[2], t[3]
            if port > 2:
                return OUT_OF_RANGE, b''
            m = self.motors[port]
            if relative:
                m.block_base = m.position
            else:
                m.rotation_base = m.position
            return SUCCESS, b''
        if op == GET_BATTERY_LEVEL:
            return SUCCESS, struct.pack('<H', self.battery(now))
        if op == KEEP_ALIVE:
            return SUCCESS, struct.pack('<I', 10 * 60 * 1000)
        if op == STOP_SOUND:
            return SUCCESS, b''
        if op == SET_INPUT_MODE:
            return (SUCCESS if t[2] <= 3 else BAD_IO), b''
        if op == GET_INPUT_VALUES:
            if t[2] > 3:
                return BAD_IO, b''
            # port, valid, calibrated, type, mode, raw, normalized, scaled, calibrated value
            return SUCCESS, struct.pack('<BBBBBHHhh', t[2], 1, 0, 0, 0, 1023, 1023, 0, 0)
        if op == RESET_INPUT_SCALED:
            return SUCCESS, b''
        return UNKNOWN_OPCODE, b''

    def motor_speeds_rad(self) -> List[float]:
        with self.lock:
            return [math.radians(m.speed) for m in self.motors]


def corrupt(reply: bytes, faults: Faults, now: float) -> bytes:
    """The framed bytes to send for a reply, with garbage/truncation faults."""
    if faults.active('garbage_at', now):
        # An impossible length prefix followed by noise: what a wrong baud
        # rate or a confused RFCOMM channel looks like.
        return bytes([0xA5, 0x5A, 0x13, 0x37, 0xFF, 0x00])
    if faults.active('truncate_at', now):
        reply = reply[:len(reply) // 2 + 1]
    return struct.pack('<H', len(reply)) + reply


class PtyLink:
    """Serves a BrickSim on a pty; `link` is a symlink kept pointing at it."""

    def __init__(self, sim: BrickSim, link: str, log: Callable[[str], None] = print) -> None:
        self.sim = sim
        self.link = os.path.abspath(link)
        self.log = log
        self.master = -1
        self.slave = -1
        self.buffer = b''
        self.stopped = threading.Event()
        self.drops = 0
        self._dropped_once = False
        d = os.path.dirname(self.link)
        if not os.path.isdir(d):
            raise FileNotFoundError(f'--link {link}: directory {d} does not exist; create it or pick another path')
        if os.path.exists(self.link) and not os.path.islink(self.link):
            raise FileExistsError(f'--link {link}: exists and is not a symlink; refusing to replace it')

    def open(self) -> str:
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)  # no echo, no line discipline: bytes as sent
        name = os.ttyname(self.slave)
        tmp = f'{self.link}.tmp{os.getpid()}'
        if os.path.lexists(tmp):
            os.unlink(tmp)
        os.symlink(name, tmp)
        os.replace(tmp, self.link)
        self.buffer = b''
        return name

    def close(self) -> None:
        for fd in (self.master, self.slave):
            if fd >= 0:
                try:
                    os.close(fd)
                except OSError:
                    pass
        self.master = self.slave = -1

    def remove_link(self) -> None:
        try:
            if os.path.islink(self.link):
                os.unlink(self.link)
        except OSError:
            pass

    def stop(self) -> None:
        self.stopped.set()

    def serve(self) -> None:
        name = self.open()
        self.log(f'NXT brick {self.sim.name!r} on {name}, link {self.link}; faults: {self.sim.faults.summary()}')
        try:
            while not self.stopped.is_set():
                now = self.sim.clock()
                if not self._dropped_once and self.sim.faults.active('link_drop_at', now):
                    self._drop(now)
                    continue
                r, _, _ = select.select([self.master], [], [], 0.02)
                self.sim.step()
                if not r:
                    continue
                try:
                    data = os.read(self.master, 1024)
                except OSError:
                    data = b''
                if not data:
                    time.sleep(0.01)
                    continue
                self.buffer += data
                self._process()
        finally:
            self.close()
            self.remove_link()

    def _drop(self, now: float) -> None:
        self._dropped_once = True
        self.drops += 1
        duration = self.sim.faults.get('link_drop_for', 1.0)
        self.log(f'fault: link drop for {duration:g} s')
        self.close()
        if duration < 0:
            self.stopped.wait()
            return
        self.stopped.wait(duration)
        if not self.stopped.is_set():
            name = self.open()
            self.log(f'fault: link back on {name}')

    def _process(self) -> None:
        while len(self.buffer) >= 2:
            n = self.buffer[0] | (self.buffer[1] << 8)
            if n == 0 or n > MAX_TELEGRAM:
                self.log(f'dropping {len(self.buffer)} bytes: bad length prefix {n}')
                self.buffer = b''
                return
            if len(self.buffer) < 2 + n:
                return
            telegram, self.buffer = self.buffer[2:2 + n], self.buffer[2 + n:]
            reply = self.sim.handle(telegram)
            if reply is None:
                continue
            out = corrupt(reply, self.sim.faults, self.sim.clock())
            try:
                os.write(self.master, out)
            except OSError:
                pass
