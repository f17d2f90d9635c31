"""The interface of generated code (docs/interface.md): one document from the IR, valid against
the JSON Schema for every program and every target, carried by each build where section 14 says."""

import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import jsonschema
import pytest
from aerolang.backends.c.emit import emit_module as emit_c
from aerolang.backends.c.emit import interface_document as c_document
from aerolang.backends.python.emit import ModuleEmitter
from aerolang.backends.python.emit import emit_module as emit_py
from aerolang.ir import interface

from aerolang.compiler import compile_source

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted((ROOT / "examples").glob("*.aero")) + sorted(
    (ROOT / "tests" / "programs").glob("*/*.aero")
)
SCHEMA = interface.json_schema()


def _module(source: bytes | Path, target: str | None = None):
    data = source.read_bytes() if isinstance(source, Path) else source
    result = compile_source(data, str(source) if isinstance(source, Path) else "m.aero", target)
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    return result.module


def _documents(module):
    return {
        "neutral": interface.document(module),
        "py": ModuleEmitter(module, False).interface(),
        "py-exact": ModuleEmitter(module, True).interface(),
        "c": c_document(module),
    }


def _neutral(doc: dict) -> dict:
    """What every spelling shares: the document without the target's names."""
    return {
        **doc,
        "target": None,
        "components": [
            {
                **{k: v for k, v in c.items() if k != "access"},
                "signals": [{k: v for k, v in s.items() if k != "symbol"} for s in c["signals"]],
            }
            for c in doc["components"]
        ],
    }


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_spelling_validates_and_says_the_same(source):
    module = _module(source, "c") if source.parent.name != "py" else _module(source)
    docs = _documents(module)
    for doc in docs.values():
        jsonschema.validate(doc, SCHEMA)
        assert json.loads(interface.to_json(doc)) == doc  # JSON all the way down
    for name, doc in docs.items():
        assert _neutral(doc) == docs["neutral"], name


def test_the_schema_refuses_a_broken_document():
    doc = interface.document(_module(ROOT / "examples" / "pitch.aero"))
    signal = doc["components"][0]["signals"][0]
    for broken in (
        {**doc, "version": 2},
        {**doc, "components": [{**doc["components"][0], "signals": [{**signal, "unit": {}}]}]},
        {**doc, "components": [{**doc["components"][0], "signals": [{**signal, "kind": "LET"}]}]},
    ):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(broken, SCHEMA)


PROGRAM = b"""MODULE boundary
COMPONENT Wing
  PARAM GAIN: F32@1/s = 0.1[1/s]
  PARAM LIMIT: F64@deg
  INPUT airspeed: F32@kt
  INPUT shaft: F64@rpm
  OUTPUT span_cmd: F32@mm = 700[mm]
  OUTPUT ok: BOOL = TRUE
  STATE count: I32 = 3
  STATE history: POOL<F32@ft, 4> = 1.5[ft]
  LOOP fast PERIOD 10[ms]
    count = count + 1
  END
  LOOP slow PERIOD 0.025[s]
    span_cmd = span_cmd
  END
END
INSTANCE wing: Wing(LIMIT = 30[deg])
"""


def test_fields_units_initial_values_loops_and_base_tick():
    doc = interface.document(_module(PROGRAM, "c"))
    (comp,) = doc["components"]
    assert comp["base_tick"] == {"seconds": "1/200", "value": 0.005}
    assert [(lp["name"], lp["period"]["seconds"], lp["every"]) for lp in comp["loops"]] == [
        ("fast", "1/100", 2),
        ("slow", "1/40", 5),
    ]
    s = {x["name"]: x for x in comp["signals"]}
    assert [x["kind"] for x in comp["signals"]] == [
        "PARAM", "PARAM", "INPUT", "INPUT", "OUTPUT", "OUTPUT", "STATE", "STATE",
    ]  # fmt: skip
    kt = s["airspeed"]["unit"]
    assert (kt["written"], kt["canonical"], kt["dimension"]) == ("kt", "m/s", {"m": 1, "s": -1})
    assert Fraction(kt["factor"]) == Fraction(1852, 3600) and kt["factor_pi"] == 0
    rpm = s["shaft"]["unit"]
    assert (rpm["factor"], rpm["factor_pi"], rpm["dimension"]) == ("1/30", 1, {"s": -1})
    assert s["LIMIT"]["initial"] is None  # no default: the integrator sets it
    assert s["span_cmd"]["initial"] == 700.0 and s["span_cmd"]["unit"]["factor"] == "1/1000"
    assert s["ok"]["unit"] is None and s["ok"]["initial"] is True and s["ok"]["precision"] == "BOOL"
    assert s["count"]["unit"]["canonical"] == "1" and s["count"]["initial"] == 3
    assert s["history"]["container"] == {"kind": "POOL", "size": 4}
    assert s["history"]["initial"] == 1.5 and s["history"]["unit"]["written"] == "ft"
    assert s["GAIN"]["initial"] == float(__import__("numpy").float32(0.1))  # the binary32 held
    assert doc["instances"] == [{"name": "wing", "component": "Wing", "params": {"LIMIT": 30.0}}]


def test_keywords_are_spelled_per_target():
    source = b"MODULE k\nCOMPONENT C\n  INPUT lambda: F32@m\n  OUTPUT int: F32@m = 0\nEND\n"
    module = _module(source, "c")
    py = {
        s["name"]: s["symbol"]
        for s in ModuleEmitter(module, False).interface()["components"][0]["signals"]
    }
    c = {s["name"]: s["symbol"] for s in c_document(module)["components"][0]["signals"]}
    assert py == {"lambda": "lambda_", "int": "int_"}
    assert c["lambda"] == "lambda" and c["int"] != "int"  # `int` is reserved in C


def test_each_build_carries_it(tmp_path):
    module = _module(PROGRAM, "c")
    (py_file,) = emit_py(module, tmp_path / "py", exact=True)
    namespace: dict = {}
    exec(compile(py_file.read_text(), str(py_file), "exec"), namespace)
    carried = namespace["Wing"].__interface__
    jsonschema.validate(carried, SCHEMA)
    assert carried == ModuleEmitter(module, True).interface()  # one component: the whole document
    written = emit_c(module, tmp_path / "c")
    path = tmp_path / "c" / "boundary.interface.json"
    assert path in written and (tmp_path / "c" / "boundary.h") in written
    assert json.loads(path.read_text()) == c_document(module)


def test_cli_emit_interface(tmp_path):
    source = tmp_path / "boundary.aero"
    source.write_bytes(PROGRAM)
    run = [sys.executable, "-m", "aerolang.cli", str(source), "--emit", "interface"]
    neutral = subprocess.run(run, capture_output=True, text=True, check=True).stdout
    assert json.loads(neutral) == interface.document(_module(source))
    c = subprocess.run(run + ["--target", "c"], capture_output=True, text=True, check=True)
    subprocess.run(
        [sys.executable, "-m", "aerolang.cli", str(source), "--target", "c", "-o", str(tmp_path)],
        check=True,
        capture_output=True,
    )
    assert c.stdout == (tmp_path / "boundary.interface.json").read_text()
    bad = tmp_path / "bad.aero"
    bad.write_bytes(b"MODULE b\nCOMPONENT C\n  INPUT x: F32@furlong\nEND\n")
    failed = subprocess.run(
        run[:3] + [str(bad), "--emit", "interface"], capture_output=True, text=True
    )
    assert failed.returncode == 1 and "E0107" in failed.stderr and failed.stdout == ""


CONTRACTS = b"""MODULE c
CONST VMAX: F32@kt = 250[kt]
COMPONENT W
  PARAM G: F32 = 0.5
  INPUT v: F32@kt
  INPUT n: I32
  INPUT w: F32
  OUTPUT y: F32@m = 0
  REQUIRE v >= 0[kt] AND v < VMAX
  REQUIRE v > 0[kt]
  REQUIRE 0.1 < G AND G <= 1.0
  REQUIRE n == 3
  REQUIRE w > 1.0 OR w < -1.0
  ENSURE y <= 2[m] AND y > -2[m]
  ENSURE y <= 3[m]
  ENSURE y >= OLD(y) - 1[m]
  LOOP l PERIOD 10[ms]
    y = clamp(y, -1[m], 1[m])
  END
END
"""


def test_simple_contract_clauses_give_bounds():
    doc = interface.document(_module(CONTRACTS))
    jsonschema.validate(doc, SCHEMA)
    b = {s["name"]: s["bounds"] for s in doc["components"][0]["signals"]}
    assert b["v"] == {
        "min": {"value": 0.0, "inclusive": False, "clause": "REQUIRE at line 10"},
        "max": {"value": 250.0, "inclusive": False, "clause": "REQUIRE at line 9"},
    }
    assert b["G"]["min"]["value"] == float(__import__("numpy").float32(0.1))
    assert (b["G"]["min"]["inclusive"], b["G"]["max"]["inclusive"]) == (False, True)
    assert b["n"]["min"]["value"] == b["n"]["max"]["value"] == 3
    assert b["w"] is None  # an OR is not a simple bound
    assert b["y"]["max"] == {"value": 2.0, "inclusive": True, "clause": "ENSURE at line 14"}
    assert b["y"]["min"]["value"] == -2.0


def test_an_enum_field_is_described_by_its_members():
    """ENUM (docs/language.md) types are duck-typed here: a name, its module and its members."""
    import dataclasses

    @dataclasses.dataclass(frozen=True)
    class Mode:
        module: str
        name: str
        members: tuple

    module = _module(b"MODULE e\nCOMPONENT C\n  STATE mode: I32 = 2\nEND\n")
    comp = module.components[0]
    field = dataclasses.replace(comp.fields[0], type=Mode("e", "Mode", ("OFF", "ON", "FAULT")))
    module = dataclasses.replace(module, components=(dataclasses.replace(comp, fields=(field,)),))
    doc = interface.document(module)
    jsonschema.validate(doc, SCHEMA)
    (signal,) = doc["components"][0]["signals"]
    assert (signal["precision"], signal["unit"], signal["initial"]) == ("ENUM", None, 2)
    assert signal["enum"] == {"name": "Mode", "module": "e", "members": ["OFF", "ON", "FAULT"]}
