"""What one solve by one tool returns, whatever the tool."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class Run:
    """One solve: success, the solver's status, the objective in the reference's unit (nan when
    none), the final time, IPOPT iterations (-1 when unknown), and wall time from the first
    model statement to the solution (build + solve)."""

    success: bool
    status: str
    objective: float = math.nan
    tf: float = math.nan
    iterations: int = -1
    time: float = math.nan
    build_time: float = math.nan


# IPOPT's ApplicationReturnStatus (IpReturnCodes_inc.h), for the tools that hand back its number
# only (cyipopt, YAPSS): the names CasADi reports, so that every tool's status reads alike.
IPOPT_STATUS = {
    0: "Solve_Succeeded",
    1: "Solved_To_Acceptable_Level",
    2: "Infeasible_Problem_Detected",
    3: "Search_Direction_Becomes_Too_Small",
    4: "Diverging_Iterates",
    5: "User_Requested_Stop",
    6: "Feasible_Point_Found",
    -1: "Maximum_Iterations_Exceeded",
    -2: "Restoration_Failed",
    -3: "Error_In_Step_Computation",
    -4: "Maximum_CpuTime_Exceeded",
    -5: "Maximum_WallTime_Exceeded",
    -10: "Not_Enough_Degrees_Of_Freedom",
    -11: "Invalid_Problem_Definition",
    -12: "Invalid_Option",
    -13: "Invalid_Number_Detected",
    -100: "Unrecoverable_Exception",
    -101: "NonIpopt_Exception_Thrown",
    -102: "Insufficient_Memory",
    -199: "Internal_Error",
}


def ipopt_status(code: int) -> str:
    """The name of IPOPT's return status ``code``."""
    return IPOPT_STATUS.get(int(code), f"IPOPT status {code}")
