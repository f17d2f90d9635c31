"""Code generators. `generate` dispatches to a backend's `emit_module`; see backends/README.md."""

from pathlib import Path

from aerolang.ir import nodes

from aerolang.diagnostics import Diagnostics


def check(module: nodes.Module, target: str, diags: Diagnostics) -> None:
    """What only the backend can tell (E0400): for C, names its generated code cannot use."""
    if target == "c":
        from aerolang.backends.c.symbols import check as check_c_names

        check_c_names(module, diags)


def generate(
    module: nodes.Module,
    target: str,
    out_dir: Path,
    exact: bool = False,
    check_contracts: bool = False,
) -> list[Path]:
    """Write the generated files for `target` ("py", "c" or "fmu") into out_dir; return their
    paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    if target == "py":
        from aerolang.backends.python.emit import emit_module

        return emit_module(module, out_dir, exact=exact, check_contracts=check_contracts)
    if target == "c":
        from aerolang.backends.c.emit import emit_module as emit_c

        return emit_c(module, out_dir, check_contracts=check_contracts)
    if target == "fmu":
        from aerolang.backends.fmu.emit import emit_module as emit_fmu

        return emit_fmu(module, out_dir)
    raise ValueError(f"unknown target {target!r}")
