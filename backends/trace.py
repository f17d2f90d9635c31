"""`--emit trace`: the source-to-generated line map. Every generated statement ends with a trace
comment naming the source file and line it comes from (`# pitch.aero:23` in Python,
`/* pitch.aero:23 */` in C): the file's name as the header comment gives it, so the output is the
same bytes whatever directory it is compiled from and however the path was written (docs/
language.md, Generated code). The map is read back from those comments in the files the backend
writes, so it describes exactly the code that ships; `source` is the path as given."""

import json
import re
import tempfile
from pathlib import Path

from aerolang.ir import nodes

TRACE_FORMAT = 1


def _pattern(target: str, trace: str) -> re.Pattern[str]:
    mark = re.escape(trace)
    if target == "py":
        return re.compile(rf"  # {mark}:(\d+)(?:  # noqa.*)?$")
    return re.compile(rf" /\* {mark}:(\d+) \*/$")


def line_map(
    module: nodes.Module, target: str, exact: bool = False, contracts: bool = False
) -> dict:
    from aerolang.backends import generate
    from aerolang.backends.c.text import comment as c_comment
    from aerolang.backends.python.text import comment as py_comment

    trace = (py_comment if target == "py" else c_comment)(Path(module.source_path).name)
    pattern = _pattern(target, trace)
    files = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in generate(module, target, Path(tmp), exact=exact, check_contracts=contracts):
            if path.suffix not in (".py", ".c", ".h"):
                continue
            lines = []
            for number, text in enumerate(path.read_text(encoding="utf-8").split("\n"), start=1):
                found = pattern.search(text)
                if found is not None:
                    lines.append([number, int(found.group(1))])
            if lines:
                files.append({"file": path.name, "lines": lines})
    by_source: dict[str, list[list]] = {}
    for f in files:
        for generated, source in f["lines"]:
            by_source.setdefault(str(source), []).append([f["file"], generated])
    ordered = {k: by_source[k] for k in sorted(by_source, key=int)}
    return {
        "format": TRACE_FORMAT,
        "source": module.source_path,
        "target": target,
        "files": files,  # per generated file: [generated line, source line] pairs
        "by_source_line": ordered,  # source line -> [[file, generated line], ...]
    }


def to_json(trace_map: dict) -> str:
    return json.dumps(trace_map, indent=2, ensure_ascii=False) + "\n"
