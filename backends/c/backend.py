"""The C backend behind the backend contract (backends/__init__.py)."""

from pathlib import Path

from aerolang.backends import Options
from aerolang.backends.c import limits
from aerolang.ir import nodes

from aerolang.diagnostics import Diagnostics


class CBackend:
    name = "c"
    description = "MISRA-style C99 with static allocation (docs/c-backend.md)"

    def check(self, module: nodes.Module, diags: Diagnostics) -> None:
        limits.check(module, diags)

    def emit(self, module: nodes.Module, out_dir: Path, options: Options) -> list[Path]:
        from aerolang.backends.c.emit import emit_module

        return emit_module(module, out_dir, check_contracts=options.check_contracts)


BACKEND = CBackend()
