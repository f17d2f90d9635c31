"""`aerolangc analyze --measure`: the largest instruction count of each LOOP seen under QEMU,
beside the static bound on instructions (docs/timing.md, "Measurement").

One image per program and core holds a main that runs every loop of every component on a table
of INPUT vectors: random ones drawn as the back-to-back harness draws them (moderate values,
then wild exponents, zeros, infinities and NaNs), then adversarial ones, each INPUT in turn at
each special value of its type (signed zeros, infinities, NaN, the largest and smallest normal
and subnormal numbers, huge arguments that take the trigonometric functions into their long
argument reduction, I32 extremes) with the others random, and every INPUT special at once.
STATE carries over from call to call, as in flight. The image is the one the static analysis
reads, so bound and measurement are of the same code. A small QEMU plugin of our own
(qemu_call_count.c) counts the instructions of each call of one function, callees included.
"""

from __future__ import annotations

import re
import struct
import subprocess
from dataclasses import dataclass
from pathlib import Path

from aerolang.backends.c import symbols as c_symbols
from aerolang.ir import nodes
from aerolang.ir.types import Bool, Float, Int
from aerolang.timing import disasm
from aerolang.toolchain import cortexm, harness

PLUGIN_SOURCE = Path(__file__).resolve().parent / "qemu_call_count.c"
RANDOM_VECTORS = 48

SPECIAL_F32 = (0.0, -0.0, float("inf"), -float("inf"), float("nan"), 3.4028234663852886e38,
               1.1754943508222875e-38, 1e-45, 1.1754942106924411e-38, 1e30, -1e30, 1e-30,
               0.9999999, -1.0, 1.5707963, 3.1415927, 88.7, -103.9, 1e10)  # fmt: skip
SPECIAL_F64 = (0.0, -0.0, float("inf"), -float("inf"), float("nan"), 1.7976931348623157e308,
               2.2250738585072014e-308, 5e-324, 2.225073858507201e-308, 1e300, -1e300, 1e-300,
               0.9999999999999999, -1.0, 1.5707963267948966, 3.141592653589793, 709.7, -745.1,
               1e22)  # fmt: skip
SPECIAL_I32 = (0, 1, -1, 7, -7, 2147483647, -2147483648, 1000, -1000)


class MeasureError(RuntimeError):
    pass


@dataclass(frozen=True, slots=True)
class Measured:
    calls: int
    most: int
    least: int


def vectors(subject: harness.Subject) -> list[list[object]]:
    """The INPUT values of every call, in the order of subject.inputs."""
    rng = harness.Xorshift32(subject.seed)
    calm = int(RANDOM_VECTORS * harness.CALM_FRACTION)
    out = [
        [rng.value(v.type, k >= calm, v.small) for v in subject.inputs]
        for k in range(RANDOM_VECTORS)
    ]

    def specials(t: nodes.Scalar, small: bool) -> tuple:
        if isinstance(t, Bool):
            return (False, True)
        if isinstance(t, Int):
            return tuple(range(-10, 11)) if small else SPECIAL_I32
        assert isinstance(t, Float)  # the fields measured are BOOL, I32 or floats
        return SPECIAL_F32 if t.bits == 32 else SPECIAL_F64

    for k, v in enumerate(subject.inputs):
        for special in specials(v.type, v.small):
            row = [rng.value(w.type, False, w.small) for w in subject.inputs]
            row[k] = special
            out.append(row)
    width = max((len(specials(v.type, v.small)) for v in subject.inputs), default=0)
    for j in range(width):
        out.append(
            [specials(v.type, v.small)[j % len(specials(v.type, v.small))] for v in subject.inputs]
        )
    return out


def _literal(value: object, t: nodes.Scalar) -> str:
    if isinstance(t, Bool):
        return "1U" if value else "0U"
    if isinstance(t, Int):
        n = int(value)  # type: ignore[call-overload]
        return "(-2147483647 - 1)" if n == -(2**31) else str(n)
    if isinstance(t, Float) and t.bits == 32:
        return f"0x{struct.unpack('<I', struct.pack('<f', value))[0]:08x}U"
    return f"0x{struct.unpack('<Q', struct.pack('<d', value))[0]:016x}ULL"


def main_c(module: nodes.Module) -> str:
    """A main that runs each loop of each component over its vectors (see the module doc)."""
    syms = c_symbols.build(module)
    subjects = {s.component: s for s in harness.subjects(module) if s.instance is None}
    out = [f'#include "{syms.header}"', "", "int main(void);", ""]
    body: list[str] = []
    for comp in module.components:
        if not comp.loops:
            continue
        cs = syms.components[comp.name]
        subject = subjects[comp.name]
        rows = vectors(subject)
        obj = f"obj_{comp.name}"
        out.append(f"static {cs.c_type} {obj};")
        for k, v in enumerate(subject.inputs):
            if isinstance(v.type, Float):
                ctype = "uint32_t" if v.type.bits == 32 else "uint64_t"
            else:
                ctype = "uint8_t" if isinstance(v.type, Bool) else "int32_t"
            values = ", ".join(_literal(r[k], v.type) for r in rows)
            out.append(f"static const {ctype} in_{comp.name}_{k}[{len(rows)}] = {{{values}}};")
        for lp in comp.loops:
            body.append(f"    {cs.init}(&{obj});")
            body.append(f"    for (i = 0U; i < {len(rows)}U; i++) {{")
            for k, v in enumerate(subject.inputs):
                src = f"in_{comp.name}_{k}[i]"
                dst = f"{obj}.{v.c_path}"
                if isinstance(v.type, Bool):
                    body.append(f"        {dst} = ({src} != 0U);")
                elif isinstance(v.type, Int):
                    body.append(f"        {dst} = {src};")
                else:
                    assert isinstance(v.type, Float)  # the fields measured are BOOL, I32 or floats
                    bits, ftype = (
                        ("uint32_t", "float32_t")
                        if v.type.bits == 32
                        else ("uint64_t", "float64_t")
                    )
                    body.append(
                        f"        {{ union {{ {bits} u; {ftype} f; }} pun; pun.u = {src}; {dst} = pun.f; }}"
                    )
            body.append(f"        {cs.loops[lp.name]}(&{obj});")
            body.append("    }")
        body.append(f"    {cs.step}(&{obj});  /* linked, so that it is analysed */")
    out += ["", "int main(void)", "{", "    uint32_t i;", *body, "    return 0;", "}", ""]
    return "\n".join(out)


def build_plugin(work: Path) -> Path:
    plugin = work / "libqemu_call_count.so"
    if not plugin.exists():
        done = subprocess.run(
            [disasm.tool("gcc"), "-shared", "-fPIC", "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(plugin), str(PLUGIN_SOURCE)],
            capture_output=True, text=True, check=False,
        )  # fmt: skip
        if done.returncode != 0:
            raise MeasureError(f"building the QEMU call-count plugin failed: {done.stderr.strip()}")
    return plugin


def return_sites(image: disasm.Image, function: str) -> list[int]:
    """Addresses right after each call of `function` from main."""
    target = image.functions[function].addr
    main = image.functions["main"]
    return [
        i.addr + i.size
        for a, i in image.insns.items()
        if main.addr <= a < main.addr + main.size and i.base == "bl" and i.target == target
    ]


def measure(
    elf: Path, image: disasm.Image, function: str, work: Path, timeout_s: float = 120.0
) -> Measured:
    rets = return_sites(image, function)
    if not rets:
        raise MeasureError(f"no call of {function} in the measurement main")
    spec = f"{build_plugin(work)},entry={image.functions[function].addr:#x}" + "".join(
        f",ret={r:#x}" for r in rets
    )
    try:
        code, output = cortexm.run_qemu(elf, timeout_s=timeout_s, plugin=spec)
    except cortexm.CortexMError as err:
        raise MeasureError(str(err)) from None
    m = re.search(r"call_count: calls=(\d+) max=(\d+) min=(\d+)", output)
    if code != 0 or m is None:
        raise MeasureError(
            f"the measurement run of {function} failed (exit {code}): {output.strip()[-400:]}"
        )
    return Measured(int(m.group(1)), int(m.group(2)), int(m.group(3)))
