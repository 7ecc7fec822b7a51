"""Loads on the wheel that are not dynamic: the semi-static load in a curve (Section 2).

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Section 2.
"""

from __future__ import annotations

from ._validation import as_output, check

__all__ = ["semi_static_load"]


def semi_static_load(Q, cant_deficiency, h_cg, gauge):
    r"""Semi-static wheel load increment in a curve with cant deficiency (Section 2).

    .. math:: Q_I = \frac{2\, I\, h_{CG}}{e^2}\, Q_{wheel}

    Parameters
    ----------
    Q : array_like
        Static wheel load. [N]
    cant_deficiency : array_like
        Cant deficiency I, the cant that would balance the curve minus the cant
        built in (commonly 0–0.15 m; 0 on straight track). [m]
    h_cg : array_like
        Height of the vehicle's centre of gravity above the rail. [m]
    gauge : array_like
        Distance e between the wheel–rail contact points (≈ 1.5 m for standard
        gauge). [m]

    Returns
    -------
    float or ndarray
        Q_I, added to the outer wheel and taken from the inner one. [N]

    Notes
    -----
    The paper writes α (and Q_α) for the cant deficiency, and α again for the defect's
    sagitta; railnb keeps α for the sagitta and writes I (as EN 13803 does) for the cant
    deficiency (``railnb/data/glossary.md``). The formula is the linear moment balance of the
    unbalanced lateral acceleration g·I/e at height h_CG; it holds while
    Q_I < Q (the inner wheel stays loaded).

    Examples
    --------
    100 mm cant deficiency, h_CG = 1.8 m, e = 1.5 m: 16 % of the wheel load.

    >>> round(semi_static_load(112.5e3, 0.1, 1.8, 1.5))
    18000
    """
    Q = check("Q", Q, "N", 0.0)
    cant_deficiency = check("cant_deficiency", cant_deficiency, "m", 0.0, 0.5)
    h_cg = check("h_cg", h_cg, "m", 0.0, low_open=True)
    gauge = check("gauge", gauge, "m", 0.0, low_open=True)
    return as_output(2.0 * cant_deficiency * h_cg / gauge**2 * Q)
