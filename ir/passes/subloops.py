"""A sub-instance's LOOPs are not scheduled by its parent (docs/language.md, "Components, PROCs and LOOPs"): say so, as a warning."""

from aerolang.ir import nodes

from aerolang.diagnostics import Diagnostics, help_


def check(module: nodes.Module, diags: Diagnostics) -> None:
    by_name = {c.name: c for c in module.components}
    for comp in module.components:
        for inst in comp.instances:
            sub = by_name.get(inst.component)
            if sub is not None and sub.loops:
                names = ", ".join(loop.name for loop in sub.loops)
                diags.warning(
                    "W0001",
                    f"the LOOPs of sub-instance '{inst.name}' ({names}) are not scheduled by "
                    f"{comp.name}",
                    inst.span,
                    help_("call the sub-instance's PROCs from one of the parent's LOOPs"),
                )
