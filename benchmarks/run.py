"""judo against the tools users would pick instead: time to a given accuracy, side by side.

Each problem of ``problems.py`` is solved by judo's default solve (refinement to its default
tolerance) and, on a sweep of fixed meshes, by judo on each point family and by the peers
(``peers/``): hand-written CasADi Opti (trapezoidal, Hermite-Simpson, Radau), rockit, Pyomo.DAE
GEKKO, dymos, yapss, opty, pycollo and mpopt; a peer's own mesh refinement to its own tolerance
(``pycollo-refine``) runs, like judo's default, once per round. A peer that is not installed,
or cannot run here, is skipped with the reason.

At each mesh all tools still sweeping run in turn (A B C A B C ...), ``--repeat`` times, with
judo's default solve in every round; times are medians of wall time from the first model
statement to the solution. A tool stops sweeping once its objective is within 1e-6 relative of
the reference or once a solve takes longer than the cap (``--cap``, seconds; it is also IPOPT's
``max_cpu_time``), and a solve over the cap is not repeated. Two tables follow: every solve (status,
objective, relative error, IPOPT iterations, time, and the ratio of its time to judo's default
solve), and per tool the smallest mesh that reaches 1e-6 relative accuracy and its time.

    python benchmarks/run.py                    # everything, 3 repeats (tens of minutes)
    python benchmarks/run.py --quick            # a smoke test of a few seconds
    python benchmarks/run.py --problems cart_pole --tools judo opti-radau rockit-collocation
"""

from __future__ import annotations

import argparse
import importlib
import math
import statistics
import sys
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from peers._run import Run  # noqa: E402
from problems import PROBLEMS, Problem  # noqa: E402

TARGET = 1e-6
MESHES = (10, 20, 40, 80, 160, 320)


@dataclass(frozen=True)
class Tool:
    """A tool of the comparison: its module in peers/, the keywords of its ``solve``, and
    whether it solves on the swept fixed meshes (judo's default solve does not)."""

    module: str
    options: dict = field(default_factory=dict)
    fixed_mesh: bool = True

    def solve(self, problem: Problem, intervals: int | None, cap: float) -> Run:
        solve = importlib.import_module(f"peers.{self.module}").solve
        if self.fixed_mesh:
            return solve(problem, intervals, cap=cap, **self.options)
        return solve(problem, cap=cap, **self.options)

    def unavailable(self) -> str | None:
        """None if the tool can run here, else why not."""
        try:
            module = importlib.import_module(f"peers.{self.module}")
        except ImportError as error:
            return f"not installed ({error})"
        return module.available()


TOOLS = {
    "judo": Tool("judo_tool", fixed_mesh=False),
    "judo-radauiia": Tool("judo_tool", {"points": "radauiia"}),
    "judo-radau": Tool("judo_tool", {"points": "radau"}),
    "judo-lobatto": Tool("judo_tool", {"points": "lobatto"}),
    "judo-gauss": Tool("judo_tool", {"points": "gauss"}),
    "judo-residuals": Tool("judo_tool", {"method": "alternating"}),
    "opti-trapezoidal": Tool("opti", {"scheme": "trapezoidal"}),
    "opti-hermite-simpson": Tool("opti", {"scheme": "hermite_simpson"}),
    "opti-radau": Tool("opti", {"scheme": "radau"}),
    # The same, with expand and detect_simple_bounds, as an expert CasADi user writes it.
    "opti-trapezoidal-expert": Tool("opti", {"scheme": "trapezoidal", "expert": True}),
    "opti-hermite-simpson-expert": Tool("opti", {"scheme": "hermite_simpson", "expert": True}),
    "opti-radau-expert": Tool("opti", {"scheme": "radau", "expert": True}),
    "rockit-shooting": Tool("rockit_peer", {"method": "shooting"}),
    "rockit-collocation": Tool("rockit_peer", {"method": "collocation"}),
    "pyomo-collocation": Tool("pyomo_peer", {"method": "collocation"}),
    "pyomo-backward": Tool("pyomo_peer", {"method": "finite_difference"}),
    "gekko": Tool("gekko_peer"),
    "dymos-radau": Tool("dymos_peer"),
    "yapss-lgr": Tool("yapss_peer"),
    "yapss-lgr-10": Tool("yapss_peer", {"points": 10}),
    "opty-backward": Tool("opty_peer", {"method": "backward"}),
    "opty-midpoint": Tool("opty_peer", {"method": "midpoint"}),
    "pycollo": Tool("pycollo_peer"),
    "pycollo-refine": Tool("pycollo_peer", {"refine": True}, fixed_mesh=False),
    "mpopt": Tool("mpopt_peer"),
    "mpopt-h-adaptive": Tool("mpopt_peer", {"adaptive": True}),
}


@dataclass
class Row:
    """The runs of one tool on one problem and mesh (None: judo's default solve)."""

    problem: str
    tool: str
    intervals: int | None
    runs: list[Run] = field(default_factory=list)

    @property
    def time(self) -> float:
        return statistics.median(run.time for run in self.runs)

    @property
    def last(self) -> Run:
        return self.runs[-1]

    @property
    def status(self) -> str:
        return "ok" if all(run.success for run in self.runs) else self.last.status

    def error(self, problem: Problem) -> float:
        return problem.relative_error(self.last.objective)


def sweep(problem: Problem, tools: list[str], meshes: tuple[int, ...], repeat: int,
          cap: float, log=print) -> list[Row]:  # noqa: ANN001  # fmt: skip
    """Solve one problem with every tool, interleaved, mesh by mesh (see the module)."""
    default = Row(problem.name, "judo", None) if "judo" in tools else None
    refining = [Row(problem.name, name, None) for name in tools
                if name != "judo" and not TOOLS[name].fixed_mesh]  # fmt: skip
    sweeping = [name for name in tools if TOOLS[name].fixed_mesh]
    rows = ([default] if default else []) + refining
    for intervals in meshes if sweeping else (None,):
        level = [Row(problem.name, name, intervals) for name in sweeping]
        for _ in range(repeat):
            if default is not None:
                default.runs.append(TOOLS["judo"].solve(problem, None, cap))
            for row in refining:  # each solve refines its own mesh: one per round, up to repeat
                if len(row.runs) < repeat and (not row.runs or row.runs[0].time <= cap):
                    row.runs.append(TOOLS[row.tool].solve(problem, None, cap))
            for row in level:
                if not row.runs or row.runs[0].time <= cap:  # one over-long solve is enough
                    row.runs.append(TOOLS[row.tool].solve(problem, intervals, cap))
        for row in level:
            if row.error(problem) <= TARGET or row.time > cap:
                sweeping.remove(row.tool)
        rows.extend(level)
        if not sweeping:
            break
    for row in rows:  # printed at the end, when judo's default time is known
        log(_solve_line(problem, row, default))
    return rows


def _solve_line(problem: Problem, row: Row, default: Row | None) -> str:
    mesh = "default" if row.intervals is None else str(row.intervals)
    ratio = f"{row.time / default.time:7.2f}" if default and default.runs else f"{'':7}"
    return (f"{problem.name:<16}{row.tool:<22}{mesh:>8} {row.status:<22}"
            f"{row.last.objective:>15.9f}{row.error(problem):>10.1e}{row.last.iterations:>6}"
            f"{row.time:>9.3f}{ratio}")  # fmt: skip


SOLVES_HEADER = (f"{'problem':<16}{'tool':<22}{'mesh':>8} {'status':<22}{'objective':>15}"
                 f"{'rel.err':>10}{'iter':>6}{'time s':>9}{'ratio':>7}")  # fmt: skip


def first_accurate(rows: list[Row], problem: Problem, tool: str) -> Row | None:
    """The smallest mesh (or judo's default solve) of a tool within TARGET of the reference."""
    for row in rows:
        if row.tool == tool and row.status == "ok" and row.error(problem) <= TARGET:
            return row
    return None


def accuracy_table(results: dict[str, list[Row]], tools: list[str]) -> list[str]:
    """Per problem and tool: the first mesh within 1e-6, its median time and ratio to judo."""
    lines = [f"{'problem':<16}{'tool':<22}{'mesh':>8}{'rel.err':>10}{'time s':>9}{'ratio':>7}"]
    lines.append("-" * len(lines[0]))
    for name, rows in results.items():
        problem = PROBLEMS[name]
        judo = first_accurate(rows, problem, "judo")
        for tool in tools:
            tried = [row for row in rows if row.tool == tool]
            if not tried:
                continue
            row = first_accurate(rows, problem, tool)
            if row is None:
                best = min(tried, key=lambda r: _finite(r.error(problem)))
                lines.append(f"{name:<16}{tool:<22}{'-':>8}   not reached: best "
                             f"{best.error(problem):.1e} at {best.intervals or 'default'} "
                             f"({best.status})")  # fmt: skip
                continue
            mesh = "default" if row.intervals is None else str(row.intervals)
            ratio = f"{row.time / judo.time:7.2f}" if judo else f"{'':7}"
            lines.append(f"{name:<16}{tool:<22}{mesh:>8}{row.error(problem):>10.1e}"
                         f"{row.time:>9.3f}{ratio}")  # fmt: skip
    return lines


def _finite(value: float) -> float:
    return value if math.isfinite(value) else math.inf


def run(problems: list[str], tools: list[str], meshes: tuple[int, ...], repeat: int,
        cap: float, log=print) -> dict[str, list[Row]]:  # noqa: ANN001  # fmt: skip
    """Skip the unavailable tools (saying why), sweep every problem, print both tables."""
    usable = []
    for name in tools:
        reason = TOOLS[name].unavailable()
        if reason is None:
            usable.append(name)
        else:
            log(f"skipped {name}: {reason}")
    log(f"\nSolves (median of {repeat}; ratio = time / judo default time; target {TARGET:g})")
    log(SOLVES_HEADER)
    log("-" * len(SOLVES_HEADER))
    results = {name: sweep(PROBLEMS[name], usable, meshes, repeat, cap, log) for name in problems}
    log(f"\nTime to {TARGET:g} relative accuracy of the objective (smallest mesh reaching it)")
    for line in accuracy_table(results, usable):
        log(line)
    log("\nReferences: " + "; ".join(f"{p.name} {p.reference:.10g} ({p.source})"
                                     for p in map(PROBLEMS.get, problems)))  # fmt: skip
    return results


def main(argv: list[str] | None = None) -> dict[str, list[Row]]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick",
        action="store_true",
        help="cart-pole, judo and hand-written Radau, meshes 10-40, one repeat",
    )
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--problems", nargs="*", choices=list(PROBLEMS), default=list(PROBLEMS))
    parser.add_argument("--tools", nargs="*", choices=list(TOOLS), default=list(TOOLS))
    parser.add_argument("--meshes", nargs="*", type=int, default=list(MESHES))
    parser.add_argument("--cap", type=float, default=60.0, help="CPU seconds per solve")
    arguments = parser.parse_args(argv)  # fmt: skip
    if arguments.quick:
        return run(["cart_pole"], ["judo", "opti-radau"], (10, 20, 40), 1, 20.0)
    return run(arguments.problems, arguments.tools, tuple(arguments.meshes), arguments.repeat,
               arguments.cap)  # fmt: skip


if __name__ == "__main__":
    main()
