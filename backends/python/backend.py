"""The Python backend behind the backend contract (backends/__init__.py)."""

from pathlib import Path

from aerolang.backends import Options
from aerolang.backends.python import limits
from aerolang.ir import nodes

from aerolang.diagnostics import Diagnostics


class PythonBackend:
    name = "py"
    description = "one Python module per AeroLang module (docs/python-backend.md)"

    def check(self, module: nodes.Module, diags: Diagnostics) -> None:
        limits.check(module, diags)

    def emit(self, module: nodes.Module, out_dir: Path, options: Options) -> list[Path]:
        from aerolang.backends.python.emit import emit_module

        return emit_module(
            module, out_dir, exact=options.exact, check_contracts=options.check_contracts
        )


BACKEND = PythonBackend()
