"""Hand-written CasADi MPC of the cart-pole (mpc_scenario), written as an expert would.

Radau IIA collocation of degree 3 on the 20 intervals (the states at each interval's start
and its 3 Radau points, the controls at the Radau points): the dynamics once as an SX
Function mapped over the nodes of each Radau point, the whole NLP an SX graph (what
``expand`` makes of an MX one), built once for ``nlpsol``. The measured state and the
terminal state are fixed by the bounds of the first and last state nodes (no constraint
rows); each step shifts the last solution one interval (primal, the bounds' and the
constraints' multipliers; the tail repeats the last node), passes ``lam_x0``/``lam_g0``, and
solves with the warm IPOPT options judo's controller uses (a cold solver for the first step).
Nothing is built after the constructor.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from . import mpc_scenario as sc

# The same as judo.interesso.solving.receding.WARM_IPOPT (copied: the peer imports nothing of judo).
WARM = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-9,
    "warm_start_bound_frac": 1e-9,
    "warm_start_slack_bound_push": 1e-9,
    "warm_start_slack_bound_frac": 1e-9,
    "warm_start_mult_bound_push": 1e-9,
    "mu_init": 1e-6,
}
BASE = {"print_level": 0, "sb": "yes", "tol": 1e-8, "mumps_pivot_order": 6}


def radau3() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """tau = 0 and the 3 Radau IIA points; C[i, j] the derivative of basis i at point j; the
    quadrature weights of the 3 points."""
    tau = np.array([0.0, *ca.collocation_points(3, "radau")])
    C, w = np.zeros((4, 4)), np.zeros(3)
    for i in range(4):
        p = np.poly1d([1.0])
        for r in range(4):
            if r != i:
                p *= np.poly1d([1.0, -tau[r]]) / (tau[i] - tau[r])
        C[i] = np.polyder(p)(tau)
        if i > 0:
            q = np.poly1d([1.0])
            for r in range(1, 4):
                if r != i:
                    q *= np.poly1d([1.0, -tau[r]]) / (tau[i] - tau[r])
            w[i - 1] = np.polyint(q)(1.0)
    return tau, C, w


class CasadiMPC:
    """The controller: ``step(state, time) -> (control, iterations, status)``; ``buffered``
    calls the warm solver through CasADi's ``FunctionBuffer`` on numpy arrays made once (no
    conversion to DM and back), as judo's FixedMeshNLP does."""

    def __init__(
        self, intervals: int = sc.INTERVALS, degree: int = 3, buffered: bool = False
    ) -> None:
        assert degree == 3
        N, nx = intervals, 4
        tau, C, w = radau3()
        h = sc.HORIZON / N
        x, u = ca.SX.sym("x", nx), ca.SX.sym("u")
        F = ca.Function("F", [x, u], [ca.vertcat(*sc.rates(x, u, ca.sin, ca.cos))])
        X, U = ca.SX.sym("X", nx, 3 * N + 1), ca.SX.sym("U", 1, 3 * N)
        defects, cost = [], 0
        for j in range(1, 4):
            xj, uj = X[:, j : 3 * N + 1 : 3], U[:, j - 1 : 3 * N : 3]
            slope = sum(C[i, j] * X[:, i : 3 * (N - 1) + i + 1 : 3] for i in range(4))
            defects.append(slope - h * F.map(N)(xj, uj))
            cost = cost + h * w[j - 1] * ca.sum2(uj**2)
        # One column of defects a collocation node, in time order (node 3k + j - 1).
        G = ca.horzcat(*[d[:, k] for k in range(N) for d in defects])
        self.N, self.nx = N, nx
        z = ca.vertcat(ca.vec(X), ca.vec(U))
        nlp = {"x": z, "f": cost, "g": ca.vec(G)}
        common = {"print_time": False, "error_on_fail": False}
        self.cold = ca.nlpsol("cold", "ipopt", nlp, {**common, "ipopt": BASE})
        self.warm = ca.nlpsol("warm", "ipopt", nlp, {**common, "ipopt": {**BASE, **WARM}})
        nX = nx * (3 * N + 1)
        lower, upper = np.full((nx, 3 * N + 1), -np.inf), np.full((nx, 3 * N + 1), np.inf)
        lower[0], upper[0] = 0.0, sc.R_MAX
        lower[:, -1] = upper[:, -1] = sc.FINAL
        self.lbx = np.concatenate([lower.ravel("F"), np.full(3 * N, -sc.U_MAX)])
        self.ubx = np.concatenate([upper.ravel("F"), np.full(3 * N, sc.U_MAX)])
        self.lbg = self.ubg = np.zeros(G.numel())
        # The seed's guess: r and theta on straight lines to their final values, the rest 0.
        t = np.concatenate([[0.0], (np.arange(N)[:, None] + tau[None, 1:]).ravel() / N])
        guess = np.zeros((nx, 3 * N + 1))
        guess[0], guess[2] = t * sc.FINAL[0], t * sc.FINAL[2]
        self.start = np.concatenate([guess.ravel("F"), np.zeros(3 * N)])
        self.nX = nX
        self.weights = w
        self.columns = self._shift_map()
        self.last = None
        self.buffered = buffered
        if buffered:
            f = self.warm
            self.inputs = {n: np.zeros(f.nnz_in(i)) for i, n in enumerate(f.name_in())}
            self.outputs = {n: np.zeros(f.nnz_out(i)) for i, n in enumerate(f.name_out())}
            self.inputs["lbx"], self.inputs["ubx"] = self.lbx.copy(), self.ubx.copy()
            self.inputs["lbg"], self.inputs["ubg"] = self.lbg.copy(), self.ubg.copy()
            self.buffer, self.trigger = f.buffer()
            for i, n in enumerate(f.name_in()):
                self.buffer.set_arg(i, self.inputs[n].data)
            for i, n in enumerate(f.name_out()):
                self.buffer.set_res(i, self.outputs[n].data)

    def _shift_map(self) -> np.ndarray:
        """z index map of a one-interval shift (3 node columns); the tail repeats the last."""
        N, nx = self.N, self.nx
        states = np.minimum(np.arange(3 * N + 1) + 3, 3 * N)
        controls = np.minimum(np.arange(3 * N) + 3, 3 * N - 1)
        x_index = (states[:, None] * nx + np.arange(nx)[None, :]).ravel()
        return np.concatenate([x_index, self.nX + controls])

    def _shift_rows(self, lam_g: np.ndarray) -> np.ndarray:
        nodes = np.minimum(np.arange(3 * self.N) + 3, 3 * self.N - 1)
        return lam_g.reshape(-1, self.nx)[nodes].ravel()

    def _buffered_step(self, state: np.ndarray) -> tuple[float, int, str]:
        z, lam_x, lam_g = self.last
        inputs, out = self.inputs, self.outputs
        inputs["lbx"][: self.nx] = inputs["ubx"][: self.nx] = state
        inputs["x0"][:] = z[self.columns]
        inputs["lam_x0"][:] = lam_x[self.columns]
        inputs["lam_g0"][:] = self._shift_rows(lam_g)
        self.trigger()
        stats = self.buffer.stats()
        self.last = (out["x"].copy(), out["lam_x"].copy(), out["lam_g"].copy())
        u = self.last[0][self.nX : self.nX + 3] @ self.weights
        return (
            float(np.clip(u, -sc.U_MAX, sc.U_MAX)),
            int(stats["iter_count"]),
            stats["return_status"],
        )

    def step(self, state: np.ndarray, time: float) -> tuple[float, int, str]:
        if self.buffered and self.last is not None:
            return self._buffered_step(state)
        lbx, ubx = self.lbx.copy(), self.ubx.copy()
        lbx[: self.nx] = ubx[: self.nx] = state
        if self.last is None:
            solver = self.cold
            arguments = {"x0": self.start}
        else:
            z, lam_x, lam_g = self.last
            solver = self.warm
            arguments = {"x0": z[self.columns], "lam_x0": lam_x[self.columns],
                         "lam_g0": self._shift_rows(lam_g)}  # fmt: skip
        result = solver(lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg, **arguments)
        stats = solver.stats()
        z = np.asarray(result["x"]).ravel()
        self.last = (z, np.asarray(result["lam_x"]).ravel(), np.asarray(result["lam_g"]).ravel())
        # The control held over the sample: the first interval's control polynomial's mean
        # (the Radau quadrature of its 3 points, exact), clipped to the bounds, as judo's
        # Controller(hold="mean") does.
        u = z[self.nX : self.nX + 3] @ self.weights
        return (
            float(np.clip(u, -sc.U_MAX, sc.U_MAX)),
            int(stats["iter_count"]),
            stats["return_status"],
        )
