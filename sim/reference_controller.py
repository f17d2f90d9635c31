"""The paper's morphing-wing controller, written by hand in Python with the generated interface.

It is the reference the AeroLang-generated controllers (Python and C) are checked against; it has
exactly their attributes (sim/controller_io.py) and nothing else public, and declares its interface
(`__interface__`, docs/interface.md) in the schema a build carries: the simulator binds it by
name and unit like any generated controller.

- Measurement filter: first-order low-pass on CL and airspeed, time constant FILTER_TIME_CONSTANT,
  discretised by backward Euler, y += a (u - y) with a = T / (tau + T); initialised to the first
  good sample.
- Span: PI on the CL error e = CL_filtered - CL_TARGET (CL too high -> more span, which lowers CL
  in level flight), span_cmd = SPAN_TRIM + KP e + I, I' = KI e integrated by forward Euler.
  Anti-windup by conditional integration: I is frozen while the command sits on a span limit and
  the error pushes further into it. Engagement is bumpless: on the first good sample I is set so
  that span_cmd equals the measured span.
- Camber: scheduled on the filtered airspeed, eta*(V) = 0.18 (1 + 0.1 / ((V / 12)^2 + 0.1)),
  clamped to [CAMBER_MIN, CAMBER_MAX].
- Sensor handling: a NaN, infinite or out-of-range input holds the last good commands and sets
  `fault` (mode FAULT_HOLD) for that step; the filters and the integrator are not updated with it.
"""

from math import isfinite

from aerolang.ir.interface import declared

KP = 0.5  # m per unit CL error
KI = 0.1  # m/s per unit CL error
CL_TARGET = 0.8
SPAN_MIN, SPAN_MAX = 0.7, 1.0  # m
SPAN_TRIM = 0.85  # m, centre of the span travel; cancels out of a bumpless start
CAMBER_MIN, CAMBER_MAX = 0.12, 0.24
FILTER_TIME_CONSTANT = 0.1  # s, far faster than the span loop (time constant ~15 s)

# Plausibility ranges of the sensors; outside them a reading is treated as a sensor fault.
CL_RANGE = (-1.0, 2.5)
AIRSPEED_RANGE = (1.0, 60.0)  # m/s
SPAN_RANGE = (0.6, 1.1)  # m
CAMBER_RANGE = (0.0, 0.4)

MODE_STARTUP, MODE_NORMAL, MODE_FAULT_HOLD = 0, 1, 2


def _within(value: float, bounds: tuple[float, float]) -> bool:
    return isfinite(value) and bounds[0] <= value <= bounds[1]


def camber_schedule(airspeed: float) -> float:
    """eta*(V), clamped to the camber travel."""
    ratio = airspeed / 12.0
    eta = 0.18 * (1.0 + 0.1 / (ratio * ratio + 0.1))
    return min(max(eta, CAMBER_MIN), CAMBER_MAX)


def interface(period: float) -> dict:
    """The interface document of a ReferenceController stepped every `period` seconds."""
    return declared(
        "reference_controller",
        "ReferenceController",
        period,
        [
            ("INPUT", "cl_meas", "F64", "1", 0.0),
            ("INPUT", "airspeed", "F64", "m/s", 0.0),
            ("INPUT", "span_meas", "F64", "m", 0.0),
            ("INPUT", "camber_meas", "F64", "1", 0.0),
            ("OUTPUT", "span_cmd", "F64", "m", SPAN_TRIM),
            ("OUTPUT", "camber_cmd", "F64", "1", camber_schedule(12.0)),
            ("OUTPUT", "fault", "BOOL", None, False),
            ("OUTPUT", "mode", "I32", "1", MODE_STARTUP),
        ],
    )


class ReferenceController:
    """Span PI + camber scheduler, stepped every `period` seconds."""

    __interface__ = interface(0.01)

    def __init__(self, period: float = 0.01):
        if not period > 0.0:
            raise ValueError("controller period must be positive")
        if period != 0.01:
            self.__interface__ = interface(period)
        self._period = period
        self._filter_gain = period / (FILTER_TIME_CONSTANT + period)
        self._cl_filtered = 0.0
        self._airspeed_filtered = 0.0
        self._integral = 0.0
        self._engaged = False
        self.cl_meas = 0.0
        self.airspeed = 0.0
        self.span_meas = 0.0
        self.camber_meas = 0.0
        self.span_cmd = SPAN_TRIM
        self.camber_cmd = camber_schedule(12.0)
        self.fault = False
        self.mode = MODE_STARTUP

    def step(self) -> None:
        good = (
            _within(self.cl_meas, CL_RANGE)
            and _within(self.airspeed, AIRSPEED_RANGE)
            and _within(self.span_meas, SPAN_RANGE)
            and _within(self.camber_meas, CAMBER_RANGE)
        )
        if not good:
            self.fault = True
            self.mode = MODE_FAULT_HOLD
            return
        self.fault = False
        self.mode = MODE_NORMAL
        if not self._engaged:
            self._cl_filtered = self.cl_meas
            self._airspeed_filtered = self.airspeed
        else:
            a = self._filter_gain
            self._cl_filtered += a * (self.cl_meas - self._cl_filtered)
            self._airspeed_filtered += a * (self.airspeed - self._airspeed_filtered)
        error = self._cl_filtered - CL_TARGET
        if not self._engaged:
            self._integral = self.span_meas - SPAN_TRIM - KP * error
            self._engaged = True
        else:
            unclamped = SPAN_TRIM + KP * error + self._integral
            saturated_high = unclamped >= SPAN_MAX and error > 0.0
            saturated_low = unclamped <= SPAN_MIN and error < 0.0
            if not (saturated_high or saturated_low):
                self._integral += KI * error * self._period
        span = SPAN_TRIM + KP * error + self._integral
        self.span_cmd = min(max(span, SPAN_MIN), SPAN_MAX)
        self.camber_cmd = camber_schedule(self._airspeed_filtered)
