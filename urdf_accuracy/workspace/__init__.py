"""Analysis over the workspace: error maps, contribution ranking, Monte Carlo check, report."""

from ._contributions import Contributions, contribution_ranking
from ._errormap import ErrorMap, error_map
from ._montecarlo import MonteCarloResult, monte_carlo_check
from ._report import write_report
from ._screwplot import plot_error_screw
from ._tolerances import AllocationFile, read_allocation, worst_case_errors

__all__ = [
    "AllocationFile",
    "Contributions",
    "ErrorMap",
    "MonteCarloResult",
    "contribution_ranking",
    "error_map",
    "monte_carlo_check",
    "plot_error_screw",
    "read_allocation",
    "worst_case_errors",
    "write_report",
]
