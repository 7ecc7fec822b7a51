"""Track recordings: read a recording car's file, model what its system measures, find and fit the isolated dips.

The face of the package; the modules, bottom to top:

* :mod:`railnb.recording.records` — the edge: :class:`Recording` (chainage [m] increasing,
  each rail's longitudinal level [m] downward positive, the gap-free segments, what was
  measured) from arrays or from an awkward export (:func:`read_csv`).
"""

from .records import LEVEL_UNITS, RAILS, STEP_TOLERANCE, Measurement, Recording, measurement, read_csv

__all__ = ["Recording", "read_csv", "Measurement", "measurement", "LEVEL_UNITS", "STEP_TOLERANCE", "RAILS"]
