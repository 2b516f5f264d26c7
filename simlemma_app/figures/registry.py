"""The figures by name: what :func:`simlemma_app.figures.write_figures`, ``simlemma figures
--only`` and ``simlemma figures --help`` read.

One entry per figure, in writing order. To add a figure, write a module next to this one with a
compute function (defaults for every parameter, returning a frozen record) and a plot function
(that record -> :class:`matplotlib.figure.Figure`, matplotlib imported inside), then add one
line here.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, NamedTuple

from .adversarial_gap import adversarial_gap_data, plot_adversarial_gap
from .cfn_variance import cfn_variance_data, plot_cfn_variance
from .exploration import exploration_data, plot_exploration
from .figure_4_2 import figure_4_2_data, plot_figure_4_2
from .finite_horizon import finite_horizon_data, plot_finite_horizon
from .knownness import knownness_data, plot_knownness
from .optimism import optimism_data, plot_optimism
from .options import options_data, plot_options
from .validate_cfn_counts import plot_validate_cfn_counts, validate_cfn_counts_data
from .validate_deep_sea import plot_validate_deep_sea, validate_deep_sea_data
from .validate_doie_coverage import plot_validate_doie_coverage, validate_doie_coverage_data
from .validate_fitted_q import plot_validate_fitted_q, validate_fitted_q_data
from .validate_vmi_vs_bbe import plot_validate_vmi_vs_bbe, validate_vmi_vs_bbe_data

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["FIGURES", "FigureEntry"]


class FigureEntry(NamedTuple):
    """One figure: ``plot(compute())`` builds it with its default parameters."""

    #: Computes the figure's data record; every parameter has a default.
    compute: Callable[..., Any]
    #: Takes that record, returns a :class:`matplotlib.figure.Figure`.
    plot: Callable[[Any], Figure]
    #: One line for ``simlemma figures --help``.
    description: str


#: Figure name (the file stem) -> :class:`FigureEntry`, in writing order.
FIGURES: dict[str, FigureEntry] = {
    "figure-4-2": FigureEntry(figure_4_2_data, plot_figure_4_2,
                              "Figure 4.2: classic and tight bounds over V_MAX (Theorem 1)"),
    "finite-horizon": FigureEntry(finite_horizon_data, plot_finite_horizon,
                                  "appendix B.2: classic and tight finite-horizon bounds"),
    "options": FigureEntry(options_data, plot_options,
                           "Sec. 4.1.6, B.3: classic and tight options bounds"),
    "adversarial-gap": FigureEntry(adversarial_gap_data, plot_adversarial_gap,
                                   "worst gap found by adversarial search, with the bounds"),
    "optimism": FigureEntry(optimism_data, plot_optimism,
                            "Sec. 6.2.2: MBIE-EB, VMI and MBIE fixed points vs V_MAX"),
    "exploration": FigureEntry(exploration_data, plot_exploration,
                               "learning curves and sample complexity of tabular agents"),
    "cfn-variance": FigureEntry(cfn_variance_data, plot_cfn_variance,
                                "appendix A.1: variance of CFN's inverse-count estimate"),
    "knownness": FigureEntry(knownness_data, plot_knownness,
                             "Sec. 5.1 (Figure 5.1): covering set and knownness"),
    # The validation experiments (simlemma validate): from stored records, else the quick
    # profile (trained and stored on first use; needs torch).
    "validate-cfn-counts": FigureEntry(validate_cfn_counts_data, plot_validate_cfn_counts,
                                       "Fig. 3.2-3.3 analog: CFN's bonus vs 1/sqrt(N), ablations"),
    "validate-vmi-vs-bbe": FigureEntry(validate_vmi_vs_bbe_data, plot_validate_vmi_vs_bbe,
                                       "Fig. 6.1 analog: VMI vs BBE over bonus scales"),
    "validate-doie-coverage": FigureEntry(validate_doie_coverage_data,
                                          plot_validate_doie_coverage,
                                          "Fig. 5.3, 5.5 analog: maze coverage, cover radius"),
    "validate-fitted-q": FigureEntry(validate_fitted_q_data, plot_validate_fitted_q,
                                     "fitted Q iteration vs the tabular backup of each rule"),
    "validate-deep-sea": FigureEntry(validate_deep_sea_data, plot_validate_deep_sea,
                                     "bsuite's DeepSea scaling plot: optimism vs dithering"),
}
