"""The @EMBEDDED discipline (docs/language.md, "@EMBEDDED"), apart from recursion (recursion.py) and POOL bounds
(bounds.py): no dynamic memory (E0300), no unbounded loops (E0303)."""

from aerolang.ir import nodes
from aerolang.ir.passes.consteval import NotConstant, evaluate_block
from aerolang.ir.types import List
from aerolang.ir.walk import bodies, instructions

from aerolang.diagnostics import Diagnostics, help_


def check(module: nodes.Module, diags: Diagnostics) -> None:
    consts = {c.name: c.value for c in module.consts}
    for comp in module.components:
        if not comp.embedded:
            continue
        for f in comp.fields:
            if isinstance(f.type, List):
                diags.error(
                    "E0300",
                    f"@EMBEDDED: '{f.name}' is a LIST, which needs dynamic memory",
                    f.span,
                    help_("use a POOL<T, N> with a constant size"),
                )
        for _, body in bodies(comp):
            for instr in instructions(body):
                if isinstance(instr, nodes.While):
                    diags.error(
                        "E0303",
                        "@EMBEDDED: WHILE loops are unbounded",
                        instr.span,
                        help_("use FOR i IN a..b with constant bounds"),
                    )
                elif isinstance(instr, nodes.For) and not _constant_bounds(instr, consts):
                    diags.error(
                        "E0303",
                        "@EMBEDDED: the bounds of this FOR are not constants",
                        instr.span,
                        help_(
                            "bound the loop by constants (literals or CONSTs) and exit early with IF"
                        ),
                    )


def _constant_bounds(loop: nodes.For, consts) -> bool:
    try:
        for bound in (loop.start, loop.stop):
            evaluate_block(list(loop.bounds_block.body), bound, consts)
    except (NotConstant, KeyError):
        return False
    return True
