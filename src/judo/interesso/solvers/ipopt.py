"""IPOPT through CasADi: the default backend, its options and its table of statuses.

IPOPT takes judo's NLP tolerance as its ``tol``, starts a warm solve with a small barrier
(``mu_init``), near a solution on another mesh without MUMPS' matching
(:data:`MUMPS_WARM_PERMUTING_SCALING`), has an adaptive barrier update (``mu_strategy``) for
the rescue, and stops an iterate 1e10 times its scale as diverging when the variables are
scaled (``diverging_iterates_tol``), and orders MUMPS' pivots by QAMD (``mumps_pivot_order``
6, :data:`MUMPS_QAMD`), made for a matrix with a few dense rows such as a free time's. It is
given the Jacobian and Hessian split into the NLP's linear part and the rest
(:func:`~judo.interesso.solvers.functions.derivative_options`).

>>> from judo.interesso.solvers.ipopt import Ipopt
>>> Ipopt().options({"max_iter": 50}, 1e-8, warm=True, scaled=True)
{'mu_init': 1e-06, 'tol': 1e-08, 'diverging_iterates_tol': 10000000000.0, 'max_iter': 50}
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import casadi

from judo.interesso.refinement.ph import MANY_STATES
from judo.interesso.solvers.functions import derivative_options
from judo.interesso.solvers.nlpsol import CasadiNlpsol
from judo.interface.status import TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.transcription.mapping import NLP
    from judo.interface.problem import Problem

__all__ = [
    "DUAL_OPTIONS",
    "IPOPT_STATUS",
    "MANY_STATES_BARRIER",
    "MANY_STATES_OBJECTIVE_SCALING",
    "NEAR_OPTIONS",
    "NEW_GUARDS_BARRIER",
    "UNWATCHED_OPTIONS",
    "Ipopt",
    "states_options",
]

# IPOPT's return codes, as CasADi reports them, to MathOptInterface's statuses (as Ipopt.jl).
IPOPT_STATUS: dict[str, TerminationStatus] = {
    "Solve_Succeeded": TerminationStatus.LOCALLY_SOLVED,
    "Solved_To_Acceptable_Level": TerminationStatus.ALMOST_LOCALLY_SOLVED,
    "Feasible_Point_Found": TerminationStatus.LOCALLY_SOLVED,
    "Infeasible_Problem_Detected": TerminationStatus.LOCALLY_INFEASIBLE,
    "Search_Direction_Becomes_Too_Small": TerminationStatus.SLOW_PROGRESS,
    "Diverging_Iterates": TerminationStatus.NORM_LIMIT,
    "User_Requested_Stop": TerminationStatus.INTERRUPTED,
    "Maximum_Iterations_Exceeded": TerminationStatus.ITERATION_LIMIT,
    "Maximum_CpuTime_Exceeded": TerminationStatus.TIME_LIMIT,
    "Maximum_WallTime_Exceeded": TerminationStatus.TIME_LIMIT,
    "Restoration_Failed": TerminationStatus.NUMERICAL_ERROR,
    "Error_In_Step_Computation": TerminationStatus.NUMERICAL_ERROR,
    "Invalid_Number_Detected": TerminationStatus.NUMERICAL_ERROR,
    "Not_Enough_Degrees_Of_Freedom": TerminationStatus.INVALID_MODEL,
    "Invalid_Problem_Definition": TerminationStatus.INVALID_MODEL,
    "Invalid_Option": TerminationStatus.INVALID_OPTION,
    "Insufficient_Memory": TerminationStatus.MEMORY_LIMIT,
    "Unrecoverable_Exception": TerminationStatus.OTHER_ERROR,
    "NonIpopt_Exception_Thrown": TerminationStatus.OTHER_ERROR,
    "Internal_Error": TerminationStatus.OTHER_ERROR,
}

# The small initial barrier of a warm start: measured, the shuttle's second solve fell from 21
# to 10 iterations, the cart-pole's from 13 to 4.
WARM_MU_INIT = 1e-6
# A start that is a solution on a nearby mesh, with its multipliers carried
# (transcription/duals.py: the refinement's warm solves of the user's own problem, and the
# certificate's check): a barrier below the NLP's tolerance, the point kept on its active
# bounds. Measured on the library (python -m judo.problems --fast, NLP iterations): 1814
# before, 1673 with the check's, 1590 with the refinements' too (at f8e17a6: 1686 to 1590),
# 42 PASS each. Primal alone (no multipliers) it cost more on bang-bang problems (the check of
# moon_lander 13 to 28 iterations, of min_fuel_double_integrator 19 to 54), and on all warm
# solves rayleigh_mixed 67 to 104; with mu_init 1e-8 and the multipliers rayleigh_mixed FAILed
# (its accuracy not met in the refinements' budget, 159 iterations), with 1e-6 robertson_
# temperature took 93 iterations instead of 58 (72 with 1e-9).
NEAR_OPTIONS: dict[str, Any] = {"mu_init": 1e-9, "bound_push": 1e-8, "bound_frac": 1e-8}
# A start from given multipliers: IPOPT takes them, and pushes the primal and dual points,
# the bounds and slacks off their bounds as little as the start is near them.
DUAL_OPTIONS: dict[str, Any] = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-8,
    "warm_start_bound_frac": 1e-8,
    "warm_start_mult_bound_push": 1e-8,
    "warm_start_slack_bound_push": 1e-8,
    "warm_start_slack_bound_frac": 1e-8,
}
# IPOPT's barrier for a refinement's warm solve from the carried multipliers of a solve within
# FAR (100) tolerances (refinement/driver.py) whose meshes guard more intervals than that
# solve's (Mesh.guards, control_guards: a state's or a control's bounds held between the
# nodes where its polynomial swung past them). Those rows start violated, where the polynomial
# overshot, and without multipliers (they have no counterpart to carry: transcription/duals.py),
# while the nodes' bounds carry the weight that the guards take at the optimum; with
# NEAR_OPTIONS' fixed barrier of 1e-9 IPOPT stepped at alpha_pr 1e-3 to 0.3 (Bryson-Denham with
# l = 1/9, 20 to 25 intervals with 13 guarded: 23 iterations). The adaptive update with
# Mehrotra's probing chooses each barrier from the affine step's complementarity: 10. Measured
# (NLP iterations): python -m judo.problems --fast 1502 to 1490 (bryson_denham_ninth 40 to 28,
# no other row moves), 42 PASS; random_families.py 300 0 17448 to 17450 (one instance 2 more),
# 300 met, 0 false. From far starts too it took moon_lander at Lobatto(4) from PASS (142
# iterations) to OTHER_LIMIT (461: another point, which the chattering remedy then smoothed),
# though it saved 165 iterations on the random families and 2 on the library. Not kept either:
# the adaptive update's default oracle (hypersensitive_floor 48 to 55), a monotone barrier of
# 1e-6 or 1e-7 (moon_lander at Lobatto(4) 142 to 180 and 167); the probing oracle on every warm
# solve from carried multipliers (library 1556: rayleigh_mixed 75 to 146) or on the check too
# (1575); on warm solves without multipliers whose meshes are guarded, goddard_single_phase
# went from 369 iterations to OTHER_LIMIT after 4830.
NEW_GUARDS_BARRIER: dict[str, Any] = {"mu_strategy": "adaptive", "mu_oracle": "probing"}
# Scaled variables are of order one: an iterate 1e10 times its scale is diverging, which is
# how an unbounded objective shows (in a few dozen iterations, where IPOPT's default of 1e20
# took 3000 iterations to say only ITERATION_LIMIT).
SCALED_DIVERGING = 1e10
# MUMPS' pivot order: QAMD, the approximate minimum degree ordering that detects quasi-dense
# rows. A free final time multiplies every node's rates, so its row and column of the KKT
# matrix are dense; under MUMPS' own choice (7) its analysis of the shuttle's KKT matrix grew
# as the square of the mesh (6.2 s of CPU on 5000 x Radau(3), before the first iteration),
# under QAMD linearly (0.68 s), with the same iterates (benchmarks/big_start.py, issue 28).
MUMPS_QAMD = 6
# MUMPS' scaling of the KKT matrix on an NLP with a many-state phase (at least MANY_STATES
# states, the one constant of refinement/ph.py, PHRefinement's default ``many_states``): 8,
# its simultaneous row and column iterative scaling, instead of IPOPT's default 77 (MUMPS'
# automatic choice). On a graded mesh the stiff
# states' collocation rows differ by orders of magnitude between short and long intervals;
# under the default scaling MUMPS then reported a wrong inertia and IPOPT regularised the
# Hessian, one more factorisation each time, with a step almost nil. Measured on
# heat_bounded_boundary (30 states, 100 intervals of RadauIIA(4) graded into both ends, cold):
# 24 iterations, 9 of them regularised, 0.36 s each, against 12, none regularised, 0.09 s each
# (a uniform mesh of the same size: 11 and 0.08 s); the default solve at 10 states went from
# 65 to 50 iterations and half the time. Not on every NLP: on the hanging chain (one state)
# it took IPOPT from 359 to 1393 iterations.
MUMPS_ROW_COLUMN_SCALING = 8
# MUMPS' pivot tolerance on an NLP with a many-state phase: 1e-4, instead of IPOPT's default
# 1e-6. With a hundred stiff states (eigenvalues to -4e4) the threshold pivoting at 1e-6 took
# pivots small enough that MUMPS reported a wrong inertia on most iterations, and IPOPT
# regularised the Hessian (one more factorisation each time, a step almost nil) on a convex
# problem that needs none. Measured on heat_bounded_boundary, 100 states, cold, fixed meshes of
# RadauIIA(4) (benchmarks/heat_growth.py --one kkt): 50 equal intervals, 45 iterations, 34 of
# them regularised, against 11 and none; 100 intervals graded into both ends, 24 and 14 against
# 11 and none. At 10 and 30 states the default solve's iterations are the same or fewer (40 to
# 37; 30 and 30).
MUMPS_MANY_STATES_PIVTOL = 1e-4
# IPOPT's barrier on an NLP with a many-state phase: the adaptive update (Nocedal, Waechter and
# Waltz's), not the monotone one (Fiacco-McCormick). Each iteration there costs a factorisation
# whose fronts grow like the states times the degree, so that iterations are what to save; a
# refined mesh's warm start (the solution interpolated, its multipliers carried, a barrier of
# 1e-9) is then solved in one to five iterations where the monotone update took five to
# twenty. Measured on heat_bounded_boundary: 30 states 92 iterations to 30 (the same met
# tolerance, J 2.7e-8 from the independent value), 10 states 58 to 40; on six more many-state
# problems of a scratch set (first-order lags of 8 and 16 states, masses on cubic springs of
# 8 and 12 states in free time, coupled van der Pol oscillators of 8 and 12 states, bounded
# controls) 234 iterations against 309 monotone, all six met, where monotone left both oscillator
# rows at OTHER_LIMIT (2.1e-6 and 6.3e-6 not met). Not for every NLP: with it everywhere the
# library's --fast rows took 2873 iterations instead of 1504 (space_shuttle 81 to 336,
# hanging_chain 359 to 1372, energy_limited_min_time 11 to 145), all 42 PASS.
MANY_STATES_BARRIER: dict[str, Any] = {"mu_strategy": "adaptive"}
# IPOPT's objective scaling on an NLP with a many-state phase: 1000. A control's bound
# multiplier at a node is the node's quadrature weight times the interval's width times the
# Hamiltonian's slope, so that it is tiny on a fine mesh (about 1e-6 on heat_bounded_boundary's
# refined meshes), and IPOPT's complementarity test (z (u - bound) within its tol) leaves the
# control tol / z off a bound it should be on: measured at 100 states on a 545-interval mesh,
# 1e-5 to 1.6e-3 below 1.5 at tol 1e-10 (20 to 40 times less at 1e-12), most at each interval's
# last Radau node (the smallest weight), and the stiff boundary state (1 / h^2 = 1e4) turns
# that into dynamics residual, which refinement then chases, and the smeared departure hides
# the kink from the switch detection. Scaling the objective scales every multiplier, and the
# test on them, by the factor; the constraints' test is unchanged. Measured with the defaults
# (one run each, load 2 to 4): 30 states 30 iterations, 276 intervals, 9.3 to 9.7 s CPU, to
# 42, 114 intervals, 6.2 s (met in both); 10 states 37 iterations, 0.73 s, to 37, 0.69 s; 100
# states not met in either (2.2e-6 after 205 s CPU, 852 intervals; 7.8e-6 after 35 s, 254
# intervals, the refinements running out). 100 left 30 states at OTHER_LIMIT (3.2e-6), 1e4
# took 56 iterations there and its pinned solves hit the time limit at 100 states.
MANY_STATES_OBJECTIVE_SCALING = 1000.0
# MUMPS' permutation and scaling of the KKT matrix before its analysis (ICNTL(6)) in a solve
# that starts near a solution of the same NLP on another mesh (the certificate's check; a
# refinement from a solve within 100 tolerances, refinement/driver.py): 0, none, instead of
# IPOPT's default 7 (MUMPS' automatic choice, a maximum weighted matching). Near a solution
# with a small barrier the matrix's diagonal spans many orders (the barrier terms of active and
# inactive bounds); the matching then paired pivots so that MUMPS' workspace grew (its INFO(1)
# -9, reallocations) and each factorisation took seconds: on goddard_three_phase at Gauss(4) x
# 50 the check's warm solve on 300 intervals took 14 s for 6 IPOPT iterations, 0.19 s without
# the matching (``mumps_scaling`` 8 alone: 0.82 s), and the row went from OTHER_LIMIT after
# 704 s (every check out of its budget) to met in 12.5 s. Elsewhere the matching stays: without
# it the hanging chain's cold solve took 1131 iterations, not 359; alp_rider's refinements
# from meshes whose errors were 1.3 and 1.1 took 163 and 1051, not 82 and 609; and the
# alternating integrated residuals' residual step (its NLP is not the one solved at its
# start) on a free-time problem (tests/interesso/test_costates.py) converged to a final time
# 25 tolerances off, where it had ended short and the collocation step's exact solve stood;
# and so does a problem with a many-state phase, whose rows and columns MUMPS scales
# (states_options): heat_bounded_boundary at 30 states took 16.1 s of CPU without the
# matching, 8.75 s with it. The rule is refinement/context.py's Loop.near_options.
MUMPS_WARM_PERMUTING_SCALING = 0
# CasADi's options for an IPOPT solve whose iterations nobody watches (no live progress):
# its intermediate callback only at iteration 0 (``iter % step``), not at every iteration.
# CasADi's callback asks IPOPT for the current iterate unscaled (``get_curr_iterate``), and
# with fixed variables (made parameters, IPOPT's default) IPOPT recovers their bound
# multipliers from the objective's gradient, one more evaluation of it an iteration (the
# shuttle's first NLP: 138 gradient evaluations in 67 iterations, 71 with this; the
# cart-pole's 34 in 15, 19). The iterates, multipliers and statuses are the same to the bit;
# CasADi's per-iteration lists in the stats (``iterations``), which judo does not read, keep
# the first iteration only.
UNWATCHED_OPTIONS: dict[str, Any] = {"iteration_callback_step": 1_000_000_000}


class Ipopt(CasadiNlpsol):
    """IPOPT (CasADi's ``ipopt`` plugin), silent unless verbose; its statuses by
    :data:`IPOPT_STATUS` (an unknown code is LOCALLY_SOLVED if CasADi says it succeeded,
    else OTHER_ERROR).

    >>> from judo.interesso.solvers.ipopt import Ipopt
    >>> Ipopt().status({"return_status": "Maximum_Iterations_Exceeded"}).name
    'ITERATION_LIMIT'
    """

    name = "ipopt"
    takes_tolerance = True
    warm_barrier = True
    adaptive_barrier = True
    warm_duals = True
    tolerance_name = "IPOPT's tol"
    adaptive_name = "IPOPT's adaptive barrier (mu_strategy adaptive)"
    captures_output = False  # print_level 0 and sb silence it
    unwatched_options = UNWATCHED_OPTIONS

    def options(
        self,
        user: Mapping[str, Any],
        tolerance: float | None = None,
        *,
        warm: bool = False,
        adaptive: bool = False,
        scaled: bool = False,
        verbose: bool = False,
    ) -> dict[str, Any]:
        """IPOPT's options: ``print_level`` 5 if verbose, ``mu_init`` 1e-6 if warm,
        ``mu_strategy`` adaptive if asked, ``tol`` from the tolerance and, scaled,
        ``diverging_iterates_tol`` 1e10, each unless the user gives it (see the module's
        example)."""
        options: dict[str, Any] = {}
        if verbose:
            options.update(print_level=5, sb="no")
        if warm:
            options["mu_init"] = WARM_MU_INIT
        if adaptive:
            options["mu_strategy"] = "adaptive"
        if tolerance is not None:
            options["tol"] = tolerance
        if scaled:
            options["diverging_iterates_tol"] = SCALED_DIVERGING
        return {**options, **user}

    def near_options(
        self, user: Mapping[str, Any], tolerance: float | None = None
    ) -> dict[str, Any]:
        """:data:`NEAR_OPTIONS`, but those the ``user`` sets; for a solve to an IPOPT ``tol``
        (the user's, else ``tolerance``) below 1e-8, ``mu_init`` at a tenth of it (IPOPT's
        barrier ends at ``tol / 11``, so that a start at 1e-9 spent its last iterations
        lowering it: robertson_temperature's solves at a tightened tol of 1e-10, 71 to 62
        iterations).

        >>> from judo.interesso.solvers.ipopt import Ipopt
        >>> Ipopt().near_options({"mu_init": 1e-4})
        {'bound_push': 1e-08, 'bound_frac': 1e-08}
        >>> Ipopt().near_options({}, 1e-12)["mu_init"], Ipopt().near_options({})["mu_init"]
        (1e-13, 1e-09)
        """
        options = {key: value for key, value in NEAR_OPTIONS.items() if key not in user}
        tol = user.get("tol", tolerance)
        if "mu_init" in options and isinstance(tol, (int, float)) and tol > 0:
            options["mu_init"] = min(options["mu_init"], tol / 10)
        return options

    def near_linear_options(self, user: Mapping[str, Any]) -> dict[str, Any]:
        """MUMPS without its matching (:data:`MUMPS_WARM_PERMUTING_SCALING`), unless the ``user``
        sets it or another linear solver.

        >>> from judo.interesso.solvers.ipopt import Ipopt
        >>> Ipopt().near_linear_options({}), Ipopt().near_linear_options({"linear_solver": "ma27"})
        ({'mumps_permuting_scaling': 0}, {})
        """
        if user.get("linear_solver", "mumps") != "mumps" or "mumps_permuting_scaling" in user:
            return {}
        return {"mumps_permuting_scaling": MUMPS_WARM_PERMUTING_SCALING}

    def new_guards_options(self, user: Mapping[str, Any]) -> dict[str, Any]:
        """:data:`NEW_GUARDS_BARRIER`, unless the ``user`` sets IPOPT's barrier update.

        >>> from judo.interesso.solvers.ipopt import Ipopt
        >>> Ipopt().new_guards_options({}), Ipopt().new_guards_options({"mu_strategy": "monotone"})
        ({'mu_strategy': 'adaptive', 'mu_oracle': 'probing'}, {})
        """
        if "mu_strategy" in user or "mu_oracle" in user:
            return {}
        return dict(NEW_GUARDS_BARRIER)

    def dual_options(self, user: Mapping[str, Any]) -> dict[str, Any]:
        """:data:`DUAL_OPTIONS`, but those the ``user`` sets.

        >>> from judo.interesso.solvers.ipopt import Ipopt
        >>> Ipopt().dual_options({})["warm_start_init_point"]
        'yes'
        """
        return {key: value for key, value in DUAL_OPTIONS.items() if key not in user}

    def problem_options(self, user: Mapping[str, Any], problem: Problem) -> dict[str, Any]:
        """:func:`states_options` for the largest phase of ``problem``.

        >>> from judo.interesso.solvers.ipopt import Ipopt
        >>> from judo.interface import Problem
        >>> Ipopt().problem_options({}, Problem())
        {}
        """
        return states_options(user, problem.most_states())

    def tolerance_given(self, user: Mapping[str, Any]) -> bool:
        """Whether the user sets IPOPT's ``tol``."""
        return "tol" in user

    def casadi_options(self, user: Mapping[str, Any], expand: bool) -> dict[str, Any]:
        """The user's options go to IPOPT's own dictionary, over a silent print level and, with
        MUMPS, QAMD's pivot order (:data:`MUMPS_QAMD`).

        >>> from judo.interesso.solvers.ipopt import Ipopt
        >>> Ipopt().casadi_options({"max_iter": 9}, expand=False)["ipopt"]
        {'print_level': 0, 'sb': 'yes', 'mumps_pivot_order': 6, 'max_iter': 9}
        """
        ipopt: dict[str, Any] = {"print_level": 0, "sb": "yes"}
        if user.get("linear_solver", "mumps") == "mumps":
            ipopt["mumps_pivot_order"] = MUMPS_QAMD
        return {
            "expand": expand,
            "error_on_fail": False,
            "print_time": False,
            "ipopt": {**ipopt, **user},
        }

    def derivatives(self, nlp: NLP, expand: bool) -> dict[str, casadi.Function]:
        """The Jacobian and Hessian split into the NLP's linear part and the rest (not on the
        expanded graph, which CasADi differentiates itself)."""
        return {} if expand else derivative_options(nlp)

    def reason(self, text: str) -> str | None:
        """What IPOPT's refusal of an option means."""
        unknown = re.search(r"No such IPOPT option: (\w+)", text)
        if unknown:
            return (
                f"IPOPT has no option {unknown.group(1)!r}; see the options reference at "
                "https://coin-or.github.io/Ipopt/OPTIONS.html"
            )
        if "type mismatch" not in text and "Invalid options were detected by Ipopt" in text:
            return _rejected(text)
        return None

    def check(self, user: Mapping[str, Any]) -> None:
        """Create IPOPT with the user's options, if any (IPOPT itself is always there)."""
        if user:
            super().check(user)

    def status(self, stats: Any) -> TerminationStatus:
        """The status of IPOPT's return code (CasADi's ``stats()``)."""
        solved = stats.get("success")
        unknown = TerminationStatus.LOCALLY_SOLVED if solved else TerminationStatus.OTHER_ERROR
        return IPOPT_STATUS.get(str(stats.get("return_status", "unknown")), unknown)

    def __repr__(self) -> str:
        return "Ipopt()"


def states_options(user: Mapping[str, Any], states: int) -> dict[str, Any]:
    """IPOPT's options for an NLP whose largest phase has ``states`` states, from
    :data:`~judo.interesso.refinement.ph.MANY_STATES` states on: IPOPT's adaptive barrier
    (:data:`MANY_STATES_BARRIER`), its objective scaled by 1000
    (:data:`MANY_STATES_OBJECTIVE_SCALING`) and, when MUMPS is the linear solver, its row and column
    scaling (``mumps_scaling`` 8, :data:`MUMPS_ROW_COLUMN_SCALING`) and a larger pivot
    tolerance (``mumps_pivtol`` 1e-4, :data:`MUMPS_MANY_STATES_PIVTOL`); each unless the
    ``user`` sets it.

    >>> from judo.interesso.solvers.ipopt import states_options
    >>> states_options({}, 30)  # doctest: +NORMALIZE_WHITESPACE
    {'mu_strategy': 'adaptive', 'obj_scaling_factor': 1000.0,
     'mumps_scaling': 8, 'mumps_pivtol': 0.0001}
    >>> states_options({}, 4), states_options({"mumps_scaling": 77, "mu_strategy": "monotone"}, 30)
    ({}, {'obj_scaling_factor': 1000.0, 'mumps_pivtol': 0.0001})
    """
    if states < MANY_STATES:
        return {}
    options: dict[str, Any] = {
        **MANY_STATES_BARRIER,
        "obj_scaling_factor": MANY_STATES_OBJECTIVE_SCALING,
    }
    if user.get("linear_solver", "mumps") == "mumps":
        options["mumps_scaling"] = MUMPS_ROW_COLUMN_SCALING
        options["mumps_pivtol"] = MUMPS_MANY_STATES_PIVTOL
    return {key: value for key, value in options.items() if key not in user}


def _rejected(text: str) -> str:
    """IPOPT's refusal of an option's value, with the option and the range it printed."""
    found = re.search(r"### (\w+) \((.+?)\) +###.*?\n([^\n]*<=?[^\n]*)\n", text, re.S)
    if found is None:
        return "IPOPT rejected an option's value (out of range, or not one of its choices)"
    name, kind, bounds = found.group(1), found.group(2), found.group(3).strip()
    default = re.search(r"\(([^)]*)\)", bounds)
    limits = re.sub(r"\s*\([^)]*\)\s*", f" {name} ", bounds).strip()
    tail = f" (default {default.group(1)})" if default else ""
    return (
        f"IPOPT rejected the value of {name!r} ({kind.lower()}): it must be {limits}{tail}; "
        "see https://coin-or.github.io/Ipopt/OPTIONS.html"
    )
