"""The NLP solver plugins of CasADi that Interesso runs, and those it refuses: now
:mod:`judo.interesso.solvers.casadi_plugin`, re-exported here.

>>> from judo.interesso.solvers.plugins import REFUSED, plugin_status
>>> sorted(REFUSED)
['ampl', 'scpgen']
>>> plugin_status("sqpmethod", {"success": False, "unified_return_status": "SOLVER_RET_LIMITED"})
<TerminationStatus.ITERATION_LIMIT: ...>
"""

from judo.interesso.solvers.casadi_plugin import (
    REFUSED,
    UNIFIED_STATUS,
    plugin_options,
    plugin_status,
)
from judo.interesso.solvers.nlpsol import quiet

__all__ = ["REFUSED", "UNIFIED_STATUS", "plugin_options", "plugin_status", "quiet"]
