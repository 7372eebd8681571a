"""The paper's figures, drawn from the toolbox's own numbers.

Every function follows the template of python-control's ``ctrlplot``: it takes
the *data* (laws, or the DataFrames the analysis functions return), an ``ax=``
keyword -- one :class:`matplotlib.axes.Axes`, or for a multi-panel figure a
sequence of Axes of the right length -- and returns the
:class:`matplotlib.figure.Figure` it drew on. Nothing is shown and no global
state is touched: without ``ax`` a new :class:`~matplotlib.figure.Figure` is
built directly (not through :mod:`matplotlib.pyplot`), so the functions work
under any backend, in a loop, in a web server or a CLI. Save the result with
``fig.savefig("name.png")``; in a notebook, a returned figure is displayed as
the cell's value.

This is the only part of the package that imports matplotlib; ``import
motion_laws`` does not import it.

Functions
---------
* :func:`plot_profiles` -- position, velocity, acceleration, jerk of the laws
  (paper Fig. 3, 5, 7, 9).
* :func:`plot_vibration_graph` -- residual and in-move vibration against
  ``tau = T_f / T_n`` (Fig. 4, 6, 8, 10, 11).
* :func:`plot_performance_indices` -- ``I_vib``, ``I_vibres`` and the move-time
  increase (Fig. 12, eq. 24).
* :func:`plot_move_time_increase` -- Table 1 as bars.
* :func:`plot_bench_response` -- tracking error and residual vibration of the
  bench move over time (Fig. 14).
* :func:`plot_move` -- a multi-axis move in the plane, with the load's path.
* :func:`plot_contour_error` -- the tool's distance from the line over time.
* :func:`plot_robustness` -- residual against a frequency (or damping) error,
  for shapers or tuned laws (beyond the paper).
* :func:`plot_recommendation` -- move time plus settling time of the candidate
  laws for one move (beyond the paper).
* :func:`plot_spectrum` -- the laws' excitation spectra, the mode and its band.
* :func:`plot_axis_bode` -- Bode diagram of the axis, the mode marked.
* :func:`plot_identification` -- an identification's fit and the modes it found.
"""


from .analysis import plot_axis_bode, plot_identification, plot_spectrum
from .multiaxis import plot_contour_error, plot_move
from .paper import (
    plot_bench_response,
    plot_move_time_increase,
    plot_performance_indices,
    plot_profiles,
    plot_vibration_graph,
)
from .ranking import plot_band_comparison, plot_recommendation, plot_robustness

__all__ = [
    "plot_axis_bode",
    "plot_band_comparison",
    "plot_bench_response",
    "plot_contour_error",
    "plot_identification",
    "plot_move",
    "plot_move_time_increase",
    "plot_performance_indices",
    "plot_profiles",
    "plot_recommendation",
    "plot_robustness",
    "plot_spectrum",
    "plot_vibration_graph",
]
