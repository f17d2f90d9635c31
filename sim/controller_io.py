"""The controller interface: what the simulator writes, calls and reads.

A controller is any object (a plain Python class, a generated class, or a cffi-loaded C struct
wrapper) with these attributes, used only through getattr/setattr and one method:

    written before each step   cl_meas      measured wing lift coefficient [-]
                               airspeed     measured airspeed [m/s]
                               span_meas    measured span [m]
                               camber_meas  measured camber parameter eta [-]
    called                     step()       once per controller period
    read after each step       span_cmd     commanded span [m]
                               camber_cmd   commanded camber parameter eta [-]
    read if present            fault        bool, the controller's fault flag
                               mode         int, the controller's mode

The simulator calls step() every `simulation.controller_period` seconds (a multiple of dt) and
holds the commands in between (zero-order hold).
"""

import time
from dataclasses import dataclass
from math import isfinite

INPUTS = ("cl_meas", "airspeed", "span_meas", "camber_meas")
OUTPUTS = ("span_cmd", "camber_cmd")
OPTIONAL_OUTPUTS = ("fault", "mode")


class ControllerInterfaceError(TypeError):
    """The object does not have the controller interface; the message names what is missing."""


@dataclass(frozen=True, slots=True)
class Sensors:
    cl_meas: float
    airspeed: float  # m/s
    span_meas: float  # m
    camber_meas: float


@dataclass(frozen=True, slots=True)
class Commands:
    span_cmd: float  # m
    camber_cmd: float
    fault: bool | None  # None when the controller has no `fault` attribute
    mode: int | None  # None when the controller has no `mode` attribute


class ControllerPort:
    """Drives one controller object: writes the sensors, calls step(), reads the commands."""

    __slots__ = ("_has_fault", "_has_mode", "calls", "controller", "step_time")

    def __init__(self, controller: object):
        if not callable(getattr(controller, "step", None)):
            raise ControllerInterfaceError(
                f"controller {type(controller).__name__} has no step() method"
            )
        missing = [name for name in OUTPUTS if not hasattr(controller, name)]
        if missing:
            raise ControllerInterfaceError(
                f"controller {type(controller).__name__} has no output attribute {', '.join(missing)}"
            )
        self.controller = controller
        self._has_fault = hasattr(controller, "fault")
        self._has_mode = hasattr(controller, "mode")
        self.step_time = (
            0.0  # s of wall time inside the controller's step() (its computational cost)
        )
        self.calls = 0

    def exchange(self, sensors: Sensors) -> Commands:
        controller = self.controller
        for name in INPUTS:
            setattr(controller, name, getattr(sensors, name))
        started = time.perf_counter()
        controller.step()
        self.step_time += time.perf_counter() - started
        self.calls += 1
        span_cmd = float(controller.span_cmd)
        camber_cmd = float(controller.camber_cmd)
        return Commands(
            span_cmd,
            camber_cmd,
            bool(controller.fault) if self._has_fault else None,
            int(controller.mode) if self._has_mode else None,
        )


def finite_commands(commands: Commands) -> bool:
    """Both commands are finite numbers (a NaN command is held off the actuators by the simulator)."""
    return isfinite(commands.span_cmd) and isfinite(commands.camber_cmd)
