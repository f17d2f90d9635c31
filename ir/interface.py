"""The machine-readable interface of generated code (docs/language.md section 14, docs/interface.md).

One document per module, built here from the IR and nowhere else: for each component every PARAM,
INPUT, OUTPUT and STATE with its type, precision, unit (as written and canonical, with the exact
factor and offset to SI), initial value and the bounds simple contract clauses give; each LOOP with
its period; the base tick. Backends only spell it: `document(module, target, spell)` adds the
target's names (a Python attribute, a C struct member) through `spell`, and each backend writes the
result where section 14 says (`__interface__`, `<module>.interface.json`). Whatever binds a
component to the outside reads this document, never the generated code.

Every value is JSON: exact rationals are strings (`"463/900"`), floats are the numbers the
generated code holds (a non-finite value is the string "inf", "-inf" or "nan").
"""

import json
import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction
from functools import lru_cache
from importlib.resources import files
from typing import Any, TypeGuard

from aerolang.ir import nodes
from aerolang.ir.floats import round_binary32, round_binary64
from aerolang.ir.magnitude import PI, Magnitude
from aerolang.ir.ops import Op
from aerolang.ir.types import Bool, Enum, Float, Int, List, Pool, Type
from aerolang.ir.units import BASE_SYMBOLS, Unit, format_dimension, format_unit

SCHEMA_NAME = "aerolang-interface"
# Bumped when a field changes meaning or disappears; a new optional field keeps the version.
SCHEMA_VERSION = 1
KINDS = ("PARAM", "INPUT", "OUTPUT", "STATE")

Json = dict[str, Any]
# (component, field) -> the target's name of that field; None for the target-neutral document
Speller = Callable[[nodes.Component, nodes.Field], str]


def document(
    module: nodes.Module,
    target: str | None = None,
    spell: Speller | None = None,
    access: Callable[[nodes.Component], Json] | None = None,
) -> Json:
    """The interface of `module`. `target` ("py", "c", "fmu") and `spell` (a field's name in that
    target) and `access` (per component: the class or struct and functions) come from a backend;
    without them the document is target-neutral (`aerolangc --emit interface`)."""
    doc: Json = {
        "schema": SCHEMA_NAME,
        "version": SCHEMA_VERSION,
        "module": module.name,
        "source": _file_name(module.source_path),
        "target": target,
        "embedded": module.embedded,
        "components": [
            _component(c, spell, access, {k.name: k.value for k in module.consts})
            for c in module.components
        ],
        "instances": [_instance(module, i) for i in module.instances],
    }
    return doc


def component_document(doc: Json, component: str) -> Json:
    """The same document restricted to one component (a Python class's `__interface__`)."""
    return {**doc, "components": [c for c in doc["components"] if c["name"] == component]}


def to_json(doc: Json) -> str:
    """The document as the files carry it: deterministic, one key order, a final newline."""
    return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"


def json_schema() -> Json:
    """The JSON Schema every interface document validates against (ir/interface.schema.json)."""
    return json.loads((files("aerolang.ir") / "interface.schema.json").read_text("utf-8"))


# --- pieces --------------------------------------------------------------------------------------
def _file_name(path: str) -> str:
    return path.replace("\\", "/").rsplit("/", 1)[-1]


def _component(
    comp: nodes.Component,
    spell: Speller | None,
    access: Callable[[nodes.Component], Json] | None,
    consts: dict[str, nodes.Const],
) -> Json:
    bounds = clause_bounds(comp, consts)
    entry: Json = {
        "name": comp.name,
        "embedded": comp.embedded,
        "base_tick": None if comp.base_tick_seconds is None else _seconds(comp.base_tick_seconds),
        "loops": [
            {"name": loop.name, "period": _seconds(loop.period_seconds), "every": loop.every}
            for loop in comp.loops
        ],
        "signals": [_signal(comp, f, spell, bounds.get(f.name)) for f in comp.fields],
        "instances": [{"name": i.name, "component": i.component} for i in comp.instances],
    }
    if access is not None:
        entry["access"] = access(comp)
    return entry


def _seconds(value: Fraction) -> Json:
    return {"seconds": _fraction(value), "value": float(value)}


def _signal(
    comp: nodes.Component, f: nodes.Field, spell: Speller | None, bounds: Json | None
) -> Json:
    element = f.type.element if isinstance(f.type, (Pool, List)) else f.type
    entry: Json = {
        "name": f.name,
        "kind": f.kind,
        "type": str(f.type),
        "written": f.written,
        "precision": _precision(element),
        "container": _container(f.type),
        "unit": unit_record(element.unit, written_unit(f.written))
        if isinstance(element, Float)
        else (unit_record(Unit(), "1") if isinstance(element, Int) else None),
        "initial": _initial(f, element),
        "bounds": bounds,
        "line": f.span.line,
    }
    if _is_enum(element):
        enum: Any = element  # the v2 ENUM type is recognised by its fields (see _is_enum)
        entry["enum"] = {
            "name": enum.name,
            "module": enum.module,
            "members": list(enum.members),  # the value of each is its index
        }
    if spell is not None:
        entry["symbol"] = spell(comp, f)
    return entry


def _is_enum(t: object) -> bool:
    """An ENUM type (docs/language.md, "ENUM"): a name and its members, valued by index."""
    return hasattr(t, "members") and hasattr(t, "name")


# --- bounds from simple contract clauses ------------------------------------------------------
# Which clauses bound which kinds of field: a REQUIRE is the environment's promise about INPUTs
# and PARAMs; an ENSURE or INVARIANT the component's about what it holds after a step.
_BOUNDING = {
    "REQUIRE": ("INPUT", "PARAM"),
    "ENSURE": ("OUTPUT", "STATE"),
    "INVARIANT": ("OUTPUT", "STATE", "PARAM"),
}
_FLIPPED = {Op.LT: Op.GT, Op.LE: Op.GE, Op.GT: Op.LT, Op.GE: Op.LE, Op.EQ: Op.EQ}


def clause_bounds(comp: nodes.Component, consts: dict[str, nodes.Const]) -> dict[str, Json]:
    """{field: {"min": bound, "max": bound}} from the comparisons of a scalar field with a
    constant (`x <= 30[kt]`, `0.0 < G`, `n == 3`) that a clause states alone or joined by AND;
    the tightest bound wins. Any other clause (OR, NOT, OLD, a FOR range, a function) gives none:
    it still holds, `aerolangc verify` proves it, but it is not a simple bound."""
    fields = {f.name: f for f in comp.fields}
    found: dict[str, dict[str, Json | None]] = {}
    for clause in getattr(comp, "clauses", ()):
        if clause.kind not in _BOUNDING or clause.range is not None:
            continue
        label = f"{clause.kind} at line {clause.span.line}"
        for name, op, value in _comparisons(clause.block, clause.condition, consts):
            f = fields.get(name)
            if (
                f is None
                or f.kind not in _BOUNDING[clause.kind]
                or isinstance(f.type, (Pool, List))
            ):
                continue
            if not isinstance(f.type, (Float, Int)):
                continue
            number = _value(value, f.type)
            entry = found.setdefault(name, {"min": None, "max": None})
            if op in (Op.GE, Op.GT, Op.EQ):
                entry["min"] = _tighter(entry["min"], number, op is not Op.GT, label, lower=True)
            if op in (Op.LE, Op.LT, Op.EQ):
                entry["max"] = _tighter(entry["max"], number, op is not Op.LT, label, lower=False)
    return found


def _comparisons(block: nodes.Block, condition, consts) -> list[tuple[str, Op, Any]]:
    """(field, op, constant) with the field on the left, for a condition that is a comparison or
    an AND of them; [] when any part is something else."""
    made = {
        dest.id: i for i in block.body if isinstance(dest := getattr(i, "dest", None), nodes.Temp)
    }
    if not isinstance(condition, nodes.Temp) or condition.id not in made:
        return []
    instr = made[condition.id]
    if isinstance(instr, nodes.Logical) and instr.op is Op.AND:
        left = _comparisons(block, instr.left, consts)
        right = _comparisons(instr.right_block, instr.right, consts)
        return left + right if left and right else []
    if not isinstance(instr, nodes.BinOp) or instr.op not in _FLIPPED:
        return []
    a, b = instr.left, instr.right
    if _is_own_field(a) and _constant(b, consts) is not None:
        return [(a.name, instr.op, _constant(b, consts))]
    if _is_own_field(b) and _constant(a, consts) is not None:
        return [(b.name, _FLIPPED[instr.op], _constant(a, consts))]
    return []


def _is_own_field(op: nodes.Operand) -> TypeGuard[nodes.FieldRef]:
    return isinstance(op, nodes.FieldRef) and op.path == ()


def _constant(op, consts: dict[str, nodes.Const]):
    if isinstance(op, nodes.Const) and not isinstance(op.value, bool):
        return op.value
    if isinstance(op, nodes.ConstRef) and op.name in consts:
        return consts[op.name].value
    return None


def _tighter(
    old: Json | None, value: Any, inclusive: bool, clause: str, lower: bool
) -> Json | None:
    if isinstance(value, str):  # a non-finite constant bounds nothing useful
        return old
    new = {"value": value, "inclusive": inclusive, "clause": clause}
    if old is None:
        return new
    if value == old["value"]:
        return old if not old["inclusive"] or inclusive else new
    return new if (value > old["value"]) == lower else old


def _precision(t: Type) -> str:
    if _is_enum(t):
        return "ENUM"
    if isinstance(t, Float):
        return f"F{t.bits}"
    if isinstance(t, Int):
        return "I32"
    if isinstance(t, Bool):
        return "BOOL"
    return str(t)


def _container(t: Type) -> Json | None:
    if isinstance(t, Pool):
        return {"kind": "POOL", "size": t.size}
    if isinstance(t, List):
        return {"kind": "LIST", "size": None}
    return None


def _initial(f: nodes.Field, element: Type) -> Any:
    """The value the generated code starts with (a POOL: every element); None for a PARAM without
    a default, which the integrator must set."""
    if f.init is None:
        if f.kind == "PARAM" and not isinstance(f.type, (Pool, List)):
            return None
        return (
            False if isinstance(element, Bool) else 0 if isinstance(element, (Int, Enum)) else 0.0
        )
    return _value(f.init.value, element)


def _value(value: Fraction | int | bool | float, t: Type) -> Any:
    if _is_enum(t):
        return int(value)
    if isinstance(t, Bool):
        return bool(value)
    if isinstance(t, Int):
        return int(value)
    if isinstance(t, Float):
        x = round_binary32(value) if t.bits == 32 else round_binary64(value)
        return x if math.isfinite(x) else ("nan" if math.isnan(x) else "inf" if x > 0 else "-inf")
    return value


def _instance(module: nodes.Module, inst: nodes.Instance) -> Json:
    comp = next(c for c in module.components if c.name == inst.component)
    # a POOL PARAM's argument sets every element: its value is the element's
    types = {f.name: f.type.element if isinstance(f.type, Pool) else f.type for f in comp.fields}
    return {
        "name": inst.name,
        "component": inst.component,
        "params": {name: _value(c.value, types[name]) for name, c in inst.args},
    }


# --- units ---------------------------------------------------------------------------------------
_WRITTEN_UNIT = re.compile(r"@\s*([^,>]*?)\s*(?:[,>]|$)")


def written_unit(written_type: str) -> str:
    """The unit of a declared type as the source spells it: `F32@kt` -> `kt`; `F32` -> `1`."""
    found = _WRITTEN_UNIT.search(written_type)
    return found.group(1) if found else "1"


def unit_record(unit: Unit, written: str) -> Json:
    """Dimension, exact factor and offset of a unit: an SI value is `factor * x + offset`."""
    rational, pi_power = split_factor(unit.scale)
    return {
        "written": written,
        "canonical": format_dimension(unit),
        "dimension": {s: _exponent(e) for s, e in zip(BASE_SYMBOLS, unit.dims) if e != 0},
        "factor": None if rational is None else _fraction(rational),
        "factor_pi": pi_power,
        "factor_value": unit.scale.value(),
        "offset": "0",
        "offset_value": 0.0,
        "point": False,
    }


def split_factor(scale: Magnitude) -> tuple[Fraction | None, int]:
    """A scale as (rational, power of pi) when it is one (every built-in scale is: deg = 1/180 pi);
    (None, 0) for a scale with a root in it (`2^(1/2)`), which only its value can carry."""
    pi_power = Fraction(0)
    rest = []
    for base, e in scale.factors:
        if base == PI:
            pi_power = e
        else:
            rest.append((base, e))
    rational = Magnitude(tuple(rest)).rational
    if rational is None or pi_power.denominator != 1:
        return None, 0
    return rational, int(pi_power)


def _fraction(value: Fraction) -> str:
    return (
        str(value.numerator) if value.denominator == 1 else f"{value.numerator}/{value.denominator}"
    )


def _exponent(e: int | Fraction) -> int | str:
    e = Fraction(e)
    return e.numerator if e.denominator == 1 else _fraction(e)


# --- reading a unit written outside a program (a scenario's "23.3 kt") ---------------------------
class UnitTextError(ValueError):
    """The text is not a unit; the message is the compiler's (E0001/E0107 wording)."""


# A unit is read by the compiler's own parser, as the type of a one-line program, so these
# characters, which would end or change that line, cannot be part of one.
_NOT_IN_UNIT = re.compile(r"[\n\r#=\[\]]")


@lru_cache(maxsize=256)
def read_unit(text: str) -> Unit:
    """The exact unit of a unit expression such as `kt`, `km/h`, `N*m^2`, `1/s`: the grammar of
    docs/language.md section 3 and the compiler's unit table, nothing of its own."""
    from aerolang.frontend import ast
    from aerolang.frontend.parse import parse
    from aerolang.ir.unit_resolve import UnitScope

    from aerolang.diagnostics import Diagnostics
    from aerolang.source import SourceFile

    stripped = text.strip()
    if not stripped or _NOT_IN_UNIT.search(stripped):
        raise UnitTextError(f"{text!r} is not a unit expression")
    diags = Diagnostics()
    tree = parse(SourceFile("<unit>", f"MODULE u\nCONST q: F64@{stripped} = 0\n"), diags)
    decl = tree.items[0] if tree is not None and len(tree.items) == 1 else None
    if (
        diags.has_errors
        or not isinstance(decl, ast.ConstDecl)
        or not isinstance(decl.type, ast.ScalarType)
        or decl.type.unit is None
    ):
        raise UnitTextError(f"{text!r} is not a unit expression")
    unit = UnitScope().resolve(decl.type.unit, diags)
    if unit is None:
        first = diags.sorted()[0]
        hint = next(
            (
                n.message
                for n in first.notes
                if n.kind == "help" and not n.message.startswith("declare it with")
            ),
            None,
        )
        raise UnitTextError(first.message + (f" ({hint})" if hint else ""))
    return unit


# --- converting a value between two units of one dimension -------------------------------------
# pi to 60 digits: a ratio whose pi powers do not cancel (deg to rad) is used to this precision,
# far finer than any binary64 rounding boundary of a real quantity needs.
_PI = Fraction(Decimal("3.14159265358979323846264338327950288419716939937510582097494459"))


class UnitMismatch(ValueError):
    """Two units of different dimensions (or a point and a difference) cannot be converted."""


def _exact(record: Json) -> tuple[Fraction, int]:
    """The record's factor as (rational, power of pi); a factor with a root, by its value."""
    if record["factor"] is None:
        return Fraction(record["factor_value"]), 0
    return Fraction(record["factor"]), int(record["factor_pi"])


@dataclass(frozen=True, slots=True)
class Conversion:
    """y = ratio * x + shift, from one unit record to another of the same dimension, the exact
    result rounded once to binary64 (a point also shifts by the difference of the offsets)."""

    ratio: Fraction
    shift: Fraction

    @staticmethod
    def between(source: Json, target: Json) -> "Conversion":
        """From a value in unit record `source` to one in `target` (unit_record's format)."""
        if source["dimension"] != target["dimension"]:
            raise UnitMismatch(
                f"{source['written']} ({source['canonical']}) and {target['written']} "
                f"({target['canonical']}) are of different dimensions"
            )
        if source["point"] != target["point"]:
            point, other = (source, target) if source["point"] else (target, source)
            raise UnitMismatch(
                f"{point['written']} is a temperature point and {other['written']} is not"
            )
        (fs, ps), (ft, pt) = _exact(source), _exact(target)
        ratio = fs / ft * _PI ** (ps - pt)
        # SI = factor * x + offset on both sides: y = (fs x + os - ot) / ft
        shift = (Fraction(source["offset"]) - Fraction(target["offset"])) / (ft * _PI**pt)
        return Conversion(ratio, shift)

    @property
    def identity(self) -> bool:
        return self.ratio == 1 and self.shift == 0

    def __call__(self, x: float, bits: int = 64) -> float:
        """x converted, the exact result rounded once to binary64, or straight to binary32 for
        an F32 target (never through binary64 first: that would round twice)."""
        if self.identity:
            return float(x)
        if not math.isfinite(x):
            return float(x) * float(self.ratio)  # inf keeps its sign, NaN stays NaN
        exact = Fraction(x) * self.ratio + self.shift
        return round_binary32(exact) if bits == 32 else float(exact)

    def exact(self, x: Fraction) -> float:
        """An exact value (a decimal as written) converted, then rounded once."""
        return float(x * self.ratio + self.shift)


# --- an interface declared by hand (a controller written in Python, a test bench) ---------------
Declared = tuple[str, str, str, str | None, Any]  # (kind, name, precision, unit text, initial)


def declared(
    module: str, component: str, period: Fraction | float | None, signals: list[Declared]
) -> Json:
    """The interface document of a component written by hand, in the same schema as a build's:
    `period` is its one loop's period in seconds (None: no loop); each signal is
    (kind, name, precision, unit as written or None for BOOL, initial value)."""
    entries = []
    for kind, name, precision, unit_text, initial in signals:
        if kind not in KINDS:
            raise ValueError(f"signal {name!r}: kind {kind!r} is not one of {', '.join(KINDS)}")
        unit = None if unit_text is None else unit_record(read_unit(unit_text), unit_text)
        written = precision if unit_text in (None, "1") else f"{precision}@{unit_text}"
        entries.append(
            {
                "name": name,
                "kind": kind,
                "type": precision
                if unit is None
                else f"{precision}@{format_unit(read_unit(unit_text))}",
                "written": written,
                "precision": precision,
                "container": None,
                "unit": unit,
                "initial": initial,
                "bounds": None,
                "line": 1,
            }
        )
    # A float period is read as the decimal it prints as (0.01 is 1/100, not its binary64 value).
    tick = (
        None if period is None else Fraction(repr(period) if isinstance(period, float) else period)
    )
    return {
        "schema": SCHEMA_NAME,
        "version": SCHEMA_VERSION,
        "module": module,
        "source": "",
        "target": "py",
        "embedded": False,
        "components": [
            {
                "name": component,
                "embedded": False,
                "base_tick": None if tick is None else _seconds(tick),
                "loops": []
                if tick is None
                else [{"name": "step", "period": _seconds(tick), "every": 1}],
                "signals": entries,
                "instances": [],
            }
        ],
        "instances": [],
    }
