"""Track recordings: read a recording car's file, model what its system measures, find and fit the isolated dips.

The face of the package; the modules, bottom to top:

* :mod:`railnb.recording.records` — the edge: :class:`Recording` (chainage [m] increasing,
  each rail's longitudinal level [m] downward positive, the gap-free segments, what was
  measured) from arrays or from an awkward export (:func:`read_csv`).
* :mod:`railnb.recording.measuring` — the model of the measuring system: the operator of a
  raw, band-passed (D1, D2) or chord recording on a signal and on a cosine dip, the fit of
  one dip in that domain (:func:`fit_dip`) and the search for every isolated dip
  (:func:`find_defects`).
* :mod:`railnb.recording.synthetic` — recordings made by railnb, with dips at known places (and,
  with ``drift``, a chainage that drifts from the line's).
* :mod:`railnb.recording.alignment` — two runs of one line aligned: the chainage offset, per
  window along the line, from the cross-correlation of their searched signals (:func:`align`).
* :mod:`railnb.recording.screening` — the decision: every dip of a recording judged at the line
  speed (:func:`railnb.assessment.assess`) and ranked (:func:`screen`, :func:`screen_files`).
* :mod:`railnb.recording.growth` — screenings of one line over time: each defect matched across
  them, its growth, the date it reaches its limit, the maintenance list (:func:`compare`,
  :func:`compare_files`).
"""

try:
    import pandas  # noqa: F401
except ImportError:  # pragma: no cover - the recordings' extra is missing
    raise ImportError("railnb.recording needs pandas (the recordings' extra): pip install 'railnb[recordings]'") from None

from .alignment import MIN_CORRELATION, MIN_OVERLAP, Alignment, align
from .growth import (DROP, GROWTH_UNITS, HORIZON, MATCH_AT_LEAST, MATCH_WITHIN, REPEATABILITY, SIGNIFICANT,
                     WAVELENGTH_RATIO, Comparison, compare, compare_files)
from .measuring import (CONSISTENT, DEFECT_UNITS, FLOOR, FOOTPRINT, GRID_RATIO, RESOLVED, DipView, Fit, dip_view,
                        find_defects, fit_dip, measure, measured_dip, searched_measurement, searched_signal,
                        wavelength_bounds)
from .records import LEVEL_UNITS, RAILS, STEP_TOLERANCE, Measurement, Recording, measurement, read_csv
from .screening import REPORT_FROM, SECTION_LENGTH, Screening, default_threshold, screen, screen_files
from .synthetic import CONTEXT, Dip, synthetic

__all__ = [
    "Recording",
    "read_csv",
    "Measurement",
    "measurement",
    "LEVEL_UNITS",
    "STEP_TOLERANCE",
    "RAILS",
    "measure",
    "measured_dip",
    "searched_signal",
    "searched_measurement",
    "wavelength_bounds",
    "Fit",
    "fit_dip",
    "dip_view",
    "DipView",
    "find_defects",
    "DEFECT_UNITS",
    "CONSISTENT",
    "FLOOR",
    "RESOLVED",
    "FOOTPRINT",
    "GRID_RATIO",
    "synthetic",
    "Dip",
    "CONTEXT",
    "Screening",
    "screen",
    "screen_files",
    "default_threshold",
    "REPORT_FROM",
    "SECTION_LENGTH",
    "align",
    "Alignment",
    "MIN_CORRELATION",
    "MIN_OVERLAP",
    "compare",
    "compare_files",
    "Comparison",
    "REPEATABILITY",
    "MATCH_AT_LEAST",
    "MATCH_WITHIN",
    "WAVELENGTH_RATIO",
    "DROP",
    "SIGNIFICANT",
    "HORIZON",
    "GROWTH_UNITS",
]
