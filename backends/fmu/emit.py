"""`aerolangc FILE --target fmu -o DIR`: an FMI 3.0 co-simulation FMU per component with LOOPs
(docs/interface.md, "FMI 3.0 export").

Built on the C backend's public output only: the files `--target c` writes (`<module>.h`,
`<module>.c`, the runtime) and its interface document `<module>.interface.json`, which names the
struct, its members and the functions. Each FMU holds modelDescription.xml (units from the exact
unit records, variables with causality, variability and start values, the base tick as the
fixed communication step), the C sources with a buildDescription.xml, the interface document,
and a binary for x86-64 Linux built with the host gcc (C99, -ffp-contract=off: the C backend's
bit-for-bit flags). Output is deterministic: the same program gives the same bytes.
"""

import hashlib
import json
import shutil
import subprocess
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from aerolang.backends.templating import render
from aerolang.ir import nodes

from aerolang import __version__

HEADERS = Path(__file__).resolve().parent / "fmi3"
HEADER_FILES = ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h")
PLATFORM = "x86_64-linux"
CFLAGS = ("-std=c99", "-O2", "-ffp-contract=off", "-fno-fast-math", "-fPIC", "-shared")
# The fixed date of every member of the archive: the output must not depend on the clock.
ZIP_DATE = (2020, 1, 1, 0, 0, 0)
KIND = {"F32": "KIND_F32", "F64": "KIND_F64", "I32": "KIND_I32", "BOOL": "KIND_BOOL"}
ELEMENT = {"F32": "Float32", "F64": "Float64", "I32": "Int32", "BOOL": "Boolean"}
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd")


class FmuError(RuntimeError):
    """The FMU cannot be made (a PARAM without default, the build failed); the message says why."""


def emit_module(module: nodes.Module, out_dir: Path) -> list[Path]:
    from aerolang.backends import generate

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory(prefix="aerolang-fmu-") as tmp:
        c_dir = Path(tmp) / "c"
        c_files = generate(module, "c", c_dir)  # the C backend's public output
        doc = json.loads((c_dir / f"{module.name}.interface.json").read_text("utf-8"))
        for comp in doc["components"]:
            if comp["loops"]:
                written.append(_fmu(doc, comp, c_files, Path(tmp), out_dir))
    return written


def model_identifier(doc: dict, comp: dict) -> str:
    return comp["access"]["struct"].removesuffix("_t")  # `<module>_<Name>`, a C identifier


def _fmu(doc: dict, comp: dict, c_files: list[Path], tmp: Path, out_dir: Path) -> Path:
    identifier = model_identifier(doc, comp)
    missing = [s["name"] for s in comp["signals"] if s["kind"] == "PARAM" and s["initial"] is None]
    if missing:
        raise FmuError(
            f"COMPONENT {comp['name']}: PARAM {', '.join(missing)} has no default; an FMU "
            "parameter needs a start value (give the PARAM a default)"
        )
    enums = [s["name"] for s in comp["signals"] if s["precision"] == "ENUM"]
    if enums:
        raise FmuError(
            f"COMPONENT {comp['name']}: {', '.join(enums)} is an ENUM, which the FMU export does "
            "not map yet (FMI Enumeration types); use an I32 at the boundary"
        )
    token = _token(doc, comp)
    variables = _variables(comp)
    glue = render(
        "fmu/templates/fmu.c.j2",
        component=comp["name"],
        source=doc["source"],
        version=__version__,
        header=comp["access"]["header"],
        init=comp["access"]["init"],
        step=comp["access"]["step"],
        struct=comp["access"]["struct"],
        token=token,
        tick=repr(comp["base_tick"]["value"]),
        tick_text=f"{comp['base_tick']['seconds']} s",
        variables=[
            {
                "vr": v["vr"],
                "name": v["signal"]["name"],
                "kind": KIND[v["signal"]["precision"]],
                "access": v["access"],
                "member": v["signal"]["symbol"],
                "count": v["count"],
            }
            for v in variables
        ],
    )
    glue_name = f"fmu_{identifier}.c"
    sources = {p.name: p.read_bytes() for p in c_files}
    sources[glue_name] = glue.encode()
    compiled = [n for n in sorted(sources) if n.endswith(".c")]
    binary = _build(identifier, sources, compiled, tmp / identifier)
    members = {
        "modelDescription.xml": model_description(doc, comp, variables, token, identifier),
        f"binaries/{PLATFORM}/{identifier}.so": binary,
        "sources/buildDescription.xml": _build_description(identifier, compiled),
        "resources/interface.json": (json.dumps(doc, indent=2) + "\n").encode(),
        **{f"sources/{name}": data for name, data in sorted(sources.items())},
        "documentation/licenses/fmi3-headers.txt": (HEADERS / "LICENSE.txt").read_bytes(),
    }
    path = out_dir / f"{identifier}.fmu"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(members):
            info = zipfile.ZipInfo(name, ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, members[name])
    return path


def _token(doc: dict, comp: dict) -> str:
    """The instantiation token: a digest of what the FMU was made from, GUID-shaped."""
    digest = hashlib.sha256(json.dumps([doc, comp["name"]], sort_keys=True).encode()).hexdigest()
    return f"{{{digest[:8]}-{digest[8:12]}-{digest[12:16]}-{digest[16:20]}-{digest[20:32]}}}"


def _variables(comp: dict) -> list[dict]:
    """Value references from 1 in declaration order (0 is time); PARAMs are fixed parameters,
    INPUTs inputs, OUTPUTs outputs, STATEs locals; a POOL is an array of its size."""
    out = []
    for vr, s in enumerate(comp["signals"], start=1):
        container = s["container"]
        out.append(
            {
                "vr": vr,
                "signal": s,
                "count": container["size"] if container else 1,
                "access": {"PARAM": "ACCESS_FIXED", "INPUT": "ACCESS_INPUT"}.get(
                    s["kind"], "ACCESS_READ"
                ),
            }
        )
    return out


# --- modelDescription.xml ---------------------------------------------------------------------
def unit_name(unit: dict) -> str:
    return unit["written"].replace(" ", "")


def _number(value, precision: str) -> str:
    if value == "inf":
        return "INF"
    if value == "-inf":
        return "-INF"
    if value == "nan":
        return "NaN"
    if precision == "BOOL":
        return "true" if value else "false"
    return repr(value)


def model_description(
    doc: dict, comp: dict, variables: list[dict], token: str, identifier: str
) -> bytes:
    root = ET.Element(
        "fmiModelDescription",
        {
            "fmiVersion": "3.0",
            "modelName": f"{doc['module']}.{comp['name']}",
            "description": f"COMPONENT {comp['name']} of AeroLang MODULE {doc['module']} "
            f"({doc['source']})",
            "generationTool": f"aerolangc {__version__}",
            "instantiationToken": token,
            "variableNamingConvention": "flat",
        },
    )
    tick = repr(comp["base_tick"]["value"])
    ET.SubElement(
        root,
        "CoSimulation",
        {
            "modelIdentifier": identifier,
            "canHandleVariableCommunicationStepSize": "true",
            "fixedInternalStepSize": tick,
            "canGetAndSetFMUState": "true",
            "canSerializeFMUState": "false",
            "providesIntermediateUpdate": "false",
            "canReturnEarlyAfterIntermediateUpdate": "false",
            "hasEventMode": "false",
        },
    )
    units = _unit_definitions(comp)
    if units is not None:
        root.append(units)
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0", "stepSize": tick})
    model_variables = ET.SubElement(root, "ModelVariables")
    taken = {s["name"] for s in comp["signals"]}
    time_name = next(n for n in ("time", "aero_time", "aero_time_") if n not in taken)
    ET.SubElement(
        model_variables,
        "Float64",
        {
            "name": time_name,  # "time", unless the component has a field of that name
            "valueReference": "0",
            "causality": "independent",
            "variability": "continuous",
            "unit": "s",
            "description": "simulation time",
        },
    )
    for v in variables:
        model_variables.append(_variable(v))
    structure = ET.SubElement(root, "ModelStructure")
    for v in variables:
        if v["signal"]["kind"] == "OUTPUT":
            ET.SubElement(structure, "Output", {"valueReference": str(v["vr"])})
    ET.indent(root)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8") + b"\n"


def _variable(v: dict) -> ET.Element:
    s = v["signal"]
    causality, variability = {
        "PARAM": ("parameter", "fixed"),
        "INPUT": ("input", "discrete"),
        "OUTPUT": ("output", "discrete"),
        "STATE": ("local", "discrete"),
    }[s["kind"]]
    attributes = {
        "name": s["name"],
        "valueReference": str(v["vr"]),
        "description": f"{s['kind']} {s['written']} ({doc_line(s)})",
        "causality": causality,
        "variability": variability,
    }
    if s["kind"] in ("OUTPUT", "STATE"):
        attributes["initial"] = "exact"
    unit = s["unit"]
    if s["precision"] in ("F32", "F64") and unit is not None and unit["written"] != "1":
        attributes["unit"] = unit_name(unit)
    start = _number(s["initial"], s["precision"])
    attributes.update(_limits(s))
    attributes["start"] = " ".join([start] * v["count"])
    element = ET.Element(ELEMENT[s["precision"]], attributes)
    if v["count"] > 1 or s["container"] is not None:
        ET.SubElement(element, "Dimension", {"start": str(v["count"])})
    return element


def _limits(s: dict) -> dict[str, str]:
    """FMI min/max from the interface's bounds (simple REQUIRE/ENSURE/INVARIANT clauses). FMI's
    are inclusive, so an exclusive bound (`x > 0`) is given as the looser inclusive one; both are
    left out when the start value lies outside them (an INPUT starts at 0 whatever its REQUIRE
    says), which FMI does not allow."""
    bounds = s["bounds"]
    if not bounds or s["precision"] == "BOOL":
        return {}
    low, high = bounds["min"], bounds["max"]
    start = s["initial"]
    numeric = isinstance(start, (int, float)) and not isinstance(start, bool)
    below = numeric and low is not None and start < low["value"]
    above = numeric and high is not None and start > high["value"]
    if below or above:
        return {}
    limits: dict[str, str] = {}
    if low is not None:
        limits["min"] = _number(low["value"], s["precision"])
    if high is not None:
        limits["max"] = _number(high["value"], s["precision"])
    return limits


def doc_line(s: dict) -> str:
    return f"line {s['line']}"


def _unit_definitions(comp: dict) -> ET.Element | None:
    """One Unit per unit as written: SI base exponents, factor and offset (SI = factor * x +
    offset, FMI's and the interface's convention); seconds for time. A unit with a rational
    exponent has no BaseUnit (FMI's exponents are integers): its name alone is given."""
    records: dict[str, dict] = {  # the interface document's unit records (JSON objects)
        "s": {"dimension": {"s": 1}, "factor_value": 1.0, "offset_value": 0.0}
    }
    for s in comp["signals"]:
        unit = s["unit"]
        if s["precision"] in ("F32", "F64") and unit is not None and unit["written"] != "1":
            records.setdefault(unit_name(unit), unit)
    definitions = ET.Element("UnitDefinitions")
    for name in sorted(records):
        unit = records[name]
        element = ET.SubElement(definitions, "Unit", {"name": name})
        exponents = unit["dimension"]
        if any(not isinstance(e, int) for e in exponents.values()):
            continue
        base = {b: str(exponents[b]) for b in BASE_UNITS if b in exponents}
        if unit["factor_value"] != 1.0:
            base["factor"] = repr(unit["factor_value"])
        if unit["offset_value"] != 0.0:
            base["offset"] = repr(unit["offset_value"])
        ET.SubElement(element, "BaseUnit", base)
    return definitions


def _build_description(identifier: str, compiled: list[str]) -> bytes:
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    config = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": identifier})
    files = ET.SubElement(config, "SourceFileSet", {"language": "C99"})
    for name in compiled:
        ET.SubElement(files, "SourceFile", {"name": name})
    ET.indent(root)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8") + b"\n"


# --- the binary ---------------------------------------------------------------------------------
def _build(identifier: str, sources: dict[str, bytes], compiled: list[str], work: Path) -> bytes:
    gcc = shutil.which("gcc")
    if gcc is None:
        raise FmuError("the host C compiler gcc is not on PATH; it builds the FMU's binary")
    work.mkdir(parents=True, exist_ok=True)
    for name, data in sources.items():
        (work / name).write_bytes(data)
    library = work / f"{identifier}.so"
    command = [
        gcc,
        *CFLAGS,
        "-fvisibility=hidden",
        "-I.",
        f"-I{HEADERS}",
        *compiled,  # relative names: the binary must not carry the temporary directory's path
        "-lm",
        "-o",
        library.name,
    ]
    done = subprocess.run(command, capture_output=True, text=True, check=False, cwd=work)
    if done.returncode != 0:
        raise FmuError(f"building the FMU binary of {identifier} failed:\n{done.stderr.strip()}")
    return library.read_bytes()
