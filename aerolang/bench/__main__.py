"""Run every benchmark module (`python -m aerolang.bench [topic ...]`)."""

import importlib
import pkgutil
import sys

import aerolang.bench as bench_package


def main(argv: list[str]) -> int:
    topics = sorted(
        name.removeprefix("bench_")
        for _, name, _ in pkgutil.iter_modules(bench_package.__path__)
        if name.startswith("bench_")
    )
    chosen = argv or topics
    unknown = [t for t in chosen if t not in topics]
    if unknown:
        print(
            f"unknown benchmark {', '.join(unknown)}; known: {', '.join(topics)}", file=sys.stderr
        )
        return 2
    for topic in chosen:
        print(f"== bench {topic}", flush=True)
        importlib.import_module(f"aerolang.bench.bench_{topic}").main()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
