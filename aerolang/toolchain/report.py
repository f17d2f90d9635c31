"""Code size and stack report of a program's generated C on Cortex-M (`make report`):

    python -m aerolang.toolchain.report FILE [--cpu cortex-m4|cortex-m3] [--opt -O2]

The generated file and the portable math are compiled with arm-none-eabi-gcc and the issue's
flags plus -ffunction-sections, -fstack-usage and -fcallgraph-info=su. For each function: its code
size (`.text.<name>` in `arm-none-eabi-size -A`) and its own frame (.su); for each entry point
(`_step`, `_step_<loop>`, `_init`, PROCs): the worst-case stack depth, the deepest path through
the call graph gcc wrote (.ci), which also shows there is no call cycle. Calls into libgcc's
soft-float helpers and libm's sqrt/floor/fabs are listed but not counted: gcc has no stack figure
for them.
"""

import argparse
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from aerolang.backends.c import emit
from aerolang.compiler import compile_source
from aerolang.diagnostics import render_text
from aerolang.toolchain import cortexm

NODE = re.compile(r'node: \{ title: "(?P<name>[^"]+)" label: "(?P<label>[^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "(?P<src>[^"]+)" targetname: "(?P<dst>[^"]+)"')
FRAME = re.compile(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)")
REPORT_FLAGS = ("-ffunction-sections", "-fdata-sections", "-fstack-usage", "-fcallgraph-info=su")


class ReportError(RuntimeError):
    """A call cycle, a failed build or a missing tool."""


@dataclass(frozen=True, slots=True)
class FunctionFigures:
    name: str
    code_bytes: int
    frame_bytes: int | None  # None for a library function (no .su entry)
    worst_stack: int  # this function's frame plus the deepest chain of known callees
    path: tuple[str, ...]  # that chain
    library_calls: tuple[str, ...]  # callees (transitively) whose stack gcc cannot know


@dataclass(frozen=True, slots=True)
class Report:
    cpu: str
    opt: str
    functions: tuple[FunctionFigures, ...]
    entry_points: tuple[str, ...]
    generated: cortexm.SectionSizes  # the generated <module>.o
    math: cortexm.SectionSizes  # aero_math.o, the portable functions


def build_report(
    module, cpu: str = "cortex-m4", opt: str = "-O2", work: Path | None = None
) -> Report:
    if cpu not in cortexm.TARGETS:
        raise ReportError(f"unknown cpu {cpu!r}; choose one of {', '.join(cortexm.TARGETS)}")
    with tempfile.TemporaryDirectory(prefix="aero-report-") as tmp:
        out = Path(work or tmp)
        emit.emit_module(module, out)
        graph: dict[str, list[str]] = {}
        frames: dict[str, int] = {}
        sizes: dict[str, int] = {}
        objects = []
        for name in (f"{module.name}.c", "aero_math.c"):
            obj = out / f"{Path(name).stem}.o"
            cmd = [
                "arm-none-eabi-gcc",
                *cortexm.TARGETS[cpu].arch_flags,
                opt,
                "-std=c99",
                "-ffp-contract=off",
                *REPORT_FLAGS,
                "-c",
                name,
                "-o",
                obj.name,
            ]
            done = subprocess.run(cmd, capture_output=True, text=True, cwd=out)
            if done.returncode != 0:
                raise ReportError(f"compiling {name} failed:\n{done.stderr}")
            objects.append(obj)
            _read_callgraph(obj.with_suffix(".ci").read_text(), graph, frames)
            sizes |= _section_sizes(obj)
        generated_size, math_size = cortexm.size_report(objects)
    figures = {name: _worst(name, graph, frames, sizes, ()) for name in graph}  # raises on a cycle
    generated = sorted(n for n in frames if n.startswith(f"{module.name}_"))
    entry = tuple(
        n for n in generated if re.search(r"_(step(_\w+)?|init)$", n) or n in _proc_names(module)
    )
    return Report(cpu, opt, tuple(figures[n] for n in generated), entry, generated_size, math_size)


def _proc_names(module) -> set[str]:
    from aerolang.backends.c import symbols

    table = symbols.build(module)
    return {p.c_name for c in table.components.values() for p in c.procs.values()}


def _read_callgraph(text: str, graph: dict[str, list[str]], frames: dict[str, int]) -> None:
    for m in NODE.finditer(text):
        graph.setdefault(m["name"], [])
        frame = FRAME.search(m["label"])
        if frame is not None:
            frames[m["name"]] = int(frame.group(1))
    for m in EDGE.finditer(text):
        callees = graph.setdefault(m["src"], [])
        if m["dst"] not in callees:
            callees.append(m["dst"])
        graph.setdefault(m["dst"], [])


def _section_sizes(obj: Path) -> dict[str, int]:
    listing = subprocess.run(
        ["arm-none-eabi-size", "-A", str(obj)], capture_output=True, text=True, check=True
    ).stdout
    sizes = {}
    for line in listing.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".text.") and parts[1].isdigit():
            sizes[parts[0].removeprefix(".text.")] = int(parts[1])
    return sizes


def _worst(name, graph, frames, sizes, stack: tuple[str, ...]) -> FunctionFigures:
    if name in stack:
        raise ReportError("call cycle: " + " -> ".join((*stack[stack.index(name) :], name)))
    frame = frames.get(name)
    if frame is None:
        return FunctionFigures(name, sizes.get(name, 0), None, 0, (), (name,))
    deepest: FunctionFigures | None = None
    library: set[str] = set()
    for callee in graph.get(name, []):
        figure = _worst(callee, graph, frames, sizes, (*stack, name))
        library |= set(figure.library_calls)
        if figure.frame_bytes is not None and (
            deepest is None or figure.worst_stack > deepest.worst_stack
        ):
            deepest = figure
    below = deepest.worst_stack if deepest is not None else 0
    path = (name, *deepest.path) if deepest is not None else (name,)
    return FunctionFigures(
        name, sizes.get(name, 0), frame, frame + below, path, tuple(sorted(library))
    )


def format_report(report: Report, title: str) -> str:
    g, m = report.generated, report.math
    lines = [
        f"{title}: {report.cpu} {report.opt}: generated code text {g.text} B, data {g.data} B, bss {g.bss} B; "
        f"portable math text {m.text} B",
        f"{'function':44} {'code B':>7} {'frame B':>8} {'worst stack B':>14}  deepest path / library calls",
    ]
    for f in report.functions:
        mark = "*" if f.name in report.entry_points else " "
        tail = " -> ".join(f.path[1:]) if len(f.path) > 1 else "-"
        if f.library_calls:
            tail += f"  [+ {', '.join(f.library_calls)}]"
        lines.append(
            f"{mark}{f.name:43} {f.code_bytes:7} {f.frame_bytes:8} {f.worst_stack:14}  {tail}"
        )
    lines.append(
        "* entry point; worst stack = own frame + deepest chain of callees compiled here; "
        "library routines in [ ] are not counted"
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m aerolang.toolchain.report",
        description="Cortex-M code size and stack depth of a program's generated C.",
    )
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument(
        "--cpu",
        choices=tuple(cortexm.TARGETS),
        action="append",
        help="target (repeatable; default both cortex-m4 and cortex-m3)",
    )
    p.add_argument("--opt", default="-O2", choices=cortexm.OPT_LEVELS)
    args = p.parse_args(argv)
    status = 0
    for file in args.files:
        try:
            data = Path(file).read_bytes()
        except OSError as err:
            print(f"{file}: cannot read: {err.strerror}", file=sys.stderr)
            status = 2
            continue
        result = compile_source(data, file, "c")
        if not result.ok:
            for d in result.diagnostics.sorted():
                print(render_text(d, result.source), file=sys.stderr)
            status = 1
            continue
        for cpu in args.cpu or list(cortexm.TARGETS):
            try:
                print(format_report(build_report(result.module, cpu, args.opt), file) + "\n")
            except (ReportError, cortexm.CortexMError) as err:
                print(f"{file}: {err}", file=sys.stderr)
                status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
