"""Where a machine loop's bound comes from: the IR's FOR bounds for the generated code, the
shipped annotations for the runtime and the C library (aerolang.timing.library).

The generated C writes each IR FOR as one `for (` line and each WHILE as one `while (` or
`for (;;)` line, in the order of the IR walk, inside the function of its LOOP or PROC; the line
table of the compiled code then ties each machine loop to the C lines of its blocks, inlined
code included. A machine loop is bounded by the largest trip count of the source loops whose
lines it holds (gcc may unroll an inner loop into it, which can only lower its count), and the
trip count of a FOR is max(0, hi(stop) - lo(start)) over the intervals the IR's bounds pass
proves for its bounds (constants in @EMBEDDED code). Anything else is E0511.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from aerolang.backends.c import symbols as c_symbols
from aerolang.ir import nodes
from aerolang.ir.passes.bounds import IndexRanges
from aerolang.ir.walk import nested_blocks
from aerolang.source import Span
from aerolang.timing import library
from aerolang.timing.paths import Bound, LoopInfo, Unbounded

_LOOP_LINE = re.compile(r"^\s*(for|while) \(")


@dataclass(frozen=True, slots=True)
class SourceLoop:
    trip: int | None  # None: no bound (a WHILE, or a FOR whose bounds are not bounded)
    span: Span  # the FOR/WHILE in the .aero file, or the LOOP/PROC when unmatched
    what: str  # for messages: `FOR at line 12 of LOOP fast`


class Refusal(Exception):
    """A machine loop without a bound, tied to the .aero source (E0511)."""

    def __init__(self, message: str, span: Span | None, detail: str) -> None:
        super().__init__(message)
        self.message, self.span, self.detail = message, span, detail


def _walk_loops(block: nodes.Block, fors: tuple[nodes.For, ...] = ()):
    """The FORs and WHILEs of a body in the C backend's emission order, each with the FORs
    around it."""
    for i in block.body:
        if isinstance(i, (nodes.For, nodes.While)):
            yield i, fors
        inner = (*fors, i) if isinstance(i, nodes.For) else fors
        for b in nested_blocks(i):
            yield from _walk_loops(b, inner)


def _function_lines(c_lines: list[str], name: str) -> range | None:
    head = re.compile(rf"^\w[\w ]*\b{re.escape(name)}\(.*\)$")
    for k, text in enumerate(c_lines):
        if head.match(text):
            for end in range(k + 1, len(c_lines)):
                if c_lines[end] == "}":
                    return range(k + 1, end + 2)  # 1-based line numbers
    return None


def generated_loops(module: nodes.Module, c_text: str) -> dict[int, SourceLoop]:
    """Line of the generated <module>.c -> the source loop written there."""
    syms = c_symbols.build(module)
    consts = {c.name: c.value for c in module.consts}
    c_lines = c_text.splitlines()
    found: dict[int, SourceLoop] = {}
    for comp in module.components:
        cs = syms.components[comp.name]
        ranges = IndexRanges(comp, consts)
        bodies = [(cs.loops[lp.name], lp.body, lp.span, f"LOOP {lp.name}") for lp in comp.loops]
        bodies += [(cs.procs[p.name].c_name, p.body, p.span, f"PROC {p.name}") for p in comp.procs]
        for c_name, body, span, what in bodies:
            lines = _function_lines(c_lines, c_name)
            if lines is None:
                continue
            at = [n for n in lines if _LOOP_LINE.match(c_lines[n - 1])]
            loops = list(_walk_loops(body))
            if len(at) != len(loops):
                for n in at:
                    found[n] = SourceLoop(
                        None,
                        span,
                        f"a loop of {comp.name}.{what} that the analysis cannot match to the IR",
                    )
                continue
            ranges.enter(body)
            for n, (loop, fors) in zip(at, loops, strict=True):
                if isinstance(loop, nodes.While):
                    found[n] = SourceLoop(None, loop.span, "a WHILE has no bound")
                    continue
                ranges.loop_vars = ranges.for_ranges(fors, 0)
                lo, hi = ranges.of(loop.start), ranges.of(loop.stop)
                ranges.loop_vars = {}
                if lo is None or hi is None:
                    found[n] = SourceLoop(
                        None, loop.span, "the bounds of this FOR are not known at compile time"
                    )
                else:
                    found[n] = SourceLoop(
                        max(0, hi.hi - lo.lo), loop.span, f"FOR at line {loop.span.line}"
                    )
    return found


@dataclass(frozen=True, slots=True)
class LoopBounds:
    """The bound source handed to the path analysis."""

    c_file: str  # `<module>.c`
    generated: dict[int, SourceLoop]
    runtime: dict[int, library.RuntimeLoop]  # line of aero_math.c -> annotation
    library_ok: bool  # the toolchain is the one the library annotations were made for

    def __call__(self, info: LoopInfo) -> Bound:
        """The largest trip count of every source loop the machine loop's own lines hold (gcc
        may unroll one loop into another, which only lowers the count)."""
        gen = [self.generated[n] for f, n in info.lines if f == self.c_file and n in self.generated]
        unbounded = [g for g in gen if g.trip is None]
        if unbounded:
            raise Refusal(unbounded[0].what, unbounded[0].span, _where(info))
        trips: list[tuple[int, str | None]] = [(g.trip, None) for g in gen if g.trip is not None]
        for f, n in info.lines:
            if f == library.RUNTIME_FILE and n in self.runtime:
                r = self.runtime[n]
                trips.append(
                    (
                        r.trip,
                        f"{library.RUNTIME_FILE} `{r.text}`: at most {r.trip} iterations ({r.why})",
                    )
                )
        lib = [
            a
            for a in library.LIBRARY_LOOPS
            if a.routine == info.symbol and (a.file, a.line) in info.lines
        ]
        if lib and not self.library_ok:
            raise Unbounded(
                f"its annotation holds for {library.TOOLCHAIN} only, and this toolchain differs",
                info.function.name,
                info.header,
            )
        trips += [
            (
                a.trip,
                f"{a.routine} ({a.file}:{a.line}): at most {a.trip} iterations; {a.why} [{library.TOOLCHAIN}]",
            )
            for a in lib
        ]
        if not trips:
            raise Unbounded(
                "a machine loop that matches no FOR of the program and no shipped annotation",
                info.function.name,
                info.header,
            )
        trip, why = max(trips, key=lambda t: t[0])
        return Bound(trip, why)


def _where(info: LoopInfo) -> str:
    line = f" ({info.header.line[0]}:{info.header.line[1]})" if info.header.line else ""
    return f"machine loop at {info.header.addr:#x} in {info.function.name}{line}"


def runtime_lines(text: str) -> dict[int, library.RuntimeLoop]:
    by_text = {r.text: r for r in library.RUNTIME_LOOPS}
    return {
        n: by_text[line.strip()]
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() in by_text
    }
