"""Figures of a solved model: trajectories, a path in 2-D or 3-D, and where the error lives.

matplotlib is imported only when a function here is called (``pip install judo-dynopt[plot]``).

>>> import pytest; _ = pytest.importorskip("matplotlib")
>>> from judo import DynModel, derivative, final, initial, plot
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t"); _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
>>> x = model.variable("x", defined_on=t, lower=0, start=lambda s: 1 + s)
>>> _ = model.constraint(derivative(x) == 1); model.optimize()
>>> figure = plot(model)
>>> [axis.get_ylabel() for axis in figure.axes], figure.axes[0].get_xlabel()
(['x'], 't')
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from judo.interface.errors import ModelError, UnsupportedError
from judo.interface.switches import VariableSource

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from judo.model.dynmodel import DynModel
    from judo.model.handles import Variable
    from judo.mpc.simulate import ClosedLoop

__all__ = ["failure_title", "plot", "plot_accuracy", "plot_path"]

Transform = Callable[[np.ndarray], np.ndarray]


def _pyplot():  # noqa: ANN202
    try:
        import matplotlib.pyplot as plt
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise UnsupportedError(
            "judo's plots need matplotlib: pip install 'judo-dynopt[plot]' (or matplotlib)"
        ) from error
    return plt


def _new_figure(**options: Any) -> Figure:
    """A pyplot figure that a notebook shows once.

    matplotlib's inline backend draws every figure made in a cell when the cell ends; a
    figure that is also the cell's value is drawn first by its rich repr, so it would show
    twice. The figures made here are of a subclass whose rich reprs, in the running IPython
    kernel, draw it as usual and then close it in pyplot, so that the backend does not draw
    it again; a figure that is not the cell's value (``figure = judo.plot(dop)``) is drawn by
    the backend, once. The figure stays usable (``savefig``, ``display(figure)``). Outside a
    notebook nothing changes.

    >>> import pytest; _ = pytest.importorskip("matplotlib")
    >>> from judo.plotting import _new_figure
    >>> figure = _new_figure(figsize=(2, 2))
    >>> type(figure).__name__, figure.get_size_inches().tolist()
    ('Figure', [2.0, 2.0])
    """
    plt = _pyplot()
    figure = plt.figure(FigureClass=_figure_class(), **options)
    _show_once_in_notebook(type(figure))
    return figure


def _figure_class() -> type:
    global _FIGURE_CLASS
    if _FIGURE_CLASS is None:
        from matplotlib.figure import Figure as MatplotlibFigure

        class Figure(MatplotlibFigure):
            """A matplotlib figure made by judo's plots (see ``_new_figure``)."""

        _FIGURE_CLASS = Figure
    return _FIGURE_CLASS


_FIGURE_CLASS: type | None = None


def _show_once_in_notebook(figure_class: type) -> None:
    """In an IPython kernel with the inline backend, make the figure's rich reprs close it
    in pyplot once drawn."""
    import sys

    ipython_module = sys.modules.get("IPython")
    if ipython_module is None:
        return
    shell = ipython_module.get_ipython()
    if shell is None or type(shell).__name__ != "ZMQInteractiveShell":
        return
    import matplotlib

    if "inline" not in matplotlib.get_backend():
        return
    from matplotlib.figure import Figure as MatplotlibFigure

    for mime, formatter in shell.display_formatter.formatters.items():
        if mime == "text/plain":
            continue
        try:
            original = formatter.lookup_by_type(MatplotlibFigure)
        except KeyError:  # no printer for figures in this format
            continue
        if getattr(original, "_judo_once", False):
            continue
        formatter.for_type(figure_class, _drawn_once(original))


def _drawn_once(printer: Callable[..., Any]) -> Callable[..., Any]:
    """The inline backend's printer, then the figure closed in pyplot (drawn no more)."""

    def draw(figure: Any, *args: Any, **kwargs: Any) -> Any:
        data = printer(figure, *args, **kwargs)
        _pyplot().close(figure)
        return data

    draw._judo_once = True  # type: ignore[attr-defined]
    return draw


def _per_variable(option: object, variables: Sequence[Variable], default: Any) -> list[Any]:
    """An option given per variable: None, a sequence in the variables' order, or a dict."""
    if option is None:
        return [default] * len(variables)
    if isinstance(option, dict):
        return [option.get(v, default) for v in variables]
    values = list(option)  # type: ignore[call-overload]
    if len(values) != len(variables):
        raise ModelError(
            f"plot: {len(values)} labels or transforms for {len(variables)} variables; give one "
            "per variable, or a dict keyed by variable"
        )
    return values


def plot(
    model: DynModel | ClosedLoop,
    variables: Sequence[Variable] | None = None,
    *,
    labels: Sequence[str] | dict | None = None,
    transforms: Sequence[Transform] | dict | None = None,
    columns: int = 1,
    samples: int = 400,
    bounds: bool = True,
    mesh: bool = True,
    switches: bool = True,
    figure: Figure | None = None,
) -> Figure:
    """Every state and control of a solved model (or the ``variables`` given) against time.

    One panel per variable: its trajectory, its finite bounds as dashed lines, and the
    boundaries of its mesh intervals as faint vertical lines, and the switches the solver
    found in a control (``solution.switches``, see :mod:`judo.interesso.switching.switches`) as
    dotted
    red vertical lines (``switches=False``: not). ``labels`` name the y axes (the
    variable names by default) and ``transforms`` map values before plotting (e.g.
    ``np.rad2deg``), each as a list in the variables' order or a dict keyed by variable. An
    array variable (``model.variable("q", 4, ...)``) is one panel per element. A closed-loop
    run (:class:`judo.mpc.ClosedLoop`) is drawn the same way: its states and held controls.

    >>> import pytest; _ = pytest.importorskip("matplotlib")
    >>> from judo import DynModel, derivative, plot
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> x, u = model.variable("x", defined_on=t), model.variable("u", defined_on=t, upper=2)
    >>> _ = model.constraint(derivative(x) == u); model.optimize()
    >>> figure = plot(model, [u], labels=["force (N)"], transforms=[lambda v: 2 * v])
    >>> figure.axes[0].get_ylabel(), len(figure.axes[0].get_lines())  # the line and its bound
    ('force (N)', 2)
    """
    _pyplot()  # matplotlib is there, or the error says how to install it
    closed_loop = getattr(model, "is_closed_loop", False)
    given = list(model.variables() if variables is None else variables)
    # An array variable is one panel per element.
    chosen = [e for v in given for e in (v.flat if isinstance(v, np.ndarray) else [v])]
    dynamic = [v for v in chosen if getattr(v, "is_dynamic", False)]
    if len(dynamic) != len(chosen) or not chosen:
        raise ModelError(
            "plot: give dynamic variables of the model (from model.variable(..., defined_on=t)); "
            f"got {chosen!r}"
        )
    names = _per_variable(labels, chosen, None)
    maps = _per_variable(transforms, chosen, None)
    rows = math.ceil(len(chosen) / columns)
    if figure is None:
        figure = _new_figure(figsize=(6 * columns, 2.2 * rows + 0.6))
    axes = figure.subplots(rows, columns, squeeze=False, sharex=True).ravel()
    for axis, variable, label, transform in zip(axes, chosen, names, maps):
        trajectory = model.dyn_value(variable)
        line = trajectory.plot(ax=axis, samples=samples, transform=transform, color="black", lw=1.2)
        data = model.problem.variables[variable.index]
        if bounds:
            for bound in (data.lower, data.upper):
                if math.isfinite(bound):
                    value = (
                        float(np.asarray(transform(np.array([bound])))[0]) if transform else bound
                    )
                    axis.axhline(value, ls="--", lw=0.8, color=line.get_color(), alpha=0.6)
        edges = getattr(trajectory, "edges", None)
        if mesh and edges is not None:
            for edge in edges:
                axis.axvline(edge, lw=0.5, color="0.6", alpha=0.35, zorder=0)
        if switches and not closed_loop:
            for switch in model.solution.switches:  # type: ignore[union-attr]
                source = switch.source
                if isinstance(source, VariableSource) and source.index == variable.index:
                    axis.axvline(switch.time, ls=":", lw=1.0, color="tab:red", zorder=1)
        axis.set_ylabel(label or variable.name)
    for index, (axis, variable) in enumerate(zip(axes, chosen)):
        if index + columns >= len(chosen):  # the lowest panel of its column
            axis.set_xlabel(model.problem.phases[variable.phase].name)  # type: ignore[index]
    for axis in axes[len(chosen) :]:
        axis.set_visible(False)
    _mark_failure(figure, model)
    figure.tight_layout()
    return figure


def failure_title(model: DynModel) -> str | None:
    """The title a figure of a solve that did not succeed carries (None after a success):
    its status, and that the curves are where the solver stopped.

    >>> from judo import DynModel
    >>> from judo.interface import TerminationStatus
    >>> from judo.interface.testing import MockOptimizer
    >>> from judo.plotting import failure_title
    >>> model = DynModel(MockOptimizer(TerminationStatus.ITERATION_LIMIT)); model.optimize()
    >>> failure_title(model)
    'solve ITERATION_LIMIT: not a solution, the point where the solver stopped'
    """
    status = model.solution.termination_status
    if status.is_success:
        return None
    return f"solve {status.name}: not a solution, the point where the solver stopped"


def _mark_failure(figure: Any, model: DynModel | ClosedLoop) -> None:
    # A closed loop says how many of its steps fell back; a model, whether its solve failed.
    closed_loop = getattr(model, "failure_title", None)
    title = closed_loop() if callable(closed_loop) else failure_title(model)  # type: ignore[arg-type]
    if title is not None:
        figure.suptitle(title, color="tab:red", fontsize="medium")


def plot_path(
    model: DynModel,
    x: Variable,
    y: Variable,
    z: Variable | None = None,
    *,
    labels: Sequence[str] | None = None,
    transforms: Sequence[Transform] | None = None,
    samples: int = 500,
    ax: Axes | None = None,
) -> Axes:
    """One variable against another (a path in the plane), or in 3-D with ``z``.

    >>> import pytest; _ = pytest.importorskip("matplotlib")
    >>> import numpy as np
    >>> from judo import DynModel, derivative, plot_path
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> a = model.variable("a", defined_on=t, start=lambda s: np.cos(s))
    >>> b = model.variable("b", defined_on=t, start=lambda s: np.sin(s)); model.optimize()
    >>> plot_path(model, a, b).get_xlabel()
    'a'
    """
    _pyplot()  # matplotlib is there, or the error says how to install it
    chosen = [v for v in (x, y, z) if v is not None]
    names = _per_variable(labels, chosen, None)
    maps = _per_variable(transforms, chosen, None)
    phases = {v.phase for v in chosen}
    if len(phases) != 1 or None in phases:
        raise ModelError("plot_path: give dynamic variables of one phase")
    phase = phases.pop()
    assert phase is not None
    solution = model.solution
    t0, tf = solution.phase_initial[phase], solution.phase_final[phase]
    times = np.linspace(t0, tf, samples)
    values = []
    for variable, transform in zip(chosen, maps):
        data = model.dyn_value(variable)(times)
        values.append(transform(data) if transform else data)
    if ax is None:
        figure = _new_figure(figsize=(7, 6))
        ax = figure.add_subplot(projection="3d") if z is not None else figure.add_subplot()
    ax.plot(*values, color="black", lw=1)
    setters = [ax.set_xlabel, ax.set_ylabel] + ([ax.set_zlabel] if z is not None else [])  # type: ignore[union-attr]
    for setter, variable, label in zip(setters, chosen, names):
        setter(label or variable.name)
    title = failure_title(model)
    if title is not None:
        ax.set_title(title, color="tab:red", fontsize="medium")
    return ax


def plot_accuracy(model: DynModel, figure: Figure | None = None) -> Figure:
    """Where the error lives: the assessed error of each interval against time (top), one line
    per state's dynamics and per integral or path constraint measured between the nodes, and
    the mesh of every refinement iteration, its interval boundaries and degrees (bottom).

    >>> import pytest; _ = pytest.importorskip("matplotlib")
    >>> from judo import DynModel, derivative, final, initial, plot_accuracy
    >>> from judo.interesso import Optimizer
    >>> model = DynModel(Optimizer(intervals=4)); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t); _ = model.constraint(derivative(x) == -x)
    >>> _ = model.constraint(initial(x) == 1); model.optimize()
    >>> [axis.get_ylabel() for axis in plot_accuracy(model).axes]
    ['assessed error', 'refinement iteration']
    """
    _pyplot()  # matplotlib is there, or the error says how to install it
    summary = model.summary()
    if not summary.interval_errors:
        raise UnsupportedError(
            "plot_accuracy: the solver reported no per-interval errors (solve with "
            "interesso.Optimizer)"
        )
    if figure is None:
        figure = _new_figure(figsize=(7, 5.5))
    top, bottom = figure.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for phase, (edges, states, errors) in summary.interval_errors.items():
        edges = np.asarray(edges)
        for column, state in enumerate(states):
            values = np.maximum(np.asarray(errors)[:, column], 1e-17)
            top.stairs(
                values,
                edges,
                label=state if len(summary.interval_errors) == 1 else f"{phase}: {state}",
            )
    tolerance = summary.accuracy.tolerance if summary.accuracy is not None else None
    if tolerance:
        top.axhline(tolerance, ls="--", color="black", lw=0.8, label="tolerance")
    top.set_yscale("log")
    top.set_ylabel("assessed error")
    top.legend(fontsize="small", ncol=2)
    iterations = [step.iteration for step in summary.refinement or []]
    for step in summary.refinement or []:
        for _phase, (edges, degrees) in step.meshes.items():
            edges = np.asarray(edges)
            bottom.plot(edges, np.full(edges.size, step.iteration), "|", color="black", ms=8)
            if len(degrees) <= 40:
                for k, degree in enumerate(degrees):
                    bottom.text(
                        (edges[k] + edges[k + 1]) / 2,
                        step.iteration + 0.3,
                        str(degree),
                        ha="center",
                        va="center",
                        fontsize=6,
                        clip_on=True,
                    )
    if iterations:
        # Fixed limits keep each iteration's degree labels (drawn below its boundaries)
        # inside the axes, however few iterations there are; the first is at the top.
        bottom.set_ylim(max(iterations) + 0.7, min(iterations) - 0.5)
        bottom.set_yticks(sorted(set(iterations)))
    bottom.set_ylabel("refinement iteration")
    bottom.set_xlabel("time")
    _mark_failure(figure, model)
    figure.tight_layout()
    return figure
