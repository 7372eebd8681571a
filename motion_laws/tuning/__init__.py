"""Tuning: laws whose switching puts zeros on the mode poles, shaped laws, and the answer.

* :func:`step_decomposition` writes a bang-bang law as delayed steps of its top
  derivative, ``F(s) = sum A_i exp(-s T_i)`` (paper eqs. 19-21), and
  :meth:`StepDecomposition.transfer` evaluates ``F`` at the mode poles: the residual
  vanishes exactly where ``F(p) = 0``.
* :func:`shape` convolves a law with a :class:`~motion_laws.shapers.Shaper`
  (impulses and moving averages); the result is again an exact :class:`Law`.
* :func:`tuned_jerk_limited` and :func:`tuned_snap_limited` hold for every
  distance and for damped modes: a time-optimal law of one order lower is
  convolved with the moving average of width ``T_n`` (``J_m = A_m/T_n`` when
  ``A_m`` is reached, eq. 23), or for a damped mode with the two-step pulse of
  width ``T_d`` whose steps are in the ratio ``1 : K``, ``K = exp(-zeta pi /
  sqrt(1 - zeta^2))`` (:func:`~motion_laws.shapers.damped_box`). The paper's plain
  rule ``J_m = A_m/T_n`` cancels the residual only when ``A_m`` is reached and
  ``zeta = 0``; :func:`tuning_comparison` shows how much it leaves otherwise.
* :func:`recommend` ranks every plain, tuned and shaped law
  (:func:`candidate_laws`) by the time until the load stays within a tolerance,
  worst case over the frequency and damping a careful engineer allows for
  (by default +-10 % and half to twice the nominal damping).

The subpackage has one module per job: :mod:`~motion_laws.tuning.convolution`
(:func:`shape`), :mod:`~motion_laws.tuning.tuned` (eqs. 19-21 and the tuned laws),
``tuning._batch`` (every candidate over many distances at once, in
closed form: what :func:`recommend` ranks when given an array of distances) and
:mod:`~motion_laws.tuning.ranking` (the tables and :func:`recommend`).
"""

from .convolution import shape
from .ranking import (
    candidate_laws,
    law_robustness_map,
    recommend,
    robust_damping_range,
    tuning_comparison,
)
from .tuned import (
    StepDecomposition,
    law_from_steps,
    paper_limits,
    solve_amplitudes,
    solve_jerk_switching,
    step_decomposition,
    tuned_jerk_limited,
    tuned_multimode,
    tuned_snap_limited,
)

__all__ = [
    "StepDecomposition",
    "candidate_laws",
    "law_from_steps",
    "law_robustness_map",
    "paper_limits",
    "recommend",
    "robust_damping_range",
    "shape",
    "solve_amplitudes",
    "solve_jerk_switching",
    "step_decomposition",
    "tuned_jerk_limited",
    "tuned_multimode",
    "tuned_snap_limited",
    "tuning_comparison",
]
