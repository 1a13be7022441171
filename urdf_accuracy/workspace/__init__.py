"""Analysis over the workspace: error maps, contribution ranking, Monte Carlo check, report."""

from ._compare import Comparison, Layout, compare_layouts
from ._compare_html import comparison_html, comparison_text, write_comparison
from ._contributions import Contributions, contribution_ranking
from ._distributed import cluster_client
from ._errormap import ErrorMap, error_map
from ._montecarlo import (
    MonteCarloResult,
    distribution_label,
    metric_label,
    monte_carlo_check,
    wilson_interval,
)
from ._report import write_report
from ._report_facts import PartRole, part_roles
from ._screwplot import plot_error_screw
from ._tolerances import AllocationFile, read_allocation, worst_case_errors

__all__ = [
    "AllocationFile",
    "Comparison",
    "Contributions",
    "ErrorMap",
    "Layout",
    "MonteCarloResult",
    "PartRole",
    "cluster_client",
    "compare_layouts",
    "comparison_html",
    "comparison_text",
    "contribution_ranking",
    "distribution_label",
    "error_map",
    "metric_label",
    "monte_carlo_check",
    "part_roles",
    "plot_error_screw",
    "read_allocation",
    "wilson_interval",
    "worst_case_errors",
    "write_comparison",
    "write_report",
]
