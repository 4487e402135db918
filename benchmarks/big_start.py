"""How a big mesh starts (issue 28, item 3): the shuttle on N x Radau(3), one NLP solve of a
few IPOPT iterations, timed in its parts: judo's transcription, CasADi's solver build,
IPOPT's start (its first evaluations and MUMPS' analysis of the KKT matrix, up to the line
of iteration 0), the first iteration and the mean of the later ones.

    PYTHONPATH=src python benchmarks/big_start.py                       # N = 500 ... 5000
    PYTHONPATH=src python benchmarks/big_start.py --sizes 500 5000 --iterations 6
    PYTHONPATH=src python benchmarks/big_start.py --mumps-pivot-order 7 # MUMPS' own choice

Each iteration is timed by the moment its line of IPOPT's output arrives (the output is read
from a pipe by a thread of this process), in wall time and in the process's CPU time; the
CPU time is the figure on a shared machine. The options are judo's for a default solve
(``MeshSolver.nlp_options``) with ``max_iter`` and ``print_level`` 5 over them, and
``mumps_pivot_order`` when given. The table is in benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))

import space_shuttle  # noqa: E402

from judo import interesso  # noqa: E402
from judo.interesso.assessment.tolerance import Tolerance  # noqa: E402
from judo.interesso.solvers.nlp import solve_nlp  # noqa: E402
from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings  # noqa: E402
from judo.interesso.transcription.transcribe import transcribe  # noqa: E402

SIZES = (500, 1000, 2000, 5000)
ITERATION = re.compile(r"^\s*(\d+)r?\s+[-+]?\d")


@dataclass(frozen=True)
class Stamp:
    """When a line of the solver's output arrived: wall and CPU seconds, and the line."""

    wall: float
    cpu: float
    line: str


class Stamped:
    """Within it, what the process writes to its standard output goes to ``stamps`` instead,
    a line at a time, each with the wall and CPU time at which it arrived."""

    def __init__(self) -> None:
        self.stamps: list[Stamp] = []

    def __enter__(self) -> Stamped:
        sys.stdout.flush()
        self.saved = os.dup(1)
        read, write = os.pipe()
        os.dup2(write, 1)
        os.close(write)
        self.reader = threading.Thread(target=self._read, args=(read,), daemon=True)
        self.reader.start()
        return self

    def _read(self, descriptor: int) -> None:
        with os.fdopen(descriptor, "r", errors="replace") as stream:
            for line in stream:
                self.stamps.append(Stamp(time.perf_counter(), time.process_time(), line))

    def __exit__(self, *exc: object) -> None:
        sys.stdout.flush()
        os.dup2(self.saved, 1)  # closes the pipe's last writer: the reader ends
        os.close(self.saved)
        self.reader.join(timeout=10)


@dataclass(frozen=True)
class Row:
    """One size's costs: (wall, CPU) seconds of each part."""

    size: int
    variables: int
    transcription: tuple[float, float]
    solver: tuple[float, float]
    start: tuple[float, float]
    first: tuple[float, float]
    later: tuple[float, float]  # the mean over the iterations after the first
    iterations: int


def measure(size: int, iterations: int, pivot_order: int | None) -> Row:
    """One solve of the shuttle on ``size`` x Radau(3) for ``iterations`` IPOPT iterations."""
    dop, _ = space_shuttle.build(interesso.Optimizer())
    started = time.perf_counter(), time.process_time()
    mesh = interesso.Mesh.uniform(size, 3)
    nlp, _ = transcribe(dop._problem, [mesh], family=interesso.Radau)  # noqa: SLF001
    transcribed = time.perf_counter(), time.process_time()
    options = MeshSolver(SolverSettings()).nlp_options(Tolerance(1e-6))
    options |= {"max_iter": iterations, "print_level": 5, "sb": "yes"}
    if pivot_order is not None:
        options["mumps_pivot_order"] = pivot_order
    with Stamped() as output:
        solve_nlp(nlp, "ipopt", options, expand=False)
    lines = [stamp for stamp in output.stamps if ITERATION.match(stamp.line)]
    if len(lines) < 3:
        raise RuntimeError(f"{size} intervals: IPOPT printed {len(lines)} iteration lines")
    # IPOPT's first line (its problem's sizes) ends CasADi's build of the solver.
    built = (output.stamps[0].wall, output.stamps[0].cpu)

    def between(a: tuple[float, float], b: tuple[float, float], count: int = 1) -> tuple:
        return ((b[0] - a[0]) / count, (b[1] - a[1]) / count)

    at = [(stamp.wall, stamp.cpu) for stamp in lines]
    return Row(
        size=size,
        variables=nlp.z.numel(),
        transcription=between(started, transcribed),
        solver=between(transcribed, built),
        start=between(built, at[0]),
        first=between(at[0], at[1]),
        later=between(at[1], at[-1], len(at) - 2),
        iterations=len(at) - 1,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", nargs="+", type=int, default=list(SIZES))
    parser.add_argument("--iterations", type=int, default=5, help="IPOPT's max_iter (5)")
    parser.add_argument("--mumps-pivot-order", type=int, default=None)
    arguments = parser.parse_args()
    measure(min(arguments.sizes), 2, arguments.mumps_pivot_order)  # untimed: imports, caches
    print("| N | NLP variables | transcription s | solver build s | IPOPT's start s "
          "| first iteration s | later iteration s | iterations |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for size in arguments.sizes:
        row = measure(size, arguments.iterations, arguments.mumps_pivot_order)

        def cell(pair: tuple[float, float]) -> str:
            return f"{pair[1]:.3f} ({pair[0]:.3f})"

        print(
            f"| {size} | {row.variables} | {cell(row.transcription)} | {cell(row.solver)} "
            f"| {cell(row.start)} | {cell(row.first)} | {cell(row.later)} | {row.iterations} |",
            flush=True,
        )
    print("\nCPU seconds (wall seconds).")


if __name__ == "__main__":
    main()
