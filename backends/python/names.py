"""Python names for AeroLang identifiers: source names wherever Python allows them.

A name that is a Python keyword or built-in gets a trailing underscore (`class` -> `class_`,
`print` -> `print_`), as docs/language.md, "Generated code", says; so does a name the generator itself uses in
the same scope (`self`, `step`, `step_<loop>`, the tick counter, runtime imports, temporaries)
and `l`/`O`/`I` (ruff E741). A name starting with `__` would be mangled by Python inside a class,
so it gets the prefix `u`. Underscores are added until the name is free, so both still work.
The built-in list is frozen here (Python 3.11-3.13), not read from the running interpreter, so
the generated file does not depend on which Python ran the compiler.
"""

import keyword

PYTHON_BUILTINS = frozenset(
    """
ArithmeticError AssertionError AttributeError BaseException BaseExceptionGroup BlockingIOError
BrokenPipeError BufferError BytesWarning ChildProcessError ConnectionAbortedError ConnectionError
ConnectionRefusedError ConnectionResetError DeprecationWarning EOFError Ellipsis EncodingWarning
EnvironmentError Exception ExceptionGroup False FileExistsError FileNotFoundError
FloatingPointError FutureWarning GeneratorExit IOError ImportError ImportWarning IndentationError
IndexError InterruptedError IsADirectoryError KeyError KeyboardInterrupt LookupError MemoryError
ModuleNotFoundError NameError None NotADirectoryError NotImplemented NotImplementedError OSError
OverflowError PendingDeprecationWarning PermissionError ProcessLookupError PythonFinalizationError
RecursionError ReferenceError ResourceWarning RuntimeError RuntimeWarning StopAsyncIteration
StopIteration SyntaxError SyntaxWarning SystemError SystemExit TabError TimeoutError True TypeError
UnboundLocalError UnicodeDecodeError UnicodeEncodeError UnicodeError UnicodeTranslateError
UnicodeWarning UserWarning ValueError Warning ZeroDivisionError abs aiter all anext any ascii bin
bool breakpoint bytearray bytes callable chr classmethod compile complex copyright credits delattr
dict dir divmod enumerate eval exec exit filter float format frozenset getattr globals hasattr hash
help hex id input int isinstance issubclass iter len license list locals map max memoryview min
next object oct open ord pow print property quit range repr reversed round set setattr slice sorted
staticmethod str sum super tuple type vars zip
""".split()
)

PYTHON_KEYWORDS = frozenset(keyword.kwlist) | {"match", "case", "type", "_"}
AMBIGUOUS = frozenset({"l", "O", "I"})  # ruff E741


def python_name(name: str, taken: set[str] | frozenset[str] = frozenset()) -> str:
    """The Python spelling of a source identifier that must avoid `taken` in its scope."""
    if name.startswith("__"):
        name = "u" + name
    elif name in PYTHON_KEYWORDS or name in PYTHON_BUILTINS or name in AMBIGUOUS:
        name += "_"
    while name in taken:
        name += "_"
    return name


class Scope:
    """One Python namespace: reserved generator names, then source names in a fixed order."""

    def __init__(
        self, reserved: set[str] | frozenset[str] = frozenset(), parent: "Scope | None" = None
    ):
        self.reserved = set(reserved)
        self.parent = parent
        self.names: dict[str, str] = {}

    def _taken(self) -> set[str]:
        taken = self.reserved | set(self.names.values())
        return taken | self.parent._taken() if self.parent is not None else taken

    def add(self, source_name: str) -> str:
        if source_name not in self.names:
            self.names[source_name] = python_name(source_name, self._taken())
        return self.names[source_name]

    def fresh(self, wanted: str) -> str:
        """Reserve a generator name (not a source name) that is free in this scope."""
        name = python_name(wanted, self._taken())
        self.reserved.add(name)
        return name

    def __getitem__(self, source_name: str) -> str:
        return self.names[source_name]
