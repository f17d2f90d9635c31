"""Level flight: the wing carries the weight, L = W, at the scheduled airspeed.

The vehicle holds altitude, so at every instant the angle of attack is trimmed for L = W and the
wing's lift coefficient is fixed by the airspeed and the span alone,

    CL = 2 W / (rho V^2 S(b)),   S(b) = b c_mean  (c_mean = 0.2 m: the chord law stretches with b).

A rigid wing therefore drifts off its efficient CL when V changes, and span morphing brings CL
back. Mass 1.25 kg (W = 12.26 N): with rho = 1.225 kg/m^3 the paper's mean span 0.871 m at CL 0.8
and 12 m/s implies W = 0.5 rho V^2 b c_mean CL = 12.29 N (CASE_STUDY.md).

Airspeed schedule: 12 m/s, +1 m/s at 30 s, -1.5 m/s at 80 s (to 11.5 m/s). The span that trims CL*
= 0.8 is b*(V) = 2 W / (rho V^2 c_mean CL*): 0.868 m at 12 m/s, 0.740 m at 13 m/s and 0.946 m at
11.5 m/s. Level flight at CL* is possible only for V in [11.18, 13.37] m/s (b* = 1.0 and 0.7 m), so
the steps go both ways and each needs 85-60 % of the span travel left on its side, without
saturating: a gust-sized disturbance the morphing can absorb, not one that ends on a stop.
"""

from dataclasses import dataclass

import numpy as np
from aerolang.sim.planform import Planform
from aerolang.sim.scenario import FlightConfig, WingConfig


@dataclass(frozen=True, slots=True)
class AirspeedSchedule:
    """Piecewise-constant airspeed: `initial` m/s, then `speeds[i]` from `times[i]` s on."""

    initial: float
    times: tuple[float, ...]
    speeds: tuple[float, ...]

    @classmethod
    def from_config(cls, flight: FlightConfig) -> "AirspeedSchedule":
        return cls(
            flight.airspeed,
            tuple(s.time for s in flight.steps),
            tuple(s.airspeed for s in flight.steps),
        )

    def __call__(self, t: float) -> float:
        """Airspeed at time t; a step takes effect at its own time (to within 1 ns of rounding)."""
        index = int(np.searchsorted(self.times, t + 1e-9, side="right"))
        return self.initial if index == 0 else self.speeds[index - 1]


def dynamic_pressure(rho: float, airspeed: float) -> float:
    """q = rho V^2 / 2, Pa."""
    return 0.5 * rho * airspeed * airspeed


def level_flight_cl(weight: float, rho: float, airspeed: float, area: float) -> float:
    """CL = 2 W / (rho V^2 S)."""
    return weight / (dynamic_pressure(rho, airspeed) * area)


def planform(wing: WingConfig, span: float) -> Planform:
    """The case-study planform at span b (chord law stretched with the span)."""
    return Planform(
        span=span, root_chord=wing.root_chord, taper=wing.taper, elastic_axis=wing.elastic_axis
    )


def trim_span(wing: WingConfig, weight: float, rho: float, airspeed: float, cl: float) -> float:
    """The span b at which level flight at `airspeed` has lift coefficient `cl`, m.

    S(b) = b c_mean with c_mean independent of b, so b = 2 W / (rho V^2 c_mean CL).
    """
    mean_chord = planform(wing, 1.0).mean_chord
    return weight / (dynamic_pressure(rho, airspeed) * mean_chord * cl)
