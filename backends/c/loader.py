"""The cffi loader lives in aerolang.toolchain.loader (the toolchain drivers are not part of the
code generator); `aerolang.backends.c.loader.load` stays importable because it is documented API."""

from aerolang.toolchain.loader import (
    CLoadError,
    CModule,
    PoolView,
    default_cache_dir,
    load,
    load_module,
)

__all__ = ["CLoadError", "CModule", "PoolView", "default_cache_dir", "load", "load_module"]
