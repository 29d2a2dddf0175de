"""Fault injection shared by the mocks.

Times are seconds on a fault clock: `motion` (default) counts from the first
motion command the mock receives, `start` from the mock's start. A fault at
a negative time (or unset) is off.

Keys: stall_at, slow_at (+ slow_factor), link_drop_at (+ link_drop_for),
garbage_at, truncate_at, low_battery_at (+ low_battery_mv / low_battery_v),
push_at (+ push_dx, push_dy).
"""
from typing import Dict, Optional, Tuple

KNOWN = {
    'stall_at': 'wheels blocked: the base stops moving',
    'slow_at': 'the base moves at slow_factor of the commanded speed',
    'slow_factor': 'speed factor for slow_at (default 0.2)',
    'link_drop_at': 'the link goes away',
    'link_drop_for': 'how long the link stays away (default 1.0 s; < 0: forever)',
    'garbage_at': 'replies/messages become garbage',
    'truncate_at': 'replies/messages become truncated',
    'low_battery_at': 'the battery drops to low_battery_mv / low_battery_v',
    'low_battery_mv': 'NXT battery after low_battery_at (default 5900 mV)',
    'low_battery_v': 'youBot battery after low_battery_at (default 20.0 V)',
    'push_at': 'the robot is pushed once: its true pose jumps by push_dx, push_dy; its odometry does not see it',
    'push_dx': '[m] push along map x (default 0.3, more than half a 0.5 m cell)',
    'push_dy': '[m] push along map y (default 0.0)',
    'clock': 'motion (default) or start',
}
# Keys that are distances, not times: any value is allowed.
NOT_TIMES = ('push_dx', 'push_dy')


class FaultError(ValueError):
    """A bad fault specification; the message names the key and the rule."""


class Faults:
    def __init__(self, spec: Optional[Dict[str, object]] = None, where: str = 'faults') -> None:
        spec = dict(spec or {})
        self.values: Dict[str, float] = {}
        self.clock = str(spec.pop('clock', 'motion'))
        if self.clock not in ('motion', 'start'):
            raise FaultError(f"{where}/clock: '{self.clock}' is invalid; use motion or start")
        for key, value in spec.items():
            if key not in KNOWN:
                raise FaultError(f"{where}/{key}: unknown fault; known: {', '.join(sorted(KNOWN))}")
            try:
                self.values[key] = float(value)
            except (TypeError, ValueError):
                unit = 'metres' if key in NOT_TIMES else 'seconds'
                raise FaultError(f"{where}/{key}: {value!r} is not a number of {unit}") from None
        self.start_time: Optional[float] = None
        self.motion_time: Optional[float] = None
        self.pushed = False

    @staticmethod
    def parse_cli(items) -> Dict[str, object]:
        spec: Dict[str, object] = {}
        for item in items or []:
            if '=' not in item:
                raise FaultError(f"--fault {item}: expected KEY=VALUE, e.g. --fault stall_at=1.0")
            k, v = item.split('=', 1)
            spec[k.strip()] = v.strip()
        return spec

    def started(self, now: float) -> None:
        if self.start_time is None:
            self.start_time = now

    def motion(self, now: float) -> None:
        if self.motion_time is None:
            self.motion_time = now

    def get(self, key: str, default: float) -> float:
        return self.values.get(key, default)

    def elapsed(self, now: float) -> Optional[float]:
        ref = self.motion_time if self.clock == 'motion' else self.start_time
        return None if ref is None else now - ref

    def active(self, key: str, now: float, duration: Optional[float] = None) -> bool:
        """True once the fault's time has come (and, with a duration, until it ends)."""
        at = self.values.get(key, -1.0)
        if at < 0:
            return False
        e = self.elapsed(now)
        if e is None or e < at:
            return False
        return duration is None or duration < 0 or e < at + duration

    def push_due(self, now: float) -> Optional[Tuple[float, float]]:
        """The push displacement (dx, dy) [m] the first time it is due, else None."""
        if self.pushed or not self.active('push_at', now):
            return None
        self.pushed = True
        return self.get('push_dx', 0.3), self.get('push_dy', 0.0)

    def summary(self) -> str:
        if not self.values:
            return 'none'
        return ', '.join(f'{k}={v:g}' for k, v in sorted(self.values.items())) + f' (clock {self.clock})'
