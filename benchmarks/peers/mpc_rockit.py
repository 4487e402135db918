"""rockit's MPC of the cart-pole (mpc_scenario), written as rockit's examples advise.

``Ocp(T=2)`` with four states, one control, the measured state a parameter ``X_0`` fixed by
``ocp.at_t0(X) == X_0`` (rockit's mpc_example.py), the terminal state by ``ocp.at_tf``,
``DirectCollocation(N=20, degree=3, scheme='radau')`` (the same Radau IIA of degree 3 as the
others), and ``ocp.to_function`` for the repeated solves (rockit's repeated_solve.py: "the
faster way", which skips ``set_value``/``solve``/``sample``'s overhead): its inputs are the
parameter and the primal guesses of the states and controls on the control grid, shifted one
interval from the last solution; to_function exposes no multipliers, so the warm start is
primal only, with IPOPT's defaults otherwise (``tol`` 1e-8; IPOPT's warm-start options
need multipliers). Runs in its own environment: ``python -m venv /work/venv-rockit &&
/work/venv-rockit/bin/pip install rockit-meco``.
"""

from __future__ import annotations

import numpy as np

from . import mpc_scenario as sc


class RockitMPC:
    """The controller: ``step(state, time) -> (control, iterations, status)``."""

    def __init__(self, intervals: int = sc.INTERVALS) -> None:
        import casadi as ca
        from rockit import DirectCollocation, Ocp

        ocp = Ocp(T=sc.HORIZON)
        r, nu, theta, omega = (ocp.state() for _ in range(4))
        u = ocp.control()
        X = ca.vertcat(r, nu, theta, omega)
        for state, rate in zip((r, nu, theta, omega), sc.rates(X, u, ca.sin, ca.cos)):
            ocp.set_der(state, rate)
        X_0 = ocp.parameter(4)
        ocp.subject_to(ocp.at_t0(X) == X_0)
        ocp.subject_to(ocp.at_tf(X) == ca.vertcat(*sc.FINAL))
        ocp.subject_to(-sc.U_MAX <= (u <= sc.U_MAX))  # noqa: SIM300  (rockit's idiom)
        ocp.subject_to(0 <= (r <= sc.R_MAX), include_first=False)  # noqa: SIM300
        ocp.add_objective(ocp.integral(u**2))
        ocp.set_initial(r, ocp.t / sc.HORIZON)
        ocp.set_initial(theta, np.pi * ocp.t / sc.HORIZON)
        ocp.solver("ipopt", {"expand": True, "print_time": False, "error_on_fail": False,
                             "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-8}})  # fmt: skip
        ocp.method(DirectCollocation(N=intervals, degree=3, scheme="radau"))
        self.ocp, self.X, self.u = ocp, X, u
        ocp.set_value(X_0, np.zeros(4))
        # The first solve's guesses, as the function's inputs, from the set_initial above.
        self.solve = ocp.to_function(
            "mpc",
            [ocp.value(X_0), ocp.sample(X, grid="control")[1], ocp.sample(u, grid="control-")[1]],
            [ocp.sample(X, grid="control")[1], ocp.sample(u, grid="control-")[1]],
            ["x0", "X_init", "U_init"],
            ["X", "U"],
        )
        t = np.linspace(0, 1, intervals + 1)
        self.X_guess = np.vstack([t * sc.FINAL[0], 0 * t, t * sc.FINAL[2], 0 * t])
        self.U_guess = np.zeros((1, intervals))
        self.last = None

    def step(self, state: np.ndarray, time: float) -> tuple[float, int, str]:
        if self.last is None:
            X_init, U_init = self.X_guess, self.U_guess
        else:
            X, U = self.last  # shifted one interval, the last repeated
            X_init = np.hstack([X[:, 1:], X[:, -1:]])
            U_init = np.hstack([U[:, 1:], U[:, -1:]])
        result = self.solve(x0=state, X_init=X_init, U_init=U_init)
        X, U = np.asarray(result["X"]), np.asarray(result["U"]).reshape(1, -1)
        self.last = (X, U)
        stats = self.solve.stats()  # the to_function wrapper's stats: IPOPT's are inside
        iterations = _ipopt_iterations(self.solve)
        return float(U[0, 0]), iterations, str(stats.get("return_status", "unknown"))


def _ipopt_iterations(function) -> int:  # noqa: ANN001
    stats = function.stats()
    return int(stats.get("iter_count", -1))
