"""Import a generated file (a Python module written by a backend, or a compiled extension) by path.

One helper for the loader, the simulator's kernels, the fuzzer, the benchmarks and the tests. The
module is registered in sys.modules while it executes: dataclasses and the enum machinery look their
module up there.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType


def import_file(path: str | Path, name: str, *, keep: bool = True) -> ModuleType:
    """Execute the file at `path` as module `name` and return it. With keep=False the name is
    removed from sys.modules afterwards (many throwaway imports of one program)."""
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"{path} is not an importable Python module or extension")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    if not keep:
        del sys.modules[name]
    return module
