"""The wheel carries everything the installed compiler needs: it is built from the working tree,
installed into a fresh virtual environment, and used there from outside the checkout (check,
compile to Python and C, import the generated Python, load the C through cffi, find the Cortex-M
harness sources). Dependencies come through pip's own configuration and cache."""

import os
import shutil
import subprocess
import sys
import textwrap
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
INSTALL_GUARD = 1200  # seconds: a hang guard for a loaded machine, not a speed requirement

SMOKE = textwrap.dedent(
    """
    import subprocess, sys
    from pathlib import Path

    import aerolang
    from aerolang.backends.c.loader import load
    from aerolang.toolchain import cortexm
    from aerolang.toolchain.generated import import_file

    venv = Path(sys.prefix)
    assert Path(aerolang.__file__).is_relative_to(venv), aerolang.__file__  # not the checkout
    assert all(p.is_file() for p in (*cortexm.HARNESS_SOURCES, cortexm.LINKER_SCRIPT))

    compiler = [str(venv / "bin" / "aerolangc")]
    for args in (["check", "pitch.aero"], ["pitch.aero", "--target", "py", "-o", "py"],
                 ["pitch.aero", "--target", "c", "-o", "c"]):
        done = subprocess.run(compiler + args, capture_output=True, text=True)
        assert done.returncode == 0, (args, done.stdout, done.stderr)

    py = import_file("py/pitch.py", "pitch_from_wheel")
    loop = py.PitchPI(KP=2.0)
    loop.pitch_ref, loop.pitch = 0.1, 0.0
    loop.step()
    c = load("pitch.aero", cache_dir="cffi-cache")
    same = c.PitchPI(KP=2.0)
    same.pitch_ref, same.pitch = 0.1, 0.0
    same.step()
    assert loop.rate_cmd > 0 and same.rate_cmd > 0, (loop.rate_cmd, same.rate_cmd)
    print("smoke ok", loop.rate_cmd, same.rate_cmd)
    """
)


def _source_tree(dest: Path) -> Path:
    """The working tree's files (tracked and new, not ignored), without build leftovers."""
    listed = subprocess.run(
        ["git", "-C", str(ROOT), "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        capture_output=True,
    )
    if listed.returncode != 0:
        pytest.fail(f"cannot list the working tree's files: {listed.stderr.decode()}")
    for name in filter(None, listed.stdout.decode().split("\0")):
        source = ROOT / name
        if source.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, dest / name)
    return dest


def _run(cmd: list[str], **kwargs) -> subprocess.CompletedProcess:
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=INSTALL_GUARD, **kwargs)
    assert done.returncode == 0, f"{' '.join(cmd)}:\n{done.stdout}\n{done.stderr}"
    return done


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    work = tmp_path_factory.mktemp("wheel")
    source = _source_tree(work / "src")
    _run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "-q",
            "--no-deps",
            "-w",
            str(work / "dist"),
            str(source),
        ]
    )
    (built,) = (work / "dist").glob("aerolang-*.whl")
    return built


def test_wheel_holds_every_file_of_the_packages(wheel):
    """Every file under a package directory of package-dir (docs aside) is in the wheel under
    its import path: templates, grammar, runtime C, the simulator's kernels, the Cortex-M harness."""
    names = set(zipfile.ZipFile(wheel).namelist())
    mapping = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-dir"
    ]
    missing = []
    for package, directory in mapping.items():
        for path in (ROOT / directory).rglob("*"):
            if not path.is_file() or "__pycache__" in path.parts or path.suffix in (".md", ".pyc"):
                continue
            inside = (
                "/".join(package.split(".")) + "/" + path.relative_to(ROOT / directory).as_posix()
            )
            if inside not in names:
                missing.append(inside)
    assert not missing, sorted(set(missing))
    assert "aerolang/toolchain/arm/startup.c" in names  # was missing before the drivers moved


def test_installed_wheel_compiles_and_runs_outside_the_checkout(wheel, tmp_path):
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", str(venv)])
    python = venv / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    _run([str(python), "-m", "pip", "install", "-q", "--prefer-binary", str(wheel)], env=env)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    shutil.copy(ROOT / "examples" / "pitch.aero", run_dir)
    done = _run([str(python), "-c", SMOKE], cwd=run_dir, env=env)
    assert "smoke ok" in done.stdout
