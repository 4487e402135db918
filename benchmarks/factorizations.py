"""How many MUMPS factorizations each NLP solve of a default solve takes, and how many of them
IPOPT rejected for a wrong inertia (too many negative eigenvalues: the Hessian regularised and
factorised again), read from IPOPT's own output at ``print_level`` 8.

    PYTHONPATH=src python benchmarks/factorizations.py                  # the five problems
    PYTHONPATH=src python benchmarks/factorizations.py space_shuttle cart_pole

One row per NLP solve: its variables, IPOPT's iterations, the factorizations, those with a
wrong inertia, MUMPS' factor size (INFO(9), doubles: the fill), and IPOPT's largest
regularisation ``lg(rg)``. A warm solve that factorises twice or more per iteration, or
regularises at its first iteration, starts from multipliers that do not fit the point (issue 28,
branch warm7: the carried defects' multipliers were divided by the state scales). The output of
``print_level`` 8 slows the solves: the counts, not the times, are the measurement.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import re
import sys
from pathlib import Path

from judo import interesso

sys.path.insert(0, str(Path(__file__).resolve().parent))

from problems import PROBLEMS  # noqa: E402

FIVE = ("space_shuttle", "cart_pole", "bryson_denham", "hypersensitive", "brachistochrone")


def counted(text: str) -> list[dict[str, object]]:
    """Each IPOPT solve's counts in the text IPOPT printed at ``print_level`` 8.

    >>> counted("This is Ipopt version 3.14\\nTotal number of variables....: 5\\n"
    ...         "Calling MUMPS-2 for numerical factorization.\\n"
    ...         "Number of Iterations....: 1\\n")[0]["factorizations"]
    1
    """
    rows = []
    for part in text.split("This is Ipopt version")[1:]:
        variables = re.search(r"Total number of variables\.+:\s+(\d+)", part)
        iterations = re.search(r"Number of Iterations\.+: (\d+)", part)
        sizes = [int(size) for size in re.findall(r"INFO\(9\)\) = (\d+)", part)]
        regularised = re.findall(r"^\s*\d+\s+\S+\s+\S+\s+\S+\s+\S+\s+\S+\s+(\S+)\s", part, re.M)
        logs = [float(value) for value in regularised if re.fullmatch(r"-?\d+\.\d", value)]
        rows.append(
            {
                "variables": int(variables.group(1)) if variables else 0,
                "iterations": int(iterations.group(1)) if iterations else -1,
                "factorizations": part.count("Calling MUMPS-2 for numerical factorization"),
                "wrong inertia": part.count("Factorization failed with retval = 2"),
                "factor size": max(sizes) if sizes else 0,
                "largest lg(rg)": max(logs) if logs else None,
            }
        )
    return rows


def solve_printed(name: str) -> str:
    """What IPOPT prints at ``print_level`` 8 in the default solve of problem ``name`` (CasADi
    writes it to Python's ``sys.stdout``)."""
    options = {"print_level": 8, "sb": "no"}  # the banner separates the solves
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        model = PROBLEMS[name].judo_build(interesso.Optimizer(solver_options=options))
        model.optimize()
    return printed.getvalue()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", default=list(FIVE))
    arguments = parser.parse_args(argv)
    columns = ("variables", "iterations", "factorizations", "wrong inertia", "factor size")
    for name in arguments.problems:
        print(f"\n{name}\n\n| {' | '.join(columns)} | largest lg(rg) |")
        print("|" + "---:|" * (len(columns) + 1))
        for row in counted(solve_printed(name)):
            print("| " + " | ".join(str(row[c]) for c in (*columns, "largest lg(rg)")) + " |")


if __name__ == "__main__":
    main()
