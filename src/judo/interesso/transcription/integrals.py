"""The boundary function's values with its integrals free: the user's objective and the
boundary Lagrangian's slopes in the integrals as functions of the NLP point and of the
integrals' values, made when first read (see :func:`integral_functions`)."""

from __future__ import annotations

import functools

import casadi

from judo.interesso.compilation.compile import BoundaryFunctions
from judo.interesso.transcription.mapping import Transcription

__all__ = ["integral_functions"]


def integral_functions(
    inverse: Transcription,
    boundary: BoundaryFunctions,
    arguments: list[casadi.MX],
    variables: list[casadi.MX],
    sign: float,
) -> None:
    """Give ``inverse`` what makes its functions of the NLP point and of free integral values
    (the boundary function's ``arguments`` less its integrals), each when first read: the
    objective (the assessment evaluates it with the integrals on a finer rule; an NLP that is
    never read back, the check's, never makes it) and the boundary Lagrangian's slopes in the
    integrals (the weights of the integrands in the Hamiltonian,
    judo.interesso.assessment.hamiltonian, with the boundary constraints' duals: two
    symbolic Jacobians, about a tenth of a small transcription, which only the Hamiltonian's
    check reads).

    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.transcribe import transcribe
    >>> from judo.interface.testing import MockOptimizer
    >>> dop = DynModel(MockOptimizer); t = dop.phase("t"); x = dop.variable("x", defined_on=t)
    >>> for equation in (initial(t) == 0, final(t) == 1, derivative(x) == 1):
    ...     _ = dop.constraint(equation)
    >>> dop.objective("min", integral(x))
    >>> problem = dop.problem
    >>> nlp, inverse = transcribe(problem, [Mesh.uniform(2, 3)])
    >>> inverse._objective is None  # not made yet
    True
    >>> parts = [nlp.z0[block.start : block.stop] for block in inverse.columns]
    >>> float(inverse.objective_of_integrals(*parts, 0.25))  # the integral given
    0.25
    """
    free = casadi.MX.sym("I", len(inverse.integrals))
    variables = list(variables)

    @functools.cache
    def values() -> tuple[casadi.MX, casadi.MX]:
        """The objective and the boundary constraints with the integrals free (made once)."""
        objective, constraints = boundary.function(*arguments, free)
        return objective, constraints

    inverse.make_objective_of_integrals(
        lambda: casadi.Function("objective_of_integrals", [*variables, free], [values()[0]])
    )
    inverse.make_integral_slopes(
        lambda: casadi.Function(
            "integral_slopes",
            [*variables, free],
            [casadi.jacobian(sign * values()[0], free), casadi.jacobian(values()[1], free)],
        )
    )
