"""From the law to the drive: servo-cycle laws, setpoint streams, drive and firmware parameters.

A law reaches a machine through a drive or a firmware that runs at a fixed cycle
``T_s`` (typically 62.5 µs to 4 ms) and takes either a stream of setpoints or a
few profile parameters. This module takes that last step and measures what the
discretisation does to the vibration (see ``docs/export.md``).

* :func:`quantize` -- a bang-bang law (acceleration, jerk, snap) whose every
  phase lasts a whole number of cycles, limits kept and distance exact; a tuned
  law whose cancelling pulse sits on the sample grid with re-solved heights.
* :func:`digitize_shaper` and :func:`shaper_digitization` -- input shapers with
  their impulses at sample instants, amplitudes re-solved.
* :func:`setpoints` -- the stream a drive receives (:class:`Setpoints`) and the
  law it actually runs from it (:func:`executed_law`); :func:`stream_residuals`
  tabulates the residual of every bench law at 1, 4 and 8 kHz.
* :func:`drive_parameters` -- a double S as ``(v_max, a_max, j_max)`` and as the
  jerk time ``T_j = A/J`` many drives take.
* :func:`klipper_config`, :func:`klipper_command`, :func:`rrf_command`,
  :func:`marlin_command` -- input-shaper settings in each firmware's syntax.
* :func:`write_stream` and :func:`read_stream` -- streams as CSV or ``.npy``
  files with a JSON sidecar of metadata, written atomically.
"""

from .drive import DriveParameters, drive_parameters
from .firmware import (
    KLIPPER_SHAPERS,
    MARLIN_SHAPERS,
    RRF_SHAPERS,
    klipper_command,
    klipper_config,
    marlin_command,
    rrf_command,
)
from .quantize import (
    DigitizedShaper,
    QuantizedLaw,
    design_mode,
    digitize_shaper,
    quantize,
    shaper_digitization,
)
from .stream import (
    Setpoints,
    executed_law,
    read_stream,
    setpoints,
    stream_residual,
    stream_residuals,
    write_stream,
)

__all__ = [
    "KLIPPER_SHAPERS",
    "MARLIN_SHAPERS",
    "RRF_SHAPERS",
    "DigitizedShaper",
    "DriveParameters",
    "QuantizedLaw",
    "Setpoints",
    "design_mode",
    "digitize_shaper",
    "drive_parameters",
    "executed_law",
    "klipper_command",
    "klipper_config",
    "marlin_command",
    "quantize",
    "read_stream",
    "rrf_command",
    "setpoints",
    "shaper_digitization",
    "stream_residual",
    "stream_residuals",
    "write_stream",
]
