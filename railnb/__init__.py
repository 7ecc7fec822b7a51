"""railnb: the dynamic load of a railway wheel on an isolated cosine track defect.

A small physics core for the paper "Railway Vehicle Modelling on an Isolated Track
Defect of a Cosine Form" (the paper itself is not part of this repository). SI units inside; every public function
is one equation of the paper.

Modules, in the paper's order:

* :mod:`railnb.track` — Section 2 and Eq. (8): Zimmermann beam, layers in series,
  static deflection, dynamic stiffness h_TRACK, participating mass m_TRACK, T_n.
* :mod:`railnb.loads` — the semi-static load in a curve.
* :mod:`railnb.motion` — Section 3, Eq. (4)–(6): the damped wheel under a cosine.
* :mod:`railnb.defect` — Sections 4–5 in normalised form: Eq. (10), Eq. (13), Table 1,
  and the whole damped passage.
* :mod:`railnb.dynamics` — the same in engineering quantities: T₁, n, z(t), z''(t), ΔQ.
* :mod:`railnb.presets` — the paper's case study, and rails, sleepers, pads, ballast,
  subgrade and vehicles to build a case of one's own, with the source of every value.
* :mod:`railnb.errata` — where the paper's text and numbers disagree, both sides computed.
* :mod:`railnb.units` — km/h, mm, t, t/m, kN/mm ↔ SI, and the paper's 1 t = 10 kN.

Beyond the paper:

* :mod:`railnb.shock_spectrum` — the shock response spectrum of the defect.
* :mod:`railnb.design` — the defect resonance speed, worst wavelength, total load (both forces), lift-off.
* :mod:`railnb.limits` — limits of the standards as one table (FRA 49 CFR 213.63/.331,
  EN 13848-5, EN 14363, Bane NOR), each with its source and status, and the dip in
  their quantities: chord mid-ordinates, D1/D2 mean-to-peak values, allowable sagittas.
* :mod:`railnb.assessment` — the allowable sagitta of a wheel-force limit and ``assess``,
  the verdict on one defect: every criterion, with the wheel and the model it was judged on.
* :mod:`railnb.report` — the calculation note of a verdict, one printable HTML page.
* :mod:`railnb.irregularity` — random rail surfaces and the statistics of both forces over a wavelength band.
* :mod:`railnb.methods` — Eisenmann's factor and Jenkins' P1/P2, for comparison.
* :mod:`railnb.winkler` — a load moving on an infinite rail on a viscoelastic Winkler
  foundation: the track critical speed, the deflection, the dynamic amplification.
* :mod:`railnb.interaction` — the wheel on a rail on discrete sleepers, Hertz contact:
  the peers' model, fast.
* :mod:`railnb.model_comparison` — the paper's contact force beside the beam model's,
  and the map of where the paper's model holds.
* :mod:`railnb.export` — results as CSV with units, figures as PNG/SVG.
* :mod:`railnb.recording` — track recordings: read a recording car's export, the measuring
  system's operator (raw, D1/D2, chord), every isolated dip found and fitted in that domain,
  synthetic recordings with dips at known places.

Submodules are imported on first use; the dashboards of the notebooks are in
:mod:`railnb.dashboards`, the notebooks' other helpers (folded answers, the glossary of
symbols, the paper's tables in HTML) in :mod:`railnb.teaching`.
"""

__all__ = [
    "assessment",
    "defect",
    "design",
    "dynamics",
    "errata",
    "export",
    "interaction",
    "irregularity",
    "limits",
    "loads",
    "methods",
    "model_comparison",
    "motion",
    "presets",
    "recording",
    "report",
    "shock_spectrum",
    "track",
    "units",
    "winkler",
]
__version__ = "0.1.0"


def __getattr__(name):
    """Import submodules on first use: ``import railnb`` stays light (scipy.signal and
    scipy.optimize load only with the modules that need them)."""
    if name in __all__:
        import importlib

        module = importlib.import_module(f"{__name__}.{name}")
        globals()[name] = module
        return module
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
