"""How many MUMPS factorizations each NLP solve of a default solve takes, and how many of them
IPOPT rejected for a wrong inertia (too many negative eigenvalues: the Hessian regularised and
factorised again), read from IPOPT's own output at ``print_level`` 8.

    PYTHONPATH=src python benchmarks/factorizations.py                  # the five problems
    PYTHONPATH=src python benchmarks/factorizations.py space_shuttle cart_pole
    PYTHONPATH=src python benchmarks/factorizations.py space_shuttle --expert hs 33  # its NLP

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
import importlib.util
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


#: The hand-written CasADi of issue 28 (one SX Function mapped over the nodes, hand scaling).
EXPERT = Path(__file__).resolve().parents[2] / "shared" / "expert_peers" / "peers.py"


def expert_printed(name: str, method: str, intervals: int) -> str:
    """What IPOPT prints at ``print_level`` 8 in the expert's solve of problem ``name``
    (``EXPERT``'s ``build``: ``method`` hs, lgr3 or trap on ``intervals`` uniform intervals),
    with the expert's own options otherwise."""
    spec = importlib.util.spec_from_file_location("expert_peers", EXPERT)
    if spec is None or spec.loader is None:
        raise FileNotFoundError(f"the expert's code is not at {EXPERT}")
    peers = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(peers)
    opti, _, _ = peers.build(name, method, intervals)
    ipopt = {"print_level": 8, "sb": "no", "tol": 1e-8, "max_iter": 3000}
    casadi_options = {"expand": True, "detect_simple_bounds": True, "print_time": False}
    opti.solver("ipopt", casadi_options, {**ipopt, "linear_solver": "mumps"})
    printed = io.StringIO()
    # Not converged (a RuntimeError from Opti): the counts still tell.
    with contextlib.redirect_stdout(printed), contextlib.suppress(RuntimeError):
        opti.solve()
    return printed.getvalue()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", default=list(FIVE))
    parser.add_argument(
        "--expert", nargs=2, metavar=("METHOD", "N"), help="the expert's NLP instead of judo's"
    )
    arguments = parser.parse_args(argv)
    columns = ("variables", "iterations", "factorizations", "wrong inertia", "factor size")
    for name in arguments.problems:
        print(f"\n{name}\n\n| {' | '.join(columns)} | largest lg(rg) |")
        print("|" + "---:|" * (len(columns) + 1))
        if arguments.expert:
            printed = expert_printed(name, arguments.expert[0], int(arguments.expert[1]))
        else:
            printed = solve_printed(name)
        for row in counted(printed):
            print("| " + " | ".join(str(row[c]) for c in (*columns, "largest lg(rg)")) + " |")


if __name__ == "__main__":
    main()
