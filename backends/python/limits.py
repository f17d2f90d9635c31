"""What the Python backend cannot express (E0400): Python cannot indent blocks more than 100 levels
deep nor nest more than 20 loops. The backend's own limits, declared by the backend (the IR
has no such limit; the C backend has its own, backends/c/limits.py)."""

from aerolang.ir import nodes
from aerolang.ir.walk import bodies

from aerolang.diagnostics import Diagnostics, help_

# Nested IF/FOR/WHILE bodies inside a PROC or LOOP: the method body itself is already two
# indentation levels deep (class, def), and Python allows 100, less some room for `else:` arms.
PYTHON_MAX_BLOCK_DEPTH = 96
# CPython refuses more than 20 statically nested loops ("too many statically nested blocks").
PYTHON_MAX_LOOP_DEPTH = 20


def check(module: nodes.Module, diags: Diagnostics) -> None:
    for comp in module.components:
        for _, body in bodies(comp):
            problem = _too_deep(body, 0, 0)
            if problem is not None:
                message, instr = problem
                diags.error(
                    "E0400",
                    f"the Python backend cannot {message}",
                    instr.span,
                    help_("move the inner blocks into a PROC; the C backend has no such limit"),
                )
                return


def _too_deep(block: nodes.Block, depth: int, loops: int) -> tuple[str, nodes.Instr] | None:
    """The first statement nested deeper than Python can compile, and why. Conditions and bounds
    are emitted beside their statement, and ELIF arms beside the IF, so only bodies nest."""
    for instr in block.body:
        if depth > PYTHON_MAX_BLOCK_DEPTH:
            return (
                f"nest blocks {depth} deep (at most {PYTHON_MAX_BLOCK_DEPTH}: Python allows 100 levels of "
                "indentation)"
            ), instr
        inner_loops = loops + isinstance(instr, (nodes.For, nodes.While))
        if inner_loops > PYTHON_MAX_LOOP_DEPTH:
            return (
                f"nest loops {inner_loops} deep (CPython compiles at most {PYTHON_MAX_LOOP_DEPTH})",
                instr,
            )
        for inner in _bodies(instr):
            found = _too_deep(inner, depth + 1, inner_loops)
            if found is not None:
                return found
    return None


def _bodies(instr: nodes.Instr) -> list[nodes.Block]:
    match instr:
        case nodes.If(branches=branches, orelse=orelse):
            return [b.body for b in branches] + ([orelse] if orelse is not None else [])
        case nodes.For(body=body) | nodes.While(body=body):
            return [body]
    return []
