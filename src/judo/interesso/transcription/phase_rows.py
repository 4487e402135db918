"""A phase's rows besides its dynamics: its times (free or fixed, with the duration's floor),
the bounds of its node values, its path constraints, the constraints on its ends, and the
rows of the switch point refinement (control joins, kink pins, guards; see
:mod:`~judo.interesso.transcription.switch_points`). A base of the transcription's builder
(:mod:`~judo.interesso.transcription.transcribe`).
"""

from __future__ import annotations

import casadi
import numpy as np

from judo.interesso.compilation.compile import (
    PhaseFunctions,
    compile_kinks,
)
from judo.interesso.methods.discretisation import (
    PhaseLimits,
)
from judo.interesso.switching.kinks import kink_arguments
from judo.interesso.transcription._mx import divide, plus, times
from judo.interesso.transcription.blocks import NLPBlocks
from judo.interesso.transcription.ends import state_end
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.rows import Label
from judo.interesso.transcription.starts import (
    NEAR,
    duration_floor,
    magnitude,
    node_guess,
    phase_time_guess,
    time_scale,
)
from judo.interesso.transcription.switch_points import (
    control_joins,
    guard_rows,
    moves_knots,
)
from judo.interface.errors import InvalidModel
from judo.interface.expressions import VariableRef, walk


class PhaseRows(NLPBlocks):
    """The rows of a phase's times, node bounds, path and end constraints, pins and guards.

    >>> from judo.interesso.transcription.blocks import NLPBlocks
    >>> from judo.interesso.transcription.phase_rows import PhaseRows
    >>> issubclass(PhaseRows, NLPBlocks)
    True
    """

    def _moves_knots(self, grid: Grid) -> bool:
        return moves_knots(self.method, grid)

    def _add_times(self, phase: int):  # noqa: ANN202
        """The phase's initial and final times: constants when fixed, else NLP variables.

        A free end is kept :func:`~judo.interesso.transcription.starts.duration_floor` away from a
        fixed
        other end by its bound (IPOPT never leaves its bounds, so the phase never ends before
        it starts); with both ends free, :meth:`_add_duration` constrains their difference.
        Returns, for each end, ``(expression, value or NLP index, free, scale)``, the guessed
        span and the floor.
        """
        data = self.phase_data[phase]
        span = phase_time_guess(data)
        bounds = [data.initial_time.bounds(), data.final_time.bounds()]
        floor = duration_floor(span, bounds[0], bounds[1])
        fixed = [lower == upper for lower, upper in bounds]
        if fixed[0] and not fixed[1]:
            bounds[1] = (max(bounds[1][0], bounds[0][0] + floor), bounds[1][1])
        elif fixed[1] and not fixed[0]:
            bounds[0] = (bounds[0][0], min(bounds[0][1], bounds[1][1] - floor))
        ends = []
        for label, (lower, upper), start in zip(("t0", "tf"), bounds, span):
            if lower == upper:
                ends.append((casadi.MX(lower), float(lower), False, 1.0))
                continue
            scale = time_scale(start, (lower, upper), span) if self.scaling else 1.0
            end = "initial" if label == "t0" else "final"
            symbol, block = self._new(
                f"{label}_{phase}", (1, 1), Label((f"{end}({data.name})",), scaled=True)
            )
            self.bounds.add(
                np.array([lower / scale]), np.array([upper / scale]), np.array([start / scale])
            )
            ends.append((times(symbol, scale), block.start, True, scale))
        return ends[0], ends[1], span, floor

    def _add_duration(self, phase: int, duration: casadi.MX, floor: float) -> None:
        """``final - initial >= floor`` for a phase whose both ends are free."""
        name = self.problem.phases[phase].name
        self._constrain(
            duration,
            np.full(1, floor),
            np.full(1, np.inf),
            Label((f"final({name}) - initial({name}) >= {floor:g}",)),
        )

    def _add_node_bounds(
        self,
        phase: int,
        indices: list[int],
        times: np.ndarray,
        scale: np.ndarray,
        span: tuple[float, float],
        boundary: bool,
        pins: list[tuple[int, slice, float]] | None = None,
    ) -> None:
        """Bounds and guesses of a block of node values; boundary conditions become bounds;
        ``pins`` (row, columns, value) hold a row's columns at a value."""
        count = times.size
        lower = np.empty((len(indices), count))
        upper = np.empty((len(indices), count))
        start = np.empty((len(indices), count))
        for row, index in enumerate(indices):
            lower[row], upper[row], start[row] = self._node_limits(index, times, span, boundary)
        for row, columns, value in pins or []:
            lower[row, columns] = upper[row, columns] = start[row, columns] = value
        self.bounds.add(lower / scale[:, None], upper / scale[:, None], start / scale[:, None])

    def _state_scale(self, index: int, times: np.ndarray, span: tuple[float, float]) -> float:
        """A state's scale: from its guess (:func:`variable_scale`), or without one, where
        both its ends are fixed, from the line between them that the NLP starts from.

        Without a guess, the scale had been 1 (or a bound's size), whatever its boundary
        values: a brachistochrone to y = 3620 (in a unit 1000 times smaller) started 1000 times
        further from its scale than the same problem to y = 3.62, and IPOPT ended
        NUMERICAL_ERROR after 4000 iterations where the other took 25 (issue 32). One fixed
        end says where a state starts, not its size over the phase: scaled by its initial 5,
        the fed-batch bioreactor's substrate (consumed towards 0) refined to a different mesh
        and ended 1.5e-6 short of its tolerance after 10 refinements, against met at 1.3e-6 off
        scaled by 1 (tests/interesso/test_refinement_growth.py)."""
        scale = self._scale(index, times, span)
        variable = self.problem.variables[index]
        if not self.scaling or variable.start is not None:
            return scale
        lower, upper, start = self._node_limits(index, times, span, boundary=True)
        if not (lower[0] == upper[0] and lower[-1] == upper[-1]):
            return scale
        size = magnitude(float(np.max(np.abs(start))), (variable.lower, variable.upper))
        # Only a scale far from the one it replaces: a state from rest to 0.5 keeps its scale 1
        # (tests/sensitivity: the parameter sensitivities' active bounds are judged against the
        # largest multiplier, which a scale of 0.5 moved enough to change a final time's
        # derivative from 0.9428 to 0.9567).
        return size if not scale / NEAR <= size <= NEAR * scale else scale

    def _node_limits(
        self, index: int, times: np.ndarray, span: tuple[float, float], boundary: bool
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A variable's bounds at its nodes (with its boundary conditions as its end nodes'
        bounds if ``boundary``) and its starting values there (:func:`node_guess`)."""
        variable = self.problem.variables[index]
        lower = np.full(times.shape, variable.lower, dtype=float)
        upper = np.full(times.shape, variable.upper, dtype=float)
        if boundary:
            self._boundary_bounds(index, lower, upper)
        return lower, upper, node_guess(variable, times, span, lower, upper, self._guess_at)

    def _boundary_bounds(self, index: int, lower: np.ndarray, upper: np.ndarray) -> None:
        """Turn ``initial(x) in S`` and ``final(x) in S`` of state x into its end nodes' bounds."""
        for constraint in self.problem.constraints:
            end = state_end(constraint, self.problem)
            if end is None or end[0] != index:
                continue
            node = end[1]
            low, high = constraint.set.bounds()
            lower[node], upper[node] = max(lower[node], low), min(upper[node], high)
            if lower[node] > upper[node]:
                raise InvalidModel(
                    f"constraint {constraint.name} (`{constraint.function} {constraint.set}`) "
                    f"conflicts with the bounds of {self.problem.variables[index].name}"
                )

    def _add_path_constraints(
        self,
        limits: PhaseLimits,
        values: casadi.MX,
        nodes: int,
        grid: Grid,
        phase: int,
        positions: list[int],
    ) -> None:
        """The path constraints (at ``positions`` of ``problem.constraints``) at the
        collocation nodes, recorded by their keys."""
        if not limits.path_names:
            return
        lower, upper = (np.repeat(b[:, None], nodes, axis=1) for b in limits.path)
        if self._moves_knots(grid):
            controls = set(self.problem.controls(phase))
            edges = grid.mesh.boundaries
            for k, row, value in grid.mesh.path_pins:  # active beside a free junction
                first, last = grid.collocation_slices[k]
                lower[row, first:last] = upper[row, first:last] = value
                function = self.problem.constraints[positions[row]].function
                if any(isinstance(n, VariableRef) and n.index in controls for n in walk(function)):
                    continue
                # A state constraint on its arc: at the interval's start too, where that is a
                # collocation node of the interval before (Radau's), so that the free boundary
                # is where the state reaches its bound.
                if first > 0 and abs(grid.collocation_tau[first - 1] - edges[k]) < 1e-12:
                    lower[row, first - 1] = upper[row, first - 1] = value
        # Each row in units of its own bound, as the boundary rows (see _add_boundary...):
        # Bryson-Denham's x <= 1.2e-4 (its states in units 100 times larger) held to IPOPT's
        # absolute 1e-8 was violated by 8e-5 of itself, and certified 8.3e-5 low.
        scales = self._row_scales(limits)
        size = casadi.DM(np.repeat(scales[:, None], nodes, axis=1))
        label = Label(limits.path_names, grid.collocation_tau, phase, bool(np.any(scales != 1.0)))
        self._constrain(
            divide(values, size), lower / scales[:, None], upper / scales[:, None], label
        )
        self._keyed(positions, scales)

    def _row_scales(self, limits: PhaseLimits) -> np.ndarray:
        """What each path constraint's rows are divided by (:func:`bound_scales`)."""
        lower, upper = limits.path
        return bound_scales(lower, upper) if self.scaling else np.ones(len(lower))

    def _add_end_constraints(
        self,
        phase: int,
        grid: Grid,
        functions: PhaseFunctions,
        limits: PhaseLimits,
        X: casadi.MX,
        t0: casadi.MX,
        tf: casadi.MX,
        p: casadi.MX,
    ) -> None:
        """The path constraints that do not involve controls, at a phase end that is not a
        collocation node (the end of a Radau grid, both ends of a Gauss grid): there the
        state is a node of the solution. (A control at such an end is the extrapolation of
        its last polynomial, which no equation uses; bounding it would distort the interval.)"""
        if not functions.path or X.size1() == 0:
            return
        dependence = functions.function.sparsity_jac(1, 1)
        rows_using_u = set(dependence.row()) if dependence.nnz() else set()
        control_free = [row for row in range(len(functions.path)) if row not in rows_using_u]
        if not control_free:
            return
        names = tuple(limits.path_names[row] for row in control_free)
        scales = self._row_scales(limits)[control_free]
        lower, upper = (b[control_free] / scales for b in limits.path)
        u = casadi.MX.zeros(len(self.problem.controls(phase)), 1)  # not used by these rows
        for tau, column, time in ((0.0, 0, t0), (1.0, -1, tf)):
            if np.isclose(grid.collocation_tau, tau).any():
                continue
            values = functions.function(X[:, column], u, time, p)[1][control_free]
            label = Label(names, np.array([tau]), phase, bool(np.any(scales != 1.0)))
            self._constrain(divide(values, casadi.DM(scales)), lower, upper, label)

    def _add_control_joins(self, grid: Grid, U: casadi.MX, phase: int) -> None:
        """The mesh's ``"start"``/``"end"`` pins (see :func:`control_joins`)."""
        if self._moves_knots(grid):
            names = [self.problem.variables[i].name for i in self.problem.controls(phase)]
            for expression, label in control_joins(grid, U, names):
                self._constrain(expression, np.zeros(1), np.zeros(1), label)

    def _add_kink_pins(
        self,
        phase: int,
        grid: Grid,
        X: casadi.MX,
        t0: casadi.MX,
        duration: casadi.MX,
        p: casadi.MX,
        knots: casadi.MX | None,
    ) -> None:
        """Each kink argument of ``Mesh.kink_pins`` zero at its free boundary (the state's node
        there, the boundary's time), for a method that moves the boundaries."""
        mesh = grid.mesh
        if not mesh.kink_pins or knots is None or X.size1() == 0:
            return
        arguments = kink_arguments(self.problem, phase)
        function = compile_kinks(self.problem, phase, [a.expression for a in arguments])
        name = self.problem.phases[phase].name
        for b, position in mesh.kink_pins:
            if position >= len(arguments):
                continue
            time = plus(t0, times(duration, knots[mesh.free.index(b)]))
            value = function(X[:, grid.state_slices[b][0]], time, p)[position]
            label = Label(
                (f"{arguments[position].function} at its kink at the boundary {b} of {name}",)
            )
            self._constrain(value, np.zeros(1), np.zeros(1), label)

    def _add_guards(
        self,
        grid: Grid,
        X: casadi.MX,
        indices: list[int],
        scale: np.ndarray,
        phase: int,
        controls: bool = False,
    ) -> None:
        """The states' (or with ``controls`` the controls') bounds between the nodes of the
        guarded intervals (see :func:`guard_rows`), for a method that imposes them only at
        the nodes."""
        guarded = grid.mesh.control_guards if controls else grid.mesh.guards
        if not guarded or not self.method.moves_knots or not indices:
            return
        variables = [self.problem.variables[i] for i in indices]
        rows = guard_rows(grid, X, variables, scale, phase, controls)
        if rows is not None:
            self._constrain(*rows)


def bound_scales(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """What each boundary row is divided by: the size of its largest finite bound, or 1
    where its bounds are 0 (below :data:`TINY`) or infinite.

    >>> import numpy as np
    >>> from judo.interesso.transcription.phase_rows import bound_scales
    >>> bound_scales(np.array([-np.inf, 0.0, 2.0]), np.array([7e-5, 0.0, 2.0])).tolist()
    [7e-05, 1.0, 2.0]
    """
    sizes = np.where(np.isfinite(lower), np.abs(lower), 0.0)
    sizes = np.maximum(sizes, np.where(np.isfinite(upper), np.abs(upper), 0.0))
    # A bound below TINY is a zero: dividing by it (x <= 2.2e-311, a subnormal number drawn by
    # tests/properties) overflowed the row to infinity and IPOPT ended NUMERICAL_ERROR.
    return np.where(sizes > TINY, sizes, 1.0)


#: Bounds smaller than this are zeros for the rows' scales (1 / TINY stays finite).
TINY = 1e-100
