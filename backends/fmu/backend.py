"""The FMU export behind the backend contract (backends/__init__.py): built on the C backend's
public output, so the C backend's limits are its limits."""

from pathlib import Path

from aerolang.backends import Options, backend
from aerolang.ir import nodes

from aerolang.diagnostics import Diagnostics


class FmuBackend:
    name = "fmu"
    description = "FMI 3.0 co-simulation FMUs, one per component with LOOPs"

    def check(self, module: nodes.Module, diags: Diagnostics) -> None:
        backend("c").check(module, diags)

    def emit(self, module: nodes.Module, out_dir: Path, options: Options) -> list[Path]:
        from aerolang.backends.fmu.emit import emit_module

        return emit_module(module, out_dir)


BACKEND = FmuBackend()
