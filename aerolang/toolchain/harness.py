"""Back-to-back runs of one program: the same varied inputs, step after step, in every build,
and a trace of the bits of every OUTPUT and STATE after each step.

The inputs come from a xorshift32 generator written twice, here and in the C harness main this
module generates, so the Python backend, the cffi build and the Cortex-M build (under QEMU, no
input data to transfer) see identical values. Values are built from bit patterns: the first 80 %
of the steps use moderate magnitudes (a controller doing its job), the rest also draws huge and
tiny exponents, zeros, infinities and NaNs. A trace line holds one token per value: 8 or 16 hex
digits of a float's bits, 8 of an I32, 0/1 of a BOOL; every NaN is the token `nan`, since
NaN payloads differ between x86 and ARM (docs/language.md, "Execution model": NaNs compare by class).
"""

import struct
from dataclasses import dataclass

from aerolang.backends.c import symbols as sym
from aerolang.backends.c.literals import c_type
from aerolang.backends.c.operands import operands
from aerolang.backends.python.emit import ModuleEmitter
from aerolang.ir import nodes
from aerolang.ir.types import Bool, Enum, Float, Int, Pool
from aerolang.ir.walk import instructions

CALM_FRACTION = 0.8
SPECIAL_F32 = (
    0x00000000,
    0x80000000,
    0x7F800000,
    0xFF800000,
    0x7FC00000,
    0x7F7FFFFF,
    0x00000001,
    0x80800000,
)
SPECIAL_F64 = (
    0x0,
    0x8000000000000000,
    0x7FF0000000000000,
    0xFFF0000000000000,
    0x7FF8000000000000,
    0x7FEFFFFFFFFFFFFF,
    0x1,
    0x8010000000000000,
)


@dataclass(frozen=True, slots=True)
class Value:
    """One traced or driven scalar: its path of struct members / Python attributes, its type."""

    c_path: str  # e.g. `lp.out`, `buf[3]`
    py_path: tuple  # attribute names, then an int index for a POOL element
    type: nodes.Scalar
    small: bool = False  # an I32 that bounds a FOR: drawn from -10..10 only


@dataclass(frozen=True, slots=True)
class ProcDrive:
    """A PROC called once per step of a component without LOOPs."""

    name: str
    py_name: str
    params: tuple[nodes.Scalar, ...]
    small: tuple[bool, ...]  # per parameter: it bounds a FOR
    result: nodes.Scalar | None


@dataclass(frozen=True, slots=True)
class Subject:
    """A component driven from its initial state: a fresh object, or a module-level INSTANCE."""

    component: str
    instance: str | None
    seed: int
    inputs: tuple[Value, ...]
    traced: tuple[Value, ...]
    procs: tuple[ProcDrive, ...]  # only for a component without LOOPs

    @property
    def tokens(self) -> tuple[nodes.Scalar, ...]:
        """The type of each token of a trace line: PROC results, then the traced fields."""
        return tuple(d.result for d in self.procs if d.result is not None) + tuple(
            v.type for v in self.traced
        )


class Xorshift32:
    def __init__(self, seed: int):
        self.state = seed & 0xFFFFFFFF or 1

    def next(self) -> int:
        x = self.state
        x ^= (x << 13) & 0xFFFFFFFF
        x ^= x >> 17
        x ^= (x << 5) & 0xFFFFFFFF
        self.state = x
        return x

    def value(self, t: nodes.Scalar, wild: bool, small: bool = False):
        """The next input of type t (the C harness's gen_* functions do the same draws)."""
        if isinstance(t, Bool):
            return (self.next() & 1) == 1
        if isinstance(t, Enum):
            return self.next() % len(t.members)
        if isinstance(t, Int) and small:
            return int(self.next() % 21) - 10
        if isinstance(t, Int):
            kind = self.next() % 4
            raw = self.next()
            if kind == 0:
                return raw - (1 << 32) if raw >= 1 << 31 else raw
            return int(raw % 21) - 10
        bits = _float_bits(self, t.bits, wild)
        if t.bits == 32:
            return struct.unpack("<f", struct.pack("<I", bits))[0]
        return struct.unpack("<d", struct.pack("<Q", bits))[0]


def _float_bits(rng: Xorshift32, width: int, wild: bool) -> int:
    kind = rng.next() % 8
    if wild and kind == 0:
        table = SPECIAL_F32 if width == 32 else SPECIAL_F64
        return table[rng.next() % 8]
    sign = rng.next() & 1
    span = rng.next()
    if wild and kind == 1:
        exponent = span % (254 if width == 32 else 2046) + 1  # any normal binade
    else:
        exponent = span % 12 - 8 + (127 if width == 32 else 1023)  # 2^-8 .. 2^3
    if width == 32:
        return (sign << 31) | (exponent << 23) | (rng.next() & 0x7FFFFF)
    high = rng.next() & 0xFFFFF
    return (sign << 63) | (exponent << 52) | (high << 32) | rng.next()


def subjects(module: nodes.Module) -> list[Subject]:
    """Every component, fresh (one without LOOPs is driven through its PROCs), and every
    module-level INSTANCE of a component with LOOPs."""
    symbols = sym.build(module)
    py = ModuleEmitter(module, exact=True)
    comps = {c.name: c for c in module.components}
    chosen = [(c.name, None) for c in module.components if c.loops or c.procs]
    chosen += [(i.component, i.name) for i in module.instances if comps[i.component].loops]
    found = []
    for k, (name, instance) in enumerate(chosen):
        comp = comps[name]
        bounds = _loop_bounds(comp)
        inputs = tuple(
            Value(
                v.c_path,
                v.py_path,
                v.type,
                v.py_path[-1] in {py.names[name][b] for b in bounds if b in _field_names(comp)},
            )
            for v in _values(comp, comps, symbols, py, ("INPUT",), recurse=False)
        )
        traced = tuple(_values(comp, comps, symbols, py, ("OUTPUT", "STATE"), recurse=True))
        procs = (
            ()
            if comp.loops
            else tuple(
                ProcDrive(
                    p.name,
                    py.names[name][p.name],
                    tuple(q.type for q in p.params),
                    tuple(q.name in bounds for q in p.params),
                    p.result,
                )
                for p in comp.procs
            )
        )
        seed = 0x9E3779B9 ^ (0x85EBCA6B * (k + 1)) & 0xFFFFFFFF
        found.append(Subject(name, instance, seed, inputs, traced, procs))
    return found


def _field_names(comp: nodes.Component) -> set[str]:
    return {f.name for f in comp.fields}


def _loop_bounds(comp: nodes.Component) -> set[str]:
    """Names of the locals and fields a FOR's bounds are computed from: a full-range I32 there
    would make one step run for 2^31 iterations."""
    names: set[str] = set()
    for body in [p.body for p in comp.procs] + [loop.body for loop in comp.loops]:
        for i in instructions(body):
            if isinstance(i, nodes.For):
                ops = [i.start, i.stop] + [
                    op for j in instructions(i.bounds_block) for op in operands(j)
                ]
                names |= {op.name for op in ops if isinstance(op, (nodes.Local, nodes.FieldRef))}
    return names


def _values(comp, comps, symbols, py, kinds, recurse, c_prefix="", py_prefix=()):
    cs = symbols.components[comp.name]
    names = py.names[comp.name]
    for f in comp.fields:
        if f.kind not in kinds:
            continue
        c_name = c_prefix + cs.fields[f.name]
        py_name = py_prefix + (names[f.name],)
        if isinstance(f.type, Pool):
            for k in range(f.type.size):
                yield Value(f"{c_name}[{k}]", py_name + (k,), f.type.element)
        else:
            yield Value(c_name, py_name, f.type)
    if recurse:
        for inst in comp.instances:
            yield from _values(
                comps[inst.component],
                comps,
                symbols,
                py,
                kinds,
                True,
                f"{c_prefix}{cs.instances[inst.name].c_name}.",
                py_prefix + (names[inst.name],),
            )


# --- Python side (Python backend or cffi objects) -------------------------------------------


def token(value, t: nodes.Scalar) -> str:
    if isinstance(t, Bool):
        return "1" if value else "0"
    if isinstance(t, (Int, Enum)):
        return format(value & 0xFFFFFFFF, "08x")
    if value != value:
        return "nan"
    if t.bits == 32:
        return format(struct.unpack("<I", struct.pack("<f", value))[0], "08x")
    return format(struct.unpack("<Q", struct.pack("<d", value))[0], "016x")


def _get(obj, path):
    for part in path:
        obj = obj[part] if isinstance(part, int) else getattr(obj, part)
    return obj


def _set(obj, path, value):
    for part in path[:-1]:
        obj = getattr(obj, part)
    setattr(obj, path[-1], value)


def run_python(obj, subject: Subject, steps: int) -> list[str]:
    """Drive an object with the Python backend's interface; one trace line per step."""
    rng = Xorshift32(subject.seed)
    calm = int(steps * CALM_FRACTION)
    lines = []
    for k in range(steps):
        wild = k >= calm
        for v in subject.inputs:
            _set(obj, v.py_path, rng.value(v.type, wild, v.small))
        tokens = []
        if subject.procs:
            for drive in subject.procs:
                args = [rng.value(t, wild, small) for t, small in zip(drive.params, drive.small)]
                result = getattr(obj, drive.py_name)(*args)
                if drive.result is not None:
                    tokens.append(token(result, drive.result))
        else:
            obj.step()
        tokens += [token(_get(obj, v.py_path), v.type) for v in subject.traced]
        lines.append(" ".join(tokens))
    return lines


def canonical(line: str, subject: Subject) -> str:
    """A trace line printed by the C harness, with every NaN written as `nan`."""
    out = []
    for text, t in zip(line.split(), subject.tokens):
        if isinstance(t, Float):
            bits = int(text, 16)
            width = t.bits
            exp_mask = (0xFF << 23) if width == 32 else (0x7FF << 52)
            frac_mask = (1 << (23 if width == 32 else 52)) - 1
            if bits & exp_mask == exp_mask and bits & frac_mask:
                text = "nan"
        out.append(text)
    return " ".join(out)


# --- the C harness main ----------------------------------------------------------------------


def harness_main(module: nodes.Module, chosen: list[Subject], steps: int) -> str:
    """C source of a `main` that runs every subject for `steps` steps and writes its trace
    through semihost_write (bare metal) or the host shim; no stdio, no heap."""
    symbols = sym.build(module)
    calm = int(steps * CALM_FRACTION)
    out = [HARNESS_PRELUDE.replace("@HEADER@", f"{module.name}.h")]
    body = []
    for k, s in enumerate(chosen):
        cs = symbols.components[s.component]
        if s.instance is None:
            out.append(f"static {cs.c_type} subject_{k};")
            target = f"subject_{k}"
            body.append(f"    {cs.init}(&{target});")
        else:
            target = symbols.instances[s.instance].c_name
            body.append(f"    {symbols.init}();")
        body.append(f"    rng_state = {s.seed}U;")
        body.append(f"    for (step = 0; step < {steps}; step++) {{")
        body.append(f"        const int wild = (step >= {calm}) ? 1 : 0;")
        body.append("        (void)wild;")
        for v in s.inputs:
            body.append(f"        {target}.{v.c_path} = {_generator(v.type, v.small)};")
        if s.procs:
            body += _proc_calls(s, cs, target)
        else:
            body.append(f"        {cs.step}(&{target});")
        for v in s.traced:
            body.append(f"        {_printer(v.type, f'{target}.{v.c_path}')};")
        body.append("        put_char('\\n');")
        body.append("    }")
        body.append('    put_text("end\\n");')
    out.append("\nint main(void)\n{\n    uint32_t step;")
    if not chosen:
        out.append("    (void)step;")
    out += body
    out.append("    flush_out();\n    return 0;\n}\n")
    return "\n".join(out)


def _proc_calls(s: Subject, cs: sym.ComponentSymbols, target: str) -> list[str]:
    """One harness step of a component without LOOPs: every PROC once, its arguments drawn
    into locals first (C leaves the evaluation order of a call's arguments unspecified; the
    Python side draws left to right), its result printed before the fields."""
    lines = []
    for drive in s.procs:
        ps = cs.procs[drive.name]
        lines.append("        {")
        args = [f"&{target}"] if ps.takes_self else []
        for j, (t, small) in enumerate(zip(drive.params, drive.small)):
            lines.append(f"            const {c_type(t)} a{j} = {_generator(t, small)};")
            args.append(f"a{j}")
        call = f"{ps.c_name}({', '.join(args)})"
        lines.append(
            f"            {_printer(drive.result, call) if drive.result is not None else call};"
        )
        lines.append("        }")
    return lines


def _generator(t: nodes.Scalar, small: bool = False) -> str:
    if isinstance(t, Bool):
        return "gen_bool()"
    if isinstance(t, Enum):
        return f"({c_type(t)})(next_u32() % {len(t.members)}U)"
    if isinstance(t, Int):
        return "gen_small_i32()" if small else "gen_i32()"
    return f"gen_f{t.bits}(wild)"


def _printer(t: nodes.Scalar, expr: str) -> str:
    if isinstance(t, Enum):
        return f"put_i32((int32_t){expr})"
    return {
        "bool": f"put_bool({expr})",
        "int32_t": f"put_i32({expr})",
        "float32_t": f"put_f32({expr})",
        "float64_t": f"put_f64({expr})",
    }[c_type(t)]


HARNESS_PRELUDE = r"""/* Back-to-back harness generated by aerolang.toolchain.harness: drives the generated code
   with xorshift32 inputs and prints the bits of every OUTPUT and STATE after each step.
   (static inline: a program without F64 or I32 inputs leaves some helpers unused) */
#include <stdint.h>
#include <string.h>

#include "semihost.h"
#include "@HEADER@"

static char out_buf[2048];
static uint32_t out_len;
static uint32_t rng_state;

static void flush_out(void)
{
    out_buf[out_len] = '\0';
    semihost_write(out_buf);
    out_len = 0U;
}

static void put_char(char c)
{
    if (out_len == (uint32_t)(sizeof(out_buf) - 1U)) {
        flush_out();
    }
    out_buf[out_len] = c;
    out_len++;
}

static inline void put_text(const char *text)
{
    while (*text != '\0') {
        put_char(*text);
        text++;
    }
}

static void put_hex(uint64_t v, uint32_t digits)
{
    static const char hex_digits[17] = "0123456789abcdef";
    uint32_t i;
    for (i = 0U; i < digits; i++) {
        put_char(hex_digits[(v >> (4U * (digits - 1U - i))) & 0xFU]);
    }
    put_char(' ');
}

static inline void put_f32(float32_t x)
{
    uint32_t bits;
    memcpy(&bits, &x, sizeof bits);
    put_hex((uint64_t)bits, 8U);
}

static inline void put_f64(float64_t x)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    put_hex(bits, 16U);
}

static inline void put_i32(int32_t x)
{
    put_hex((uint64_t)(uint32_t)x, 8U);
}

static inline void put_bool(bool x)
{
    put_char(x ? '1' : '0');
    put_char(' ');
}

static uint32_t next_u32(void)
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    rng_state = x;
    return x;
}

static const uint32_t special_f32[8] = {0x00000000U, 0x80000000U, 0x7F800000U, 0xFF800000U,
                                        0x7FC00000U, 0x7F7FFFFFU, 0x00000001U, 0x80800000U};
static const uint64_t special_f64[8] = {0x0ULL, 0x8000000000000000ULL, 0x7FF0000000000000ULL,
                                        0xFFF0000000000000ULL, 0x7FF8000000000000ULL,
                                        0x7FEFFFFFFFFFFFFFULL, 0x1ULL, 0x8010000000000000ULL};

static inline float32_t gen_f32(int wild)
{
    const uint32_t kind = next_u32() % 8U;
    uint32_t bits;
    float32_t x;
    if ((wild != 0) && (kind == 0U)) {
        bits = special_f32[next_u32() % 8U];
    } else {
        const uint32_t sign = next_u32() & 1U;
        const uint32_t span = next_u32();
        const uint32_t exponent = ((wild != 0) && (kind == 1U)) ? (span % 254U + 1U) : (span % 12U - 8U + 127U);
        bits = (sign << 31) | (exponent << 23) | (next_u32() & 0x7FFFFFU);
    }
    memcpy(&x, &bits, sizeof x);
    return x;
}

static inline float64_t gen_f64(int wild)
{
    const uint32_t kind = next_u32() % 8U;
    uint64_t bits;
    float64_t x;
    if ((wild != 0) && (kind == 0U)) {
        bits = special_f64[next_u32() % 8U];
    } else {
        const uint64_t sign = (uint64_t)(next_u32() & 1U);
        const uint32_t span = next_u32();
        const uint64_t exponent = ((wild != 0) && (kind == 1U)) ? (uint64_t)(span % 2046U + 1U)
                                                               : (uint64_t)(span % 12U - 8U + 1023U);
        const uint64_t high = (uint64_t)(next_u32() & 0xFFFFFU);
        const uint64_t low = (uint64_t)next_u32();
        bits = (sign << 63) | (exponent << 52) | (high << 32) | low;
    }
    memcpy(&x, &bits, sizeof x);
    return x;
}

static inline int32_t gen_i32(void)
{
    const uint32_t kind = next_u32() % 4U;
    const uint32_t raw = next_u32();
    int32_t r;
    if (kind == 0U) {
        r = (int32_t)raw;
    } else {
        r = (int32_t)(raw % 21U) - 10;
    }
    return r;
}

static inline int32_t gen_small_i32(void)
{
    return (int32_t)(next_u32() % 21U) - 10;
}

static inline bool gen_bool(void)
{
    return (next_u32() & 1U) == 1U;
}
"""

HOST_SEMIHOST = r"""/* Host stand-in for the bare-metal semihosting calls the harness uses. */
#include <stdio.h>

#include "semihost.h"

void semihost_write(const char *text)
{
    (void)fputs(text, stdout);
}
"""
