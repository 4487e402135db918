"""The library's NLP solves one by one, by kind, with their IPOPT iterations (issue 28).

Every NLP solve of ``python -m judo.problems`` is classed by how it starts: ``cold`` (the
user's guesses), ``warm`` (a solution on another mesh, without its multipliers: the chattering
remedy's smoothed problems, the policies' re-solves), ``dual`` (a refinement from the carried
multipliers of the solve before) or ``check`` (the certificate's solve on halved meshes). One
line per problem gives each solve as kind letter and iterations (``C13 D10 K5``; ``!`` after a
solve that did not end LOCALLY_SOLVED), then the iterations by kind over all problems.
``--set KIND JSON`` lays more IPOPT options over one kind's (to measure a candidate without
editing the code); the library's own table follows.

    PYTHONPATH=src python benchmarks/warm_solves.py --fast
    PYTHONPATH=src python benchmarks/warm_solves.py --only bryson_denham_ninth rayleigh_mixed
    PYTHONPATH=src python benchmarks/warm_solves.py --fast --set dual '{"mu_init": 1e-7}'

The measurements are in benchmarks/README.md ("Against the code an expert writes", branch
warm5).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from collections import Counter, defaultdict
from collections.abc import Iterator
from typing import Any

from judo.interesso.refinement import check
from judo.interesso.solving import meshsolve
from judo.problems import _runner

KINDS = {"cold": "C", "warm": "W", "dual": "D", "check": "K"}


@contextlib.contextmanager
def recording(extra: dict[str, dict[str, Any]]) -> Iterator[dict[str, list[tuple[str, int, str]]]]:
    """Within it, every NLP solve recorded by problem (kind, iterations, status), with the
    options ``extra[kind]`` laid over its own."""
    solves: dict[str, list[tuple[str, int, str]]] = defaultdict(list)
    state = {"problem": "", "check": False}
    solve_nlp, check_solve, solve_row = meshsolve.solve_nlp, check._check_solve, _runner.solve_row

    def kind_of(options: dict[str, Any]) -> str:
        if options.get("warm_start_init_point") == "yes":
            return "check" if state["check"] else "dual"
        return "warm" if "mu_init" in options else "cold"

    def solved(nlp, which, options, *rest):  # noqa: ANN001, ANN002, ANN202
        kind = kind_of(options)
        result = solve_nlp(nlp, which, {**options, **extra.get(kind, {})}, *rest)
        solves[state["problem"]].append((kind, int(result.iterations), result.status.name))
        return result

    def checked(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        state["check"] = True
        try:
            return check_solve(*args, **kwargs)
        finally:
            state["check"] = False

    def row(problem, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN202
        state["problem"] = problem.name
        return solve_row(problem, *args, **kwargs)

    meshsolve.solve_nlp, check._check_solve, _runner.solve_row = solved, checked, row
    try:
        yield solves
    finally:
        meshsolve.solve_nlp, check._check_solve, _runner.solve_row = (
            solve_nlp,
            check_solve,
            solve_row,
        )


def report(solves: dict[str, list[tuple[str, int, str]]]) -> None:
    """A line per problem, then the iterations and solves by kind."""
    iterations: Counter[str] = Counter()
    counts: Counter[str] = Counter()
    for problem, rows in solves.items():
        cells = [
            f"{KINDS[kind]}{its}{'' if status == 'LOCALLY_SOLVED' else '!'}"
            for kind, its, status in rows
        ]
        print(f"{problem:36s} {sum(its for _, its, _ in rows):5d}  {' '.join(cells)}")
        for kind, its, _ in rows:
            iterations[kind] += its
            counts[kind] += 1
    by_kind = ", ".join(f"{kind} {iterations[kind]} in {counts[kind]}" for kind in KINDS)
    print(f"iterations {sum(iterations.values())}: {by_kind} solves\n")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", nargs=2, action="append", default=[], metavar=("KIND", "JSON"))
    arguments, library = parser.parse_known_args()
    extra: dict[str, dict[str, Any]] = {}
    for kind, options in arguments.set:
        if kind not in KINDS:
            parser.error(f"--set: the kind must be one of {', '.join(KINDS)}, got {kind!r}")
        extra[kind] = json.loads(options)
    with recording(extra) as solves:
        code = _runner.main(library)
    report(solves)
    return code


if __name__ == "__main__":
    sys.exit(main())
