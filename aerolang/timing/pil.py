"""Processor-in-the-loop: a controller's generated C running on an emulated Cortex-M7
(QEMU's mps2-an500; the Pixhawk 6C's STM32H743 is a Cortex-M7), flown by the simulator
(`aerolang-sim SCENARIO --controller FILE.aero --backend qemu-m7`, docs/timing.md).

The guest is the module's C built as `analyze --cpu cortex-m7` builds it, with a main that
serves steps over semihosting on the console (QEMU's chardev on stdio, so a pair of pipes on the
host; a read blocks the emulated core instead of spinning on a UART): the host sends `S` and the raw little-endian bytes of every
INPUT in declaration order; the guest stores them into the component's struct, calls
`<module>_<Comp>_step()` and answers `R` and the bytes of every OUTPUT. `Q` ends the guest.
Values cross as bits, so the flight is the cffi build's flight bit for bit (both compute in
IEEE binary32/binary64 with the same C; only NaN payloads could differ between x86 and ARM).

The instruction count of each step comes from our QEMU plugin (qemu_call_count.c with `each=1`
prints every call's count), and the static bound of `step()` from the timing analysis of the
same image, so the CSV and the plot put each step's instructions beside the bound.
"""

from __future__ import annotations

import atexit
import os
import select
import struct
import subprocess
import tempfile
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import IO

from aerolang.backends.c import symbols as c_symbols
from aerolang.ir import nodes
from aerolang.ir.types import Bool, Float, Int
from aerolang.timing import analyze, disasm, measure

CPU = "cortex-m7"
MACHINE = "mps2-an500"
CLOCK_HZ = Fraction(480 * 10**6)  # the STM32H743's clock, for the bound in seconds
REPLY_TIMEOUT_S = 30.0

LINK_C = """
/* Semihosting on the console (`:tt`, QEMU's chardev): a read blocks the emulated core until the
 * host writes, so the guest never spins while it waits for the next step. */
#define SYS_OPEN 0x01UL
#define SYS_WRITE 0x05UL
#define SYS_READ 0x06UL

static uint32_t link_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static uint32_t link_in;
static uint32_t link_out;

static void link_open(void)
{
    static const char console[] = ":tt";
    const uint32_t read_args[3] = {(uint32_t)console, 0UL, 3UL};
    const uint32_t write_args[3] = {(uint32_t)console, 4UL, 3UL};
    link_in = link_call(SYS_OPEN, read_args);
    link_out = link_call(SYS_OPEN, write_args);
}

static void link_read(uint8_t *buf, uint32_t n)
{
    uint32_t done = 0UL;
    while (done < n) {
        const uint32_t args[3] = {link_in, (uint32_t)&buf[done], n - done};
        const uint32_t missing = link_call(SYS_READ, args);
        done = n - missing;
    }
}

static void link_write(const uint8_t *buf, uint32_t n)
{
    const uint32_t args[3] = {link_out, (uint32_t)buf, n};
    (void)link_call(SYS_WRITE, args);
}
"""


class PilError(RuntimeError):
    """The guest could not be built or started, or stopped answering."""


@dataclass(frozen=True, slots=True)
class Signal:
    """An INPUT or OUTPUT that crosses the link, in declaration order."""

    name: str
    type: Float | Int | Bool


def _fields(module: nodes.Module, comp: nodes.Component, kind: str) -> list[Signal]:
    out = []
    for f in comp.fields:
        if f.kind != kind:
            continue
        if not isinstance(f.type, (Float, Int, Bool)):
            raise PilError(
                f"{comp.name}.{f.name}: {kind} of type {f.type}: only scalars cross the PIL link"
            )
        out.append(Signal(f.name, f.type))
    return out


def _size(t: Float | Int | Bool) -> int:
    if isinstance(t, Bool):
        return 1
    if isinstance(t, Int):
        return 4
    return t.bits // 8


def _format(t: Float | Int | Bool) -> str:
    if isinstance(t, Bool):
        return "<?"
    if isinstance(t, Int):
        return "<i"
    return "<f" if t.bits == 32 else "<d"


def guest_main(module: nodes.Module, comp: nodes.Component) -> str:
    syms = c_symbols.build(module)
    cs = syms.components[comp.name]
    inputs, outputs = _fields(module, comp, "INPUT"), _fields(module, comp, "OUTPUT")
    n_in = sum(_size(f.type) for f in inputs)
    n_out = 1 + sum(_size(f.type) for f in outputs)
    lines = [f'#include "{syms.header}"', "#include <string.h>", LINK_C, "int main(void);", ""]
    lines += [f"static {cs.c_type} controller;", "", "int main(void)", "{"]
    lines += [
        f"    uint8_t in[{max(n_in, 1)}];",
        f"    uint8_t out[{n_out}];",
        "    uint8_t command;",
    ]
    lines += [
        "    link_open();",
        f"    {cs.init}(&controller);",
        "    for (;;) {",
        "        link_read(&command, 1UL);",
    ]
    lines += [
        "        if (command == (uint8_t)'Q') {",
        "            return 0;",
        "        }",
        *_loop_commands(cs, comp),
    ]
    lines += ["        if (command != (uint8_t)'S') {", "            return 3;", "        }"]
    if n_in:
        lines.append(f"        link_read(in, {n_in}UL);")
    at = 0
    for f in inputs:
        n = _size(f.type)
        member = f"controller.{cs.fields[f.name]}"
        if isinstance(f.type, Bool):
            lines.append(f"        {member} = (in[{at}] != 0U);")
        else:
            lines.append(f"        (void)memcpy(&{member}, &in[{at}], {n}U);")
        at += n
    lines += [f"        {cs.step}(&controller);", "        out[0] = (uint8_t)'R';"]
    at = 1
    for f in outputs:
        n = _size(f.type)
        member = f"controller.{cs.fields[f.name]}"
        if isinstance(f.type, Bool):
            lines.append(f"        out[{at}] = {member} ? 1U : 0U;")
        else:
            lines.append(f"        (void)memcpy(&out[{at}], &{member}, {n}U);")
        at += n
    lines += [f"        link_write(out, {n_out}UL);", "    }", "}", ""]
    return "\n".join(lines)


def _loop_commands(cs: c_symbols.ComponentSymbols, comp: nodes.Component) -> list[str]:
    """`L` and a loop's index runs that loop alone: unused by the simulator, it keeps every
    `_step_<loop>` in the image, so the timing analysis of the image bounds each loop too."""
    out = [
        "        if (command == (uint8_t)'L') {",
        "            uint8_t which;",
        "            link_read(&which, 1UL);",
    ]
    for k, lp in enumerate(comp.loops):
        out += [
            f"            if (which == {k}U) {{",
            f"                {cs.loops[lp.name]}(&controller);",
            "            }",
        ]
    return [*out, "            continue;", "        }"]


class Guest:
    """One running QEMU with the controller; `step(values)` -> (outputs, instructions)."""

    def __init__(self, module: nodes.Module, comp: nodes.Component) -> None:
        self.inputs = _fields(module, comp, "INPUT")
        self.outputs = _fields(module, comp, "OUTPUT")
        self.reply_size = 1 + sum(_size(f.type) for f in self.outputs)
        self._tmp = tempfile.TemporaryDirectory(prefix="aero-pil-")
        work = Path(self._tmp.name)
        syms = c_symbols.build(module)
        step_fn = syms.components[comp.name].step
        try:
            timing = analyze.analyze_module(
                module, CPU, CLOCK_HZ, work=work, main_c=guest_main(module, comp)
            )
        except analyze.BuildError as err:
            raise PilError(f"the controller's C does not build for {CPU}: {err}") from None
        bound = next((c for c in timing.components if c.name == comp.name), None)
        self.step_bound = bound.step.instructions if bound is not None else None
        self.refused = [f"{r.message}: {r.detail}" for r in timing.refused]
        assert timing.elf is not None
        image = disasm.read_image(timing.elf)
        rets = measure.return_sites(image, step_fn)
        plugin = measure.build_plugin(work)
        spec = f"{plugin},each=1,entry={image.functions[step_fn].addr:#x}" + "".join(
            f",ret={r:#x}" for r in rets
        )
        cmd = [
            disasm.tool("qemu-system-arm"), "-M", MACHINE, "-display", "none", "-monitor", "none",
            "-serial", "none", "-semihosting-config", "enable=on,target=native",
            "-kernel", str(timing.elf), "-plugin", spec, "-d", "plugin",
        ]  # fmt: skip
        self.proc = subprocess.Popen(
            cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0
        )
        self._err = b""
        atexit.register(self.close)

    def _read(self, stream: IO[bytes] | None, n: int) -> bytes:
        data = b""
        assert stream is not None  # the pipes of Popen
        fd = stream.fileno()
        while len(data) < n:
            ready, _, _ = select.select([fd], [], [], REPLY_TIMEOUT_S)
            if not ready:
                raise PilError(f"the guest did not answer within {REPLY_TIMEOUT_S} s")
            chunk = os.read(fd, n - len(data))
            if not chunk:
                raise PilError(
                    f"the guest stopped (exit {self.proc.poll()}): {self._stderr_tail()}"
                )
            data += chunk
        return data

    def _stderr_tail(self) -> str:
        err = self.proc.stderr
        try:
            if err is not None and select.select([err.fileno()], [], [], 0.5)[0]:
                self._err += os.read(err.fileno(), 65536)
        except (OSError, ValueError):
            pass
        return self._err.decode(errors="replace").strip()[-500:]

    def _count(self) -> int:
        """The next `call_count: n=N` line of the plugin."""
        while b"\n" not in self._err:
            self._err += self._read(self.proc.stderr, 1)
        line, _, self._err = self._err.partition(b"\n")
        text = line.decode(errors="replace")
        if not text.startswith("call_count: n="):
            raise PilError(f"unexpected output of the QEMU plugin: {text!r}")
        return int(text.removeprefix("call_count: n="))

    def step(self, values: list[object]) -> tuple[list[object], int]:
        frame = b"S" + b"".join(
            struct.pack(_format(f.type), v) for f, v in zip(self.inputs, values, strict=True)
        )
        try:
            assert self.proc.stdin is not None
            self.proc.stdin.write(frame)
        except (BrokenPipeError, OSError):
            raise PilError(f"the guest stopped: {self._stderr_tail()}") from None
        reply = self._read(self.proc.stdout, self.reply_size)
        if reply[:1] != b"R":
            raise PilError(f"unexpected reply from the guest: {reply!r}")
        out, at = [], 1
        for f in self.outputs:
            n = _size(f.type)
            out.append(struct.unpack(_format(f.type), reply[at : at + n])[0])
            at += n
        return out, self._count()

    def close(self) -> None:
        if self.proc.poll() is None:
            try:
                assert self.proc.stdin is not None
                self.proc.stdin.write(b"Q")
                self.proc.wait(timeout=5)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        self._tmp.cleanup()


def controller_class(module: nodes.Module, component: str, document: dict, class_name: str) -> type:
    """A class whose instances drive one guest each, with the attributes the simulator binds
    (the Python access names of the interface document) and `last_step_instructions`."""
    comp = next(c for c in module.components if c.name == component)
    doc_comp = next(c for c in document["components"] if c["name"] == component)
    symbol = {s["name"]: s.get("symbol", s["name"]) for s in doc_comp["signals"]}
    inputs = [symbol.get(f.name, f.name) for f in _fields(module, comp, "INPUT")]
    outputs = [symbol.get(f.name, f.name) for f in _fields(module, comp, "OUTPUT")]
    initial = {
        symbol.get(f.name, f.name): (f.init.value if f.init is not None else 0)
        for f in comp.fields
        if f.kind in ("INPUT", "OUTPUT") and isinstance(f.type, (Float, Int, Bool))
    }

    def __init__(self) -> None:
        self._guest = Guest(module, comp)
        for name, value in initial.items():
            setattr(self, name, value)
        self.last_step_instructions = -1
        self.step_bound_instructions = self._guest.step_bound

    def step(self) -> None:
        values, count = self._guest.step([getattr(self, n) for n in inputs])
        for name, value in zip(outputs, values, strict=True):
            setattr(self, name, value)
        self.last_step_instructions = count

    def close(self) -> None:
        self._guest.close()

    return type(
        class_name,
        (),
        {"__init__": __init__, "step": step, "close": close, "__interface__": document},
    )


def plot_instructions(series, bound: int | None, out: Path, title: str) -> None:
    """Instructions of each controller step on the emulated Cortex-M7 against the static bound."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    counts = np.asarray(series.controller_instructions)
    t = np.asarray(series.t)
    stepped = counts >= 0
    fig, ax = plt.subplots(figsize=(10, 3.6))
    ax.plot(
        t[stepped], counts[stepped], ".", ms=2.5, label="instructions of step() (QEMU, mps2-an500)"
    )
    if bound is not None:
        ax.axhline(bound, color="tab:red", ls="--", label=f"static bound of step(): {bound}")
        ax.set_ylim(0, bound * 1.1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("instructions")
    ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
