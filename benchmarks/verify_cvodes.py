"""Would CVODES (SUNDIALS, through ``casadi.integrator``) serve ``verify()``'s drift better than
``solve_ivp``'s DOP853? (issue 29, item 8.)

For each problem named (default: the two seeds and three library problems), solved once with
its library options, the drift of the first phase (the whole phase simulated interval by
interval, the state carried on) is integrated at ``verify()``'s two tolerances, 1e-10 and 1e-12,
three ways: judo's own (``solve_ivp``, DOP853, on the CasADi-compiled deviation), and CVODES
with BDF (Newton iterations) and with Adams (functional iterations) on the same deviation
equation, in the same normalised time, with the same per-state absolute tolerances (the state
is divided by them, so CVODES' scalar ``abstol`` is 1). Printed per problem and integrator:
the median wall time of ``--repeat`` runs (the two tolerances together, in alternating order
of the integrators), the tighter run's largest relative deviation, and the integrator error
estimate ``verify()`` would print (the largest difference between the two runs): a deviation
is conclusive only when it is ten times above that.

    python benchmarks/verify_cvodes.py [--repeat 3] [--only cart_pole space_shuttle ...]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from collections.abc import Callable

import casadi
import numpy as np

from judo.interesso.compilation.resimulation import _chebyshev
from judo.model._verify_phase import _PhaseCheck

PROBLEMS = ["cart_pole", "space_shuttle", "orbit_transfer", "van_der_pol", "goddard_three_phase"]
CVODES = {
    "CVODES BDF": {},
    "CVODES Adams": {
        "linear_multistep_method": "adams",
        "nonlinear_solver_iteration": "functional",
    },
}


def cvodes_drift(check: _PhaseCheck, options: dict) -> Callable[[float, float], np.ndarray]:
    """The drift of ``check``'s phase by CVODES: ``(rtol, atol) -> deviations`` as judo's."""
    dynamics = check.rhs
    n, m, degree = dynamics.states, dynamics.controls, check.references.degree
    size = degree + 1
    tau, z = casadi.SX.sym("tau"), casadi.SX.sym("z", n)
    p = casadi.SX.sym("p", 2 * n * size + m * size + 3)
    reference, slope = p[: n * size], p[n * size : 2 * n * size]
    series, interval = p[2 * n * size : 2 * n * size + m * size], p[-3:]
    ends = np.nextafter(check.edges[1:], -np.inf)

    def parameters(k: int) -> np.ndarray:
        return np.concatenate(
            [
                check.references.coefficients[:, k].T.ravel(),
                check.references.derivatives[:, k].T.ravel(),
                check.controls.coefficients[:, k].T.ravel(),
                [check.edges[k], check.steps[k], ends[k]],
            ]
        )

    def drift(rtol: float, atol: float) -> np.ndarray:
        weights = atol * check.scales
        basis = _chebyshev(2 * tau - 1, degree)
        state = casadi.mtimes(casadi.reshape(reference, n, size), basis) + weights * z
        controls = casadi.mtimes(casadi.reshape(series, m, size), basis)
        time = casadi.fmin(interval[0] + interval[1] * tau, interval[2])
        rate = interval[1] * dynamics.function(time, state, controls)
        rate = (rate - casadi.mtimes(casadi.reshape(slope, n, size), basis)) / weights
        integrator = casadi.integrator(
            "drift",
            "cvodes",
            {"x": z, "t": tau, "p": p, "ode": rate},
            0.0,
            list(check.tau),
            {"abstol": 1.0, "reltol": rtol, "max_num_steps": 100000, **options},
        )
        out = np.empty((n, check.intervals, check.tau.size))
        carried = np.zeros(n)
        for k in range(check.intervals):
            start = (carried + check.start_offsets[:, k]) / weights
            result = integrator(x0=start, p=parameters(k))["xf"]
            out[:, k] = np.asarray(result) * weights[:, None] + check.offsets[:, k]
            carried = out[:, k, -1]
        return out

    return drift


def _integrators(
    check: _PhaseCheck, factor: float
) -> dict[str, Callable[[float, float], np.ndarray]]:
    def dop853(rtol: float, atol: float) -> np.ndarray:
        return check._drift(rtol, atol * check.scales)

    ways = {"solve_ivp DOP853": dop853}
    for label, extra in CVODES.items():
        drift = cvodes_drift(check, extra)
        suffix = "" if factor == 1 else f" (tolerances x {factor:g})"
        ways[label + suffix] = lambda rtol, atol, drift=drift: drift(rtol * factor, atol * factor)
    return ways


def relative(deviations: np.ndarray, scales: np.ndarray) -> float:
    return float(np.max(np.abs(deviations.reshape(scales.size, -1)).max(axis=1) / scales))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", nargs="*", default=PROBLEMS)
    parser.add_argument(
        "--cvodes-factor", type=float, default=1.0, help="CVODES' tolerances times this"
    )
    options = parser.parse_args(argv)
    from judo import interesso
    from judo.problems import problem
    from judo.problems._runner import optimizer_options

    warnings.simplefilter("ignore")
    print("| problem | intervals | integrator | s (both runs) | drift | integrator error |")
    print("| --- | ---: | --- | ---: | ---: | ---: |")
    for name in options.only:
        entry = problem(name)
        dop = entry.build(interesso.Optimizer(**optimizer_options(entry)))
        dop.optimize()
        check = _PhaseCheck(dop.problem, dop.solution, 0, 1e-10, 1e-10, "DOP853", 200)
        ways = _integrators(check, options.cvodes_factor)
        times: dict[str, list[float]] = {label: [] for label in ways}
        results: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for k in range(options.repeat):
            order = list(ways) if k % 2 == 0 else list(ways)[::-1]
            for label in order:
                started = time.perf_counter()
                results[label] = (ways[label](1e-10, 1e-10), ways[label](1e-12, 1e-12))
                times[label].append(time.perf_counter() - started)
        for label, (loose, tight) in results.items():
            print(
                f"| {name} | {check.intervals} | {label} | {statistics.median(times[label]):.3f} "
                f"| {relative(tight, check.scales):.3e} "
                f"| {relative(loose - tight, check.scales):.1e} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
