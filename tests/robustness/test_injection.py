"""Text from a program or its path never becomes code (issue 12, findings 2, 3, 4 and 12): the
reproducers, run in the generated Python and C, and every byte in every place text can flow."""

import subprocess
import sys
from pathlib import Path

import pytest
from aerolang.backends.c.text import comment as c_comment
from aerolang.backends.python.text import comment as py_comment
from aerolang.backends.python.text import string as py_string

from aerolang.compiler import compile_source
from aerolang.fuzz import injection

PWN = "touch pwned"  # what every payload tries to run; `pwned` appearing is the failure


def compile_to(tmp_path: Path, name: str, source: str, target: str) -> subprocess.CompletedProcess:
    """`aerolangc FILE --target T -o out` on a file called `name` (any byte but / and NUL)."""
    path = tmp_path / name
    path.write_bytes(source.encode())
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "aerolang.cli",
            str(path),
            "--target",
            target,
            "-o",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )


def import_in(tmp_path: Path, module: str) -> subprocess.CompletedProcess:
    """Import the generated module in a fresh process whose working directory is tmp_path."""
    return subprocess.run(
        [sys.executable, "-c", f"import sys; sys.path.insert(0, 'out'); import {module}"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )


def pool_program(type_comment: str) -> str:
    return (
        "MODULE t\nCOMPONENT C\n"
        f"  STATE p: POOL<F32, # {type_comment}\n    4>\n"
        "  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n    y = p[0]\n  END\nEND\nINSTANCE c: C()\n"
    )


def test_a_comment_inside_a_type_never_reaches_the_c_code(tmp_path):
    """Finding 2: `*/` in the comment closed the header's field comment, and a constructor
    calling system() ran when the cffi loader loaded the module."""
    payload = f'*/ __attribute__((constructor)) static void pwn(void) {{ system("{PWN}"); }} /*'
    source = pool_program(payload)
    done = compile_to(tmp_path, "t.aero", source, "c")
    assert done.returncode == 0, done.stderr
    header = (tmp_path / "out" / "t.h").read_text()
    assert "system" not in header and "POOL<F32, 4>" in header
    script = (
        "from aerolang.backends.c.loader import load\n"
        f"m = load({str(tmp_path / 't.aero')!r}, '-O0', {str(tmp_path / 'cache')!r})\n"
        "m.C().step()\n"
    )
    ran = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert ran.returncode == 0, ran.stderr
    assert not (tmp_path / "pwned").exists()


@pytest.mark.parametrize("exact", [False, True])
def test_a_lone_cr_in_a_type_comment_ends_the_line_for_everyone(tmp_path, exact):
    """Finding 3: a CR inside the comment ended the line for Python, not for the lexer, so the
    rest of the comment ran in __init__. A CR now ends the line for the lexer too: the rest is
    source text, here a syntax error (E0001), never generated code."""
    source = pool_program(f'\r        __import__("os").system("{PWN}")')
    result = compile_source(source.encode(), "t.aero", "py")
    assert [d.code for d in result.diagnostics.items] == ["E0001"]
    assert result.diagnostics.items[0].span.line == 4


def test_cr_only_line_ends_are_line_ends():
    """Finding 17: a file with CR-only line ends was one E0001."""
    source = "MODULE t\nCOMPONENT C\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n    y = y + 1.0\n  END\nEND\n"
    for ending in ("\r", "\r\n"):
        result = compile_source(source.replace("\n", ending).encode(), "t.aero", "py")
        assert result.ok, [d.message for d in result.diagnostics.items]
    bad = compile_source(b"MODULE t\rCONST X: F32 = 1.0 +\r", "t.aero")
    assert [(d.code, d.span.line) for d in bad.diagnostics.items] == [("E0001", 2)]


def test_a_nul_in_a_type_comment_gives_python_that_imports(tmp_path):
    """Finding 12: the NUL was copied into a comment and Python refused the file."""
    done = compile_to(tmp_path, "t.aero", pool_program("a\x00b"), "py")
    assert done.returncode == 0, done.stderr
    imported = import_in(tmp_path, "t")
    assert imported.returncode == 0, imported.stderr


PROGRAM = """MODULE t
COMPONENT C
  STATE buf: POOL<F32, 4>
  OUTPUT y: F32 = 0
  LOOP l PERIOD 1[s]
    y = buf[0]
  END
END
INSTANCE c: C()
"""


@pytest.mark.parametrize(
    "name",
    [
        f'p""";__import__("os").system("{PWN}");"""q.aero',
        f"p\n__import__('os').system('{PWN}')\nq.aero",
        f"p'\\\r__import__('os').system('{PWN}')#.aero",
        f"p\u2028__import__('os').system('{PWN}').aero",
        'p??= int x; "\\q\\\n.aero*',
    ],
)
@pytest.mark.parametrize("target", ["py", "c"])
def test_the_source_file_name_never_becomes_code(tmp_path, name, target):
    """Finding 4: the base name went unescaped into docstrings, the header comment and
    `Pool('C.buf', 'NAME', ...)`; such a file ran its command on import."""
    done = compile_to(tmp_path, name, PROGRAM, target)
    assert done.returncode == 0, done.stderr
    if target == "py":
        imported = import_in(tmp_path, "t")
        assert imported.returncode == 0, imported.stderr
        assert not (tmp_path / "pwned").exists()
        check = subprocess.run(
            [
                sys.executable,
                "-c",
                "import sys; sys.path.insert(0, 'out'); import t; print(ascii(t.c.buf.source))",
            ],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert check.stdout == ascii(name) + "\n", check.stderr
    else:
        out = tmp_path / "out"
        built = subprocess.run(
            ["gcc", "-std=c99", "-Wall", "-Werror", "-c", "t.c", "-o", "t.o"],
            cwd=out,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert built.returncode == 0, built.stderr


def test_every_byte_in_every_place():
    """The campaign of `make fuzz` (aerolang/fuzz/injection.py), without its random strings."""
    figures = injection.campaign()
    assert figures.failures == []
    assert figures.cases > 500 and figures.refused < figures.cases // 10


def test_the_checks_catch_an_injection():
    """The campaign's comparison can fail: unescaped text that ends a comment or a string."""
    base = injection.generate(injection.program(), "t.aero")
    py = base.python[0].replace("# Generated", "import os\n# Generated", 1)
    assert injection.python_shape(py) != injection.python_shape(base.python[0])
    header = base.c[0].replace("/* PARAM", "/* */ int x; /* PARAM", 1)
    assert injection.c_shape(header)[0] != injection.c_shape(base.c[0])[0]


@pytest.mark.parametrize(
    "text", ["a\rb", "a\nb", "a\u2028b", "a\x00b", '"""', "\\N{", "x\\", "\x1b"]
)
def test_python_escapes_round_trip(text):
    assert eval(py_string(text)) == text
    assert eval('"""' + py_comment(text) + '"""') == text
    assert py_comment(text).isprintable()


@pytest.mark.parametrize(
    "text", ["*/", "/*", "//", "??/", "***///", "a\nb", "a\rb", "\u2028", "\x00"]
)
def test_c_comments_stay_closed_and_on_one_line(text):
    escaped = c_comment(text)
    assert escaped.isprintable() and not any(p in escaped for p in ("*/", "/*", "//", "??"))
