"""Direct transcription of a problem on Legendre (Radau, Lobatto or Gauss) nodes.

``transcribe(problem, meshes, scaling)`` returns the nonlinear program and the mapping that
turns its vectors back into trajectories (a reduction with an inverse, after cvxpy). All model
functions are compiled once and mapped over every node, so that building costs Python time
independent of the mesh size.

Each phase's decision variables are its state node values ``X`` (states x nodes), its control
node values ``U``, and its initial and final times when they are free; then come the static
variables. With scaling on, the NLP variables are these values divided by a scale per variable
(its guess's size, or a bound near it: ``judo.interesso.transcription.starts.magnitude``), and the
dynamics
defects of each state are divided by its scale.
"""

from __future__ import annotations

import casadi
import numpy as np

from judo.interesso.compilation.compile import (
    PhaseFunctions,
    collect_integrals,
    compile_boundary,
    compile_kinks,
    compile_phase,
)
from judo.interesso.mesh import Mesh
from judo.interesso.methods.collocation import Collocation
from judo.interesso.methods.discretisation import Discretisation, PhaseDynamics, PhaseLimits
from judo.interesso.points import Points, Radau
from judo.interesso.switching.kinks import kink_arguments
from judo.interesso.transcription.ends import ends, state_end, values_at
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.mapping import NLP, PhaseMap, Transcription, _Bounds
from judo.interesso.transcription.rows import ConstraintRows, Label, RowBlock
from judo.interesso.transcription.starts import (
    duration_floor,
    node_guess,
    phase_time_guess,
    time_scale,
    variable_scale,
)
from judo.interesso.transcription.switch_points import (
    control_joins,
    guard_rows,
    knot_nodes,
    moves_knots,
    node_pins,
    scaled_columns,
    state_node_pins,
)
from judo.interface.errors import InvalidModel
from judo.interface.expressions import VariableRef, walk
from judo.interface.guesses import linked_time_guesses
from judo.interface.problem import Constraint, ObjectiveSense, Problem

__all__ = ["NLP", "PhaseMap", "Transcription", "constraint_label", "transcribe"]


def transcribe(
    problem: Problem,
    meshes: list[Mesh],
    scaling: bool = True,
    method: Discretisation | None = None,
    data: object = None,
    family: type[Points] = Radau,
) -> tuple[NLP, Transcription]:
    """Transcribe ``problem`` on one mesh per phase into an NLP and its inverse mapping.

    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.transcribe import transcribe
    >>> from judo.interface import Problem
    >>> from judo.interface.sets import EqualTo; problem = Problem()
    >>> _ = problem.add_phase("t", EqualTo(0), EqualTo(2)); x = problem.add_variable("x", 0)
    >>> problem.add_dynamics(x, -x); nlp, inverse = transcribe(problem, [Mesh.uniform(2, 3)])
    >>> nlp.z.numel(), nlp.g.numel()  # 7 state nodes; 6 defects
    (7, 6)

    ``method`` imposes the dynamics (collocation by default); ``data`` is what the method's
    scheme handed this solve, passed to the method's ``impose`` and ``nlp_objective`` and read
    by nothing here; ``family`` is the point family (``Radau``, ``Lobatto`` or ``Gauss``).
    """
    method = Collocation() if method is None else method
    integrals = collect_integrals(problem)
    boundary = compile_boundary(problem, integrals)
    builder = _Builder(problem, scaling, method, data)
    statics = builder.add_statics()  # first, so that every phase function can use them
    boundary_args: list[casadi.MX] = []
    integral_values: dict[int, casadi.MX] = {}
    for phase, mesh in enumerate(meshes):
        functions = compile_phase(problem, phase, integrals)
        grid = Grid(mesh, family)
        ends, values = builder.add_phase(phase, grid, functions, boundary.points.get(phase, ()))
        boundary_args += ends
        integral_values.update({id(node): v for node, v in zip(functions.integrals, values)})
    integral_vector = casadi.vertcat(*[integral_values[id(node)] for node in integrals])
    objective, constraints = boundary.function(*boundary_args, statics, integral_vector)
    builder.add_boundary_constraints(boundary.constraints, constraints)
    sign = -1.0 if problem.objective.sense is ObjectiveSense.MAX else 1.0
    terms = casadi.MX(0.0)
    for term in builder.terms:
        terms = terms + term
    nlp_objective = method.nlp_objective(sign * objective, terms, builder._constrain, data)
    for penalty in builder.penalties:
        nlp_objective = nlp_objective + penalty
    nlp = builder.finish(nlp_objective)
    nlp.user_objective, nlp.sense_sign = sign * objective, sign
    inverse = builder.transcription()
    # The objective as a function of the NLP point and of its integrals' values, so that the
    # assessment can evaluate it with the integrals on a finer rule.
    free = casadi.MX.sym("I", len(integrals))
    with_integrals = boundary.function(*boundary_args, statics, free)[0]
    inverse.integrals = integrals
    inverse.objective_of_integrals = casadi.Function(
        "objective_of_integrals", [*builder.variables, free], [with_integrals]
    )
    # The boundary Lagrangian's slopes in the integrals: the weights of the integrands in the
    # Hamiltonian (judo.interesso.assessment.hamiltonian), with the boundary constraints' duals.
    constraints_of_integrals = boundary.function(*boundary_args, statics, free)[1]
    inverse.boundary_positions = list(boundary.constraints)
    inverse.integral_slopes = casadi.Function(
        "integral_slopes",
        [*builder.variables, free],
        [
            casadi.jacobian(sign * with_integrals, free),
            casadi.jacobian(constraints_of_integrals, free),
        ],
    )
    return nlp, inverse


class _Builder:
    """Accumulates NLP variables and constraints, phase by phase."""

    def __init__(
        self,
        problem: Problem,
        scaling: bool,
        method: Discretisation,
        data: object,
    ) -> None:
        self.problem = problem
        self.scaling = scaling
        self.method = method
        self.data = data  # the method's, opaque here
        self.terms: list[casadi.MX] = []
        self.penalties: list[casadi.MX] = []
        self.variables: list[casadi.MX] = []
        self.local: list[bool] = []  # whether each block of variables is local (see _new)
        self.count = 0
        self.bounds = _Bounds()
        self.constraints: list[casadi.MX] = []  # each block of rows less its linear part
        self.linear: dict[int, casadi.MX] = {}  # a block's linear part, by block
        self.constraint_bounds = _Bounds()
        self.rows = 0
        self.maps: list[PhaseMap] = []
        self.static_symbols = casadi.MX()
        self.row_blocks: list[RowBlock] = []
        self.phase_data = linked_time_guesses(problem)  # free times guessed through linkages
        self.columns: list[RowBlock] = []
        self.constraint_rows: dict[int, ConstraintRows] = {}  # by Constraint.key

    def _keyed(self, positions: list[int], scales: np.ndarray | None = None) -> None:
        """Record the last block of rows as the constraints at ``positions`` (of
        ``problem.constraints``), one row of the block each, by their keys; ``scales``: what
        each row's function is divided by."""
        block, constraints = self.row_blocks[-1], self.problem.constraints
        for row, position in enumerate(positions):
            scale = 1.0 if scales is None else float(scales[row])
            self.constraint_rows[constraints[position].key] = ConstraintRows(block, row, scale)

    def _new(
        self,
        name: str,
        shape: tuple[int, int],
        label: Label | None = None,
        local: bool = False,
    ) -> tuple[casadi.MX, slice]:
        """A block of NLP variables; ``local``: node (or interval) values, each coupled to its
        neighbours only, unlike the times, statics and mesh boundaries (see NLP.blocks)."""
        symbol = casadi.MX.sym(name, shape[0] * shape[1])
        self.variables.append(symbol)
        self.local.append(local)
        block = slice(self.count, self.count + symbol.numel())
        self.count += symbol.numel()
        label = Label((name,)) if label is None else label
        self.columns.append(RowBlock(block.start, block.stop, *label))
        return casadi.reshape(symbol, shape[0], shape[1]), block

    def _limits(self, states: list[int], controls: list[int], path: list[int]) -> PhaseLimits:
        """The bounds of a phase's states, controls and path constraints, as arrays."""
        variables, constraints = self.problem.variables, self.problem.constraints

        def pairs(bounds: list[tuple[float, float]]) -> tuple[np.ndarray, np.ndarray]:
            array = np.array(bounds, dtype=float).reshape(-1, 2)
            return array[:, 0], array[:, 1]

        return PhaseLimits(
            pairs([(variables[i].lower, variables[i].upper) for i in states]),
            pairs([(variables[i].lower, variables[i].upper) for i in controls]),
            pairs([constraints[i].set.bounds() for i in path]),
            tuple(constraint_label(constraints[i]) for i in path),
        )

    def _equations(self, states: list[int]) -> tuple[str, ...]:
        """Each state's dynamic equation as text, for messages."""
        variables, dynamics = self.problem.variables, self.problem.dynamics
        return tuple(
            f"the dynamic equation `derivative({variables[i].name}) == {dynamics[i].rhs}`"
            for i in states
        )

    def _free_variables(self, name: str, count: int) -> casadi.MX:
        """``count`` unbounded NLP variables that start at zero (a method's own variables)."""
        symbol, _ = self._new(name, (count, 1), local=True)
        self.bounds.add(np.full(count, -np.inf), np.full(count, np.inf), np.zeros(count))
        return symbol

    def _constrain(
        self,
        expression: casadi.MX,
        lower: np.ndarray,
        upper: np.ndarray,
        label: Label | None = None,
        linear: casadi.MX | None = None,
    ) -> slice:
        # The rows are expression + linear; a linear part's Jacobian is taken once, as a
        # constant (see NLP.linear).
        if linear is not None:
            self.linear[len(self.constraints)] = casadi.vec(linear)
        self.constraints.append(casadi.vec(expression))
        self.constraint_bounds.add(lower, upper)
        rows = slice(self.rows, self.rows + expression.numel())
        self.rows += expression.numel()
        label = Label(("a constraint of the transcription",)) if label is None else label
        self.row_blocks.append(RowBlock(rows.start, rows.stop, *label))
        return rows

    def _scale(self, index: int, times: np.ndarray | None, span: tuple[float, float]) -> float:
        return variable_scale(self.problem.variables[index], times, span) if self.scaling else 1.0

    def add_phase(
        self, phase: int, grid: Grid, functions: PhaseFunctions, points: tuple[float, ...] = ()
    ) -> tuple[list[casadi.MX], list[casadi.MX]]:
        """Add one phase's variables, defects and path constraints.

        Returns the phase's boundary values (the inputs of the boundary function: its ends,
        then its values at each of ``points``, fractions of its span that are mesh
        boundaries) and the values of its integrals.
        """
        problem = self.problem
        states, controls = problem.states(phase), problem.controls(phase)
        (t0, t0_ref, t0_free, t0_scale), (tf, tf_ref, tf_free, tf_scale), span, floor = (
            self._add_times(phase)
        )
        state_times = span[0] + (span[1] - span[0]) * grid.state_tau
        control_times = span[0] + (span[1] - span[0]) * grid.collocation_tau
        x_scale = np.array([self._scale(i, state_times, span) for i in states])
        u_scale = np.array([self._scale(i, control_times, span) for i in controls])
        state_names = tuple(problem.variables[i].name for i in states)
        control_names = tuple(problem.variables[i].name for i in controls)
        x_label = Label(state_names, grid.state_tau, phase, True)
        u_label = Label(control_names, grid.collocation_tau, phase, True)
        Zx, x_slice = self._new(f"X_{phase}", (len(states), grid.state_count), x_label, True)
        Zu, u_slice = self._new(
            f"U_{phase}", (len(controls), grid.collocation_count), u_label, True
        )
        self._add_node_bounds(
            phase,
            states,
            state_times,
            x_scale,
            span,
            boundary=True,
            pins=state_node_pins(grid) if self._moves_knots(grid) else None,
        )
        self._add_node_bounds(
            phase,
            controls,
            control_times,
            u_scale,
            span,
            boundary=False,
            pins=node_pins(grid) if self._moves_knots(grid) else None,
        )
        X = casadi.mtimes(casadi.diag(casadi.DM(x_scale)), Zx) if states else Zx
        U = casadi.mtimes(casadi.diag(casadi.DM(u_scale)), Zu) if controls else Zu
        duration = tf - t0
        nodes = grid.collocation_count
        knots, (tau, ratio), knot_symbols = self._add_knots(phase, grid)
        T = t0 + duration * tau
        p = self.static_symbols if self.static_symbols.numel() else casadi.MX(0, 1)
        Xc = X[:, list(grid.collocation_index)] if states else casadi.MX(0, nodes)
        Uc = U if controls else casadi.MX(0, nodes)
        mapped = functions.function.map(nodes, "serial")
        dynamics, path, integrands = mapped(Xc, Uc, T, casadi.repmat(p, 1, nodes))
        if ratio is not None:
            # Each interval's width is its fixed one times its ratio (free boundaries): the
            # defects' B and the quadrature weights scale with it (see Grid.defects).
            dynamics = scaled_columns(dynamics, ratio)
        phase_map = PhaseMap(
            grid,
            states,
            controls,
            x_slice,
            u_slice,
            x_scale,
            u_scale,
            t0_ref,
            tf_ref,
            t0_free,
            tf_free,
            (t0_scale, tf_scale),
            functions,
            knots=knots,
            floor=floor,
        )
        limits = self._limits(states, controls, functions.path)
        imposed = None  # a phase without states has no dynamics to impose
        if states:
            first, variables = self.rows, self.count
            context = PhaseDynamics(
                grid=grid,
                functions=functions,
                Zx=Zx,
                X=X,
                U=U,
                t0=t0,
                duration=duration,
                statics=p,
                x_scale=x_scale,
                dynamics=dynamics,
                add_variable=self._free_variables,
                u_scale=u_scale,
                limits=limits,
                state_names=state_names,
                control_names=control_names,
                equations=self._equations(states),
                phase=phase,
            )
            imposed = self.method.impose(context, self._constrain, self.data)
            self.terms.append(imposed.objective)
            if imposed.penalty is not None:
                self.penalties.append(imposed.penalty)
            phase_map.defect_rows = (
                slice(first, self.rows) if imposed.dynamics_rows is None else imposed.dynamics_rows
            )
            phase_map.method_variables = slice(variables, self.count)
        self._add_path_constraints(limits, path, nodes, grid, phase, functions.path)
        self._add_control_joins(grid, U, phase)
        self._add_kink_pins(phase, grid, X, t0, duration, p, knot_symbols)
        self._add_guards(grid, X, states, x_scale, phase)
        self._add_guards(grid, U, controls, u_scale, phase, controls=True)
        self._add_end_constraints(phase, grid, functions, limits, X, t0, tf, p)
        if t0_free and tf_free:
            self._add_duration(phase, duration, floor)
        self.maps.append(phase_map)
        weights: casadi.DM | casadi.MX = casadi.DM(grid.weights)
        if ratio is not None:
            weights = scaled_columns(casadi.MX(weights.T), ratio).T
        own = imposed.integrals if imposed is not None else None
        integral_values = [
            duration * casadi.mtimes(integrands[k, :], weights) if own is None else own[k]
            for k in range(len(functions.integrals))
        ]
        values = ends(grid, X, U, t0, tf) + values_at(grid, X, U, t0, tf, points, phase)
        return values, integral_values

    def _moves_knots(self, grid: Grid) -> bool:
        return moves_knots(self.method, grid)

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
            time = t0 + duration * knots[mesh.free.index(b)]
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

    def _add_knots(
        self, phase: int, grid: Grid
    ) -> tuple[
        slice,
        tuple[casadi.DM | casadi.MX, list[tuple[slice, casadi.MX]] | None],
        casadi.MX | None,
    ]:
        """The free boundaries of the phase's mesh as NLP variables (on normalised time, each
        within its :meth:`~judo.interesso.mesh.Mesh.free_window`), for a method that can move
        them. Returns their NLP columns, :func:`knot_nodes` (the collocation nodes' times
        and the moving intervals' width ratios; None without free boundaries) and their
        symbols (None without)."""
        mesh = grid.mesh
        if not mesh.free or not self._moves_knots(grid):
            return slice(0, 0), (casadi.DM(grid.collocation_tau).T, None), None
        name = self.problem.phases[phase].name
        label = Label(tuple(f"the boundary {b} of the mesh of {name}" for b in mesh.free))
        symbol, block = self._new(f"knots_{phase}", (len(mesh.free), 1), label)
        windows = np.array([mesh.free_window(b) for b in mesh.free])
        start = np.array([mesh.boundaries[b] for b in mesh.free])
        self.bounds.add(windows[:, 0], windows[:, 1], start)
        return block, knot_nodes(grid, symbol), symbol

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
            ends.append((symbol * scale, block.start, True, scale))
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
            variable = self.problem.variables[index]
            lower[row], upper[row] = variable.lower, variable.upper
            if boundary:
                self._boundary_bounds(index, lower[row], upper[row])
            start[row] = node_guess(variable, times, span, lower[row], upper[row])
        for row, columns, value in pins or []:
            lower[row, columns] = upper[row, columns] = start[row, columns] = value
        self.bounds.add(lower / scale[:, None], upper / scale[:, None], start / scale[:, None])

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
        self._constrain(values / size, lower / scales[:, None], upper / scales[:, None], label)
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
            self._constrain(values / casadi.DM(scales), lower, upper, label)

    def add_statics(self) -> casadi.MX:
        """Create the static variables first, so every phase function can use them."""
        indices = self.problem.statics()
        # A parameter is a static held at its value by its bounds (IPOPT makes a fixed
        # variable a parameter of its own), unscaled, so that a new value changes the bounds
        # only, not the NLP's expressions.
        self.static_scale = np.array(
            [
                1.0 if self.problem.variables[i].parameter else self._scale(i, None, (0.0, 1.0))
                for i in indices
            ]
        )
        names = tuple(self.problem.variables[i].name for i in indices)
        symbol, self.static_slice = self._new("p", (len(indices), 1), Label(names, scaled=True))
        lower = np.array([self.problem.variables[i].lower for i in indices])
        upper = np.array([self.problem.variables[i].upper for i in indices])
        start = np.array(
            [
                node_guess(self.problem.variables[i], None, (0.0, 1.0), lo, hi)[0]
                for i, lo, hi in zip(indices, lower, upper)
            ]
        )
        scale = self.static_scale if indices else np.ones(0)
        self.bounds.add(lower / scale, upper / scale, start / scale)
        self.static_symbols = symbol * casadi.DM(scale) if indices else casadi.MX(0, 1)
        return self.static_symbols

    def add_boundary_constraints(self, positions: list[int], values: casadi.MX) -> None:
        """Add the boundary constraints that did not become bounds of end nodes."""
        keep, lower, upper = [], [], []
        for row, position in enumerate(positions):
            constraint = self.problem.constraints[position]
            if state_end(constraint, self.problem) is not None:
                continue  # already a bound of the state's end node
            keep.append(row)
            low, high = constraint.set.bounds()
            lower.append(low)
            upper.append(high)
        if keep:
            names = tuple(
                constraint_label(self.problem.constraints[positions[row]]) for row in keep
            )
            # Each row in units of its own bound, so that the NLP solver's absolute
            # tolerance on a row is relative to the bound: a budget int u^2 <= 7e-5 held to
            # IPOPT's 1e-8 was violated by 1e-4 of itself, and certified.
            lows, highs = np.array(lower), np.array(upper)
            scales = bound_scales(lows, highs) if self.scaling else np.ones(len(keep))
            self._constrain(
                values[keep] / casadi.DM(scales),
                lows / scales,
                highs / scales,
                Label(names, scaled=bool(np.any(scales != 1.0))),
            )
            self._keyed([positions[row] for row in keep], scales)

    def finish(self, objective: casadi.MX) -> NLP:
        lbz, ubz, z0 = self.bounds.arrays()
        lbg, ubg = self.constraint_bounds.arrays()[:2]
        rows = [
            block + self.linear[k] if k in self.linear else block
            for k, block in enumerate(self.constraints)
        ]
        linear = None
        if self.linear:
            parts = [
                self.linear.get(k, casadi.MX(block.numel(), 1))
                for k, block in enumerate(self.constraints)
            ]
            linear = (casadi.vertcat(*parts), casadi.vertcat(*self.constraints))
        return NLP(
            casadi.vertcat(*self.variables),
            objective,
            casadi.vertcat(*rows),
            lbz,
            ubz,
            lbg,
            ubg,
            z0,
            linear=linear,
            blocks=list(zip(self.variables, self.local)),
        )

    def transcription(self) -> Transcription:
        return Transcription(
            self.maps,
            self.problem.statics(),
            self.static_slice,
            self.static_scale,
            self.problem.objective.sense,
            self.row_blocks,
            self.columns,
            self.constraint_rows,
        )


def bound_scales(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """What each boundary row is divided by: the size of its largest finite bound, or 1
    where its bounds are 0 or infinite.

    >>> import numpy as np
    >>> from judo.interesso.transcription.transcribe import bound_scales
    >>> bound_scales(np.array([-np.inf, 0.0, 2.0]), np.array([7e-5, 0.0, 2.0])).tolist()
    [7e-05, 1.0, 2.0]
    """
    sizes = np.where(np.isfinite(lower), np.abs(lower), 0.0)
    sizes = np.maximum(sizes, np.where(np.isfinite(upper), np.abs(upper), 0.0))
    return np.where(sizes > 0.0, sizes, 1.0)


def constraint_label(constraint: Constraint) -> str:
    """How a constraint is named in messages: ``constraint c3: `x <= 1.0``` (for messages
    only: its rows are found by its key, ``Transcription.constraint_rows``).

    >>> from judo.interesso.transcription.transcribe import constraint_label
    >>> from judo.interface import Constraint, ConstraintKind
    >>> from judo.interface.expressions import Constant
    >>> from judo.interface.sets import LessThan
    >>> constraint_label(Constraint(Constant(1.0), LessThan(2.0), ConstraintKind.PATH, 0, "c3"))
    'constraint c3: `1.0 <= 2`'
    """
    return f"constraint {constraint.name}: `{constraint.function} {constraint.set}`"
