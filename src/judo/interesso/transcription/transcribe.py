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

from typing import NamedTuple

import casadi
import numpy as np

from judo.interesso.compilation.compile import (
    PhaseFunctions,
    collect_integrals,
    compile_boundary,
    compile_phase,
)
from judo.interesso.mesh import Mesh
from judo.interesso.methods.collocation import Collocation
from judo.interesso.methods.discretisation import (
    Discretisation,
    Imposed,
    PhaseDynamics,
    PhaseLimits,
)
from judo.interesso.points import Points, Radau
from judo.interesso.transcription._mx import minus, plus, times
from judo.interesso.transcription.ends import ends, state_end, values_at
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.integrals import integral_functions
from judo.interesso.transcription.linear import linear_jacobian
from judo.interesso.transcription.mapping import NLP, PhaseMap, Transcription
from judo.interesso.transcription.node_inputs import NodeCall, NodeInputs, phase_inputs
from judo.interesso.transcription.phase_rows import PhaseRows, bound_scales
from judo.interesso.transcription.rows import Label, constraint_label
from judo.interesso.transcription.starts import (
    node_guess,
)
from judo.interesso.transcription.switch_points import (
    knot_nodes,
    node_pins,
    scaled_columns,
    state_node_pins,
)
from judo.interface.problem import ObjectiveSense, Problem

__all__ = ["NLP", "PhaseMap", "Transcription", "transcribe"]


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
        terms = plus(terms, term)
    signed = times(sign, objective)
    nlp_objective = method.nlp_objective(signed, terms, builder._constrain, data)
    for penalty in builder.penalties:
        nlp_objective = plus(nlp_objective, penalty)
    nlp = builder.finish(nlp_objective)
    nlp.user_objective, nlp.sense_sign = signed, sign
    inverse = builder.transcription()
    inverse.integrals = integrals
    inverse.boundary_positions = list(boundary.constraints)
    integral_functions(inverse, boundary, [*boundary_args, statics], builder.variables, sign)
    return nlp, inverse


class _Builder(PhaseRows):
    """Accumulates NLP variables and constraints, phase by phase."""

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
        values = self._add_node_values(phase, grid, span)
        X, U, x_slice, u_slice, x_scale, u_scale = values[1:7]
        duration = minus(tf, t0)
        nodes = grid.collocation_count
        knots, (tau, ratio), knot_symbols = self._add_knots(phase, grid)
        T = plus(t0, times(duration, tau))
        p = self.static_symbols if self.static_symbols.numel() else casadi.MX(0, 1)
        inputs = phase_inputs(
            grid, (x_slice, x_scale, u_slice, u_scale), (self.static_slice, self.static_scale),
            ((t0_ref, t0_free, t0_scale), (tf_ref, tf_free, tf_scale)),
            None if ratio is None else knots,
        )  # fmt: skip
        calls = self.node_calls if inputs is not None else []  # node inputs affine in z only
        dynamics, path, integrands = _mapped(functions, grid, X, U, T, p, ratio, (inputs, calls))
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
            context = self._dynamics_context(
                phase, grid, functions, values, (t0, duration), p, dynamics, limits
            )
            imposed = self._impose(context, phase_map)
        self._add_path_constraints(limits, path, nodes, grid, phase, functions.path)
        self._add_control_joins(grid, U, phase)
        self._add_kink_pins(phase, grid, X, t0, duration, p, knot_symbols)
        self._add_guards(grid, X, states, x_scale, phase)
        self._add_guards(grid, U, controls, u_scale, phase, controls=True)
        self._add_end_constraints(phase, grid, functions, limits, X, t0, tf, p)
        if t0_free and tf_free:
            self._add_duration(phase, duration, floor)
        self.maps.append(phase_map)
        own = imposed.integrals if imposed is not None else None
        integral_values = _integral_values(grid, ratio, own, duration, integrands, functions)
        boundary = ends(grid, X, U, t0, tf) + values_at(grid, X, U, t0, tf, points, phase)
        return boundary, integral_values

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

    def _add_node_values(self, phase: int, grid: Grid, span: tuple[float, float]) -> _NodeValues:
        """A phase's state and control node values as NLP variables, scaled, with their
        bounds (and the pins of a switch point refinement)."""
        problem = self.problem
        states, controls = problem.states(phase), problem.controls(phase)
        state_times = span[0] + (span[1] - span[0]) * grid.state_tau
        control_times = span[0] + (span[1] - span[0]) * grid.collocation_tau
        x_scale = np.array([self._state_scale(i, state_times, span) for i in states])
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
        X = casadi.mtimes(_diagonal(x_scale), Zx) if states else Zx
        U = casadi.mtimes(_diagonal(u_scale), Zu) if controls else Zu
        return _NodeValues(Zx, X, U, x_slice, u_slice, x_scale, u_scale, state_names, control_names)

    def _dynamics_context(
        self,
        phase: int,
        grid: Grid,
        functions: PhaseFunctions,
        values: _NodeValues,
        times: tuple[casadi.MX, casadi.MX],
        statics: casadi.MX,
        dynamics: casadi.MX,
        limits: PhaseLimits,
    ) -> PhaseDynamics:
        """What the method is given to impose a phase's dynamics (``times``: its initial
        time and duration)."""
        t0, duration = times
        return PhaseDynamics(
            grid=grid,
            functions=functions,
            Zx=values.Zx,
            X=values.X,
            U=values.U,
            t0=t0,
            duration=duration,
            statics=statics,
            x_scale=values.x_scale,
            dynamics=dynamics,
            add_variable=self._free_variables,
            u_scale=values.u_scale,
            limits=limits,
            state_names=values.state_names,
            control_names=values.control_names,
            equations=self._equations(self.problem.states(phase)),
            phase=phase,
        )

    def _impose(self, context: PhaseDynamics, phase_map: PhaseMap) -> Imposed:
        """The method's rows of a phase's dynamics, its objective terms and penalty; the rows
        and the method's own variables recorded on the phase's map."""
        first, variables = self.rows, self.count
        imposed = self.method.impose(context, self._constrain, self.data)
        self.terms.append(imposed.objective)
        if imposed.penalty is not None:
            self.penalties.append(imposed.penalty)
        phase_map.defect_rows = (
            slice(first, self.rows) if imposed.dynamics_rows is None else imposed.dynamics_rows
        )
        phase_map.method_variables = slice(variables, self.count)
        return imposed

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
            plus(block, self.linear[k]) if k in self.linear else block
            for k, block in enumerate(self.constraints)
        ]
        linear, constant = None, None
        if self.linear:
            parts = [
                self.linear.get(k, casadi.MX(block.numel(), 1))
                for k, block in enumerate(self.constraints)
            ]
            linear = (casadi.vertcat(*parts), casadi.vertcat(*self.constraints))
            constant = self._linear_jacobian(linear[0])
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
            linear_jacobian=constant,
            node_calls=list(self.node_calls),
        )

    def _linear_jacobian(self, linear: casadi.MX) -> tuple[casadi.MX, casadi.DM] | None:
        """The linear rows ``linear`` with their constant Jacobian, when every linear part is
        a product of a variable block and a constant (:mod:`~judo.interesso.transcription.linear`);
        else None (CasADi differentiates them)."""
        factors = [self.linear_factors.get(k) for k in range(len(self.constraints))]
        if any(k in self.linear and factors[k] is None for k in range(len(factors))):
            return None
        counts = [block.numel() for block in self.constraints]
        jacobian = linear_jacobian(list(zip(counts, factors)), self.variables)
        return None if jacobian is None else (linear, jacobian)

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


class _NodeValues(NamedTuple):
    """A phase's node values: the NLP's (scaled) and the model's, their columns and scales."""

    Zx: casadi.MX
    X: casadi.MX
    U: casadi.MX
    x_slice: slice
    u_slice: slice
    x_scale: np.ndarray
    u_scale: np.ndarray
    state_names: tuple[str, ...]
    control_names: tuple[str, ...]


def _integral_values(
    grid: Grid,
    ratio: list[tuple[slice, casadi.MX]] | None,
    own: casadi.MX | None,
    duration: casadi.MX,
    integrands: casadi.MX,
    functions: PhaseFunctions,
) -> list[casadi.MX]:
    """A phase's integrals: the method's own (``own``), else the grid's quadrature of the
    integrands, its weights scaled with free boundaries' widths (``ratio``)."""
    if own is not None or not functions.integrals:
        return [own[k] for k in range(len(functions.integrals))] if own is not None else []
    weights: casadi.DM | casadi.MX = casadi.DM(grid.weights)
    if ratio is not None:
        weights = scaled_columns(casadi.MX(weights.T), ratio).T
    return [
        times(duration, casadi.mtimes(integrands[k, :], weights))
        for k in range(len(functions.integrals))
    ]


def _mapped(
    functions: PhaseFunctions,
    grid: Grid,
    X: casadi.MX,
    U: casadi.MX,
    T: casadi.MX,
    statics: casadi.MX,
    ratio: list[tuple[slice, casadi.MX]] | None,
    record: tuple[NodeInputs | None, list[NodeCall]],
) -> tuple[casadi.MX, casadi.MX, casadi.MX]:
    """The phase's function mapped over its collocation nodes: its dynamics, path
    constraints and integrands there; the call is appended to ``record``'s list, with where
    its inputs come from."""
    nodes = grid.collocation_count
    Xc = X[:, _columns(grid.collocation_index)] if X.size1() else casadi.MX(0, nodes)
    Uc = U if U.size1() else casadi.MX(0, nodes)
    # One stacked argument and one stacked result (PhaseFunctions.mapped): cheaper to
    # differentiate than the four arguments and three results.
    columns = [Xc, Uc, T, casadi.repmat(statics, 1, nodes)] if statics.numel() else [Xc, Uc, T]
    inputs = casadi.vertcat(*columns)
    stacked = functions.mapped(nodes)(inputs)
    record[1].append(NodeCall(inputs, stacked, functions.packed_function(), record[0]))
    sizes = [functions.function.numel_out(k) for k in range(3)]
    dynamics = stacked[: sizes[0], :]
    path = stacked[sizes[0] : sizes[0] + sizes[1], :]
    integrands = stacked[sizes[0] + sizes[1] :, :]
    if ratio is not None:
        # Each interval's width is its fixed one times its ratio (free boundaries): the
        # defects' B and the quadrature weights scale with it (see Grid.defects).
        dynamics = scaled_columns(dynamics, ratio)
    return dynamics, path, integrands


def _diagonal(values: np.ndarray) -> casadi.DM:
    """``casadi.diag(casadi.DM(values))``, its zeros structural too, without diag's dispatch."""
    return casadi.DM(casadi.Sparsity.diag(values.size), values.tolist())


def _columns(index: np.ndarray) -> slice | list[int]:
    """``index`` as a slice where it is a run of consecutive columns (Radau's and Lobatto's
    collocation nodes), which CasADi indexes at a fraction of a list's cost; else a list."""
    if index.size and np.array_equal(index, np.arange(index[0], index[0] + index.size)):
        return slice(int(index[0]), int(index[0]) + index.size)
    return [int(k) for k in index]
