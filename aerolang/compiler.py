"""The compilation pipeline: bytes -> AST -> typed IR -> checks, with every diagnostic collected."""

import gc
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from aerolang.diagnostics import Diagnostics
from aerolang.frontend import ast
from aerolang.frontend.parse import decode, parse
from aerolang.ir import nodes
from aerolang.ir.lower import lower_module
from aerolang.ir.lowering.record import LoweringRecord
from aerolang.ir.passes import pipeline
from aerolang.source import SourceFile, Span


class InternalError(Exception):
    """A bug in the compiler (never the user's mistake), with where in the program it struck."""

    def __init__(self, path: str, span: Span | None):
        super().__init__(path)
        self.path, self.span = path, span


@dataclass(frozen=True, slots=True)
class Compilation:
    source: SourceFile
    diagnostics: Diagnostics
    module: nodes.Module | None  # None when there are errors

    @property
    def ok(self) -> bool:
        return not self.diagnostics.has_errors


@contextmanager
def _no_cycle_collection() -> Iterator[None]:
    """The AST and IR are many long-lived objects and few cycles: CPython's collector, run every
    few hundred allocations, rescans the growing heap and nearly doubled the time to check a
    1 MB program. Cycles made meanwhile are collected after."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def compile_source(
    data: bytes, path: str, target: str | None = None, observe: pipeline.Observer | None = None
) -> Compilation:
    """Check a program; `target` ("py" or "c") adds that backend's restrictions (E0400);
    `observe(pass, module, provided)` sees the IR after the lowering and after every pass."""
    with _no_cycle_collection():
        return run_with_deep_stack(_compile, data, path, target, observe)


@dataclass(frozen=True, slots=True)
class Analysis:
    """Everything a tool may want of a program, kept even when it has errors: the syntax tree
    (None after a syntax error), the IR as far as it could be built, and, when asked for, the type
    of each expression and the symbol of each name."""

    source: SourceFile
    diagnostics: Diagnostics
    tree: ast.Module | None
    module: nodes.Module | None
    record: LoweringRecord | None


def analyse(data: bytes, path: str, target: str | None = None, record: bool = True) -> Analysis:
    """`compile_source` for tools: nothing is thrown away when the program has errors."""
    with _no_cycle_collection():
        return run_with_deep_stack(_analyse, data, path, target, record)


def verify_each(
    pass_name: str, module: nodes.Module, provided: frozenset[str], error_free: bool
) -> None:
    """An observer: the IR verifier after the lowering and after each pass (`--verify-each`); it
    checks an IR without errors (a module with errors may hold the error type)."""
    from aerolang.ir.verify import VerifyError, verify_module

    if not error_free:
        return
    try:
        verify_module(module, scheduled="schedule" in provided)
    except VerifyError as err:
        raise VerifyError(f"after {pass_name}: {err}") from err


def _analyse(
    data: bytes,
    path: str,
    target: str | None,
    record: bool,
    observe: pipeline.Observer | None = None,
) -> Analysis:
    diags = Diagnostics()
    source = decode(data, path, diags)
    if diags.has_errors:
        return Analysis(source, diags, None, None, None)
    tree = parse(source, diags)
    if tree is None:
        return Analysis(source, diags, None, None, None)
    seen = LoweringRecord() if record else None
    try:
        module = lower_module(tree, source, diags, seen)
        module = pipeline.run(module, diags, target, observe)
        if target is not None:
            from aerolang.backends import check as backend_check

            backend_check(module, target, diags)
    except Exception as err:
        raise InternalError(path, getattr(err, "aerolang_position", None)) from err
    return Analysis(source, diags, tree, module, seen)


def _compile(
    data: bytes, path: str, target: str | None, observe: pipeline.Observer | None
) -> Compilation:
    result = _analyse(data, path, target, record=False, observe=observe)
    ok = not result.diagnostics.has_errors
    return Compilation(result.source, result.diagnostics, result.module if ok else None)


_on_deep_stack = threading.local()


def run_with_deep_stack(fn, *args):
    """Run `fn` in a thread with a large stack: the passes recurse over nesting, which the front
    end has already bounded (E0002), so this limit is never the one a user meets. Called on such a
    thread already, it just calls `fn`."""
    if getattr(_on_deep_stack, "active", False):
        return fn(*args)
    result: list = []
    error: list = []

    def target():
        _on_deep_stack.active = True
        try:
            result.append(fn(*args))
        except BaseException as exc:  # re-raised in the caller's thread
            error.append(exc)

    old_limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old_limit, 20000))
    threading.stack_size(256 * 1024 * 1024)
    worker = threading.Thread(target=target)
    worker.start()
    worker.join()
    threading.stack_size(0)
    sys.setrecursionlimit(old_limit)
    if error:
        raise error[0]
    return result[0]
