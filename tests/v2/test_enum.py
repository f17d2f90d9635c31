"""ENUM (docs/language.md, "ENUM"): a type of its own, == != and assignment only (E0207 otherwise),
an IntEnum in Python, a fixed-width integer with named constants in C; same behaviour everywhere."""

from pathlib import Path

import pytest
from aerolang.backends.c import emit
from aerolang.backends.python.emit import module_text
from engines import compiled, runs, same_everywhere

from aerolang.compiler import compile_source

ROOT = Path(__file__).resolve().parents[2]
ENUMS = (ROOT / "tests" / "programs" / "py" / "enums.aero").read_text()
OFF, STANDBY, ENGAGED, FAULT = range(4)
UP, DOWN = range(2)


@pytest.fixture
def autopilot(tmp_path):
    return runs(ENUMS, "Autopilot", tmp_path, START=STANDBY)


def _step(engines, **inputs):
    for e in engines:
        for name in ("engage", "disengage", "fault"):
            e[name] = inputs.get(name, False)
        e["gear"] = inputs.get("gear", UP)
        e.step()


def test_mode_logic_in_every_engine(autopilot):
    _step(autopilot)
    assert same_everywhere(autopilot, "mode") == STANDBY  # the PARAM START
    _step(autopilot, engage=True, gear=DOWN)
    assert same_everywhere(autopilot, "mode") == STANDBY  # gear down: no engagement
    _step(autopilot, engage=True)
    assert same_everywhere(autopilot, "mode") == ENGAGED
    _step(autopilot)
    _step(autopilot, disengage=True)
    assert same_everywhere(autopilot, "mode") == STANDBY
    _step(autopilot, fault=True)
    _step(autopilot, engage=True)
    assert same_everywhere(autopilot, "mode") == FAULT  # latched
    assert same_everywhere(autopilot, "engaged_steps") == 2
    assert same_everywhere(autopilot, "changes") == 3


def test_python_gives_an_int_enum(tmp_path):
    text = module_text(compiled(ENUMS, "py"), exact=True)
    assert "class Mode(IntEnum):" in text and "    ENGAGED = 2\n" in text
    assert "FIRST = Mode.STANDBY" in text
    namespace: dict = {}
    exec(compile(text, "enums.py", "exec"), namespace)
    ap = namespace["ap"]
    assert ap.mode is namespace["Mode"].OFF and ap.START is namespace["Mode"].STANDBY


def test_c_gives_a_fixed_width_type_and_named_constants():
    header, source = emit.generate(compiled(ENUMS, "c"))
    assert "typedef uint8_t enums_Mode_t;" in header
    assert "#define enums_Mode_FAULT ((enums_Mode_t)3U)" in header
    assert "enums_Mode_t mode;" in header
    assert "self->mode = enums_Mode_FAULT;" in source


def test_a_large_enum_takes_a_wider_type():
    members = " | ".join(f"M{k}" for k in range(300))
    text = f"MODULE big\nENUM Wide = {members}\nCOMPONENT C\n  STATE w: Wide = Wide.M299\nEND\n"
    header, _ = emit.generate(compiled(text, "c"))
    assert "typedef uint16_t big_Wide_t;" in header and "((big_Wide_t)299U)" in header


def _errors(text: str):
    result = compile_source(text.encode(), "t.aero")
    return [
        (d.code, d.span.line, d.span.col) for d in result.diagnostics.items if d.severity == "error"
    ]


PROGRAM = """MODULE t
ENUM Mode = OFF | ON
ENUM Gear = UP | DOWN
COMPONENT C
  STATE m: Mode = Mode.OFF
  STATE g: Gear = Gear.UP
  STATE n: I32 = 0
  LOOP l PERIOD 1[s]
    {stmt}
  END
END
"""


@pytest.mark.parametrize(
    "stmt, col",
    [
        ("IF m == g\n      n = 1\n    END", 10),  # two ENUMs compared: at the operator
        ("IF m < Mode.ON\n      n = 1\n    END", 10),  # order
        ("m = m + Mode.ON", 11),  # arithmetic
        ("m = Mode.MAYBE", 14),  # unknown enumerator: at its name
        ("m = 1", 9),  # a number is not an enumerator
        ("n = m", 9),  # nor an enumerator a number
        ("m = g", 9),  # two ENUMs
        ("IF m == 0\n      n = 1\n    END", 10),
        ("n = I32(m)", 9),
        ("m = -m", 9),
        ("m = max(m, Mode.ON)", 9),
    ],
)
def test_enum_misuse_is_E0207(stmt, col):
    assert _errors(PROGRAM.format(stmt=stmt)) == [("E0207", 9, col)]


def test_enum_type_and_values_in_declarations():
    text = (
        "MODULE t\nENUM Mode = OFF | ON\nCONST START: Mode = Mode.ON\n"
        "COMPONENT C\n  PARAM P: Mode = START\n  OUTPUT o: BOOL = FALSE\n"
        "  PROC flip(x: Mode) -> Mode\n    IF x == Mode.ON\n      RETURN Mode.OFF\n    END\n"
        "    RETURN Mode.ON\n  END\n  LOOP l PERIOD 1[s]\n    LET y: Mode = flip(P)\n"
        "    o = y == Mode.OFF\n  END\nEND\nINSTANCE c: C(P = Mode.OFF)\n"
    )
    assert _errors(text) == []


def test_undefined_type_and_duplicate_enumerator():
    assert _errors("MODULE t\nCOMPONENT C\n  STATE m: Mood = 0\nEND\n") == [("E0200", 3, 12)]
    assert _errors("MODULE t\nENUM Mode = A | B | A\n") == [("E0201", 2, 21)]
    assert _errors("MODULE t\nENUM Mode = A | B\nCONST Mode: I32 = 1\n") == [("E0201", 3, 7)]
