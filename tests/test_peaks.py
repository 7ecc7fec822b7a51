"""The maximum-finding machinery's grouping and memo (railnb._peaks); the maxima themselves
are tested through their users (test_defect, test_shock_spectrum)."""

import numpy as np
import pytest

from railnb import _modes, _peaks, shock_spectrum


def test_similar_n_groups_every_index_once_by_the_size_of_n():
    n = np.array([7.5, 0.1, 2.0, 9.9, 1.0, 3.2, 0.5, 4.0, 4.1, 16.0])
    groups = _peaks.similar_n(n)
    assert sorted(np.concatenate(groups).tolist()) == list(range(n.size))
    ceil = [np.ceil(n[g]) for g in groups]
    assert [c.tolist() for c in ceil] == [[1.0, 1.0, 1.0], [2.0], [4.0, 4.0], [5.0, 8.0], [10.0, 16.0]]
    for c in ceil:  # a group's grid is at most about twice as fine as each of its n needs
        assert c.max() <= 2 * c.min()
    assert _peaks.similar_n(np.array([])) == []


def test_the_spectra_are_the_same_with_the_grouped_grids():
    """Grouped grids bracket every extreme as the single grid did: the spectrum of notebook 06
    against a search with one grid per n (each as fine as that n needs)."""
    n = np.geomspace(0.1, 10.0, 40)
    spec = shock_spectrum.shock_spectrum(n, 0.05)
    one_by_one = [shock_spectrum.shock_spectrum(x, 0.05) for x in n]
    for name in spec._fields:
        np.testing.assert_allclose(getattr(spec, name), [getattr(s, name) for s in one_by_one],
                                   rtol=1e-12, atol=1e-14)


class _Counting:
    def __init__(self):
        self.calls = 0

    def __call__(self, mu, n, zeta):
        self.calls += 1
        return _modes.forced(mu, n, zeta)


def test_grid_memo_remembers_a_grid_by_its_content_not_its_identity():
    func = _Counting()
    memo = _peaks.GridMemo(func, size=2, least=100)
    mu = np.linspace(0.0, 1.0, 50)[None, :]
    n = np.geomspace(0.5, 5.0, 10)[:, None]
    zeta = np.full_like(n, 0.05)
    first = memo(mu, n, zeta)
    again = memo(mu.copy(), n.copy(), zeta.copy())
    assert func.calls == 1 and again is first
    for got, want in zip(first, _modes.forced(mu, n, zeta)):
        np.testing.assert_array_equal(got, want)
        assert not got.flags.writeable  # shared: nobody may change it
        with pytest.raises(ValueError):
            got[0, 0] = 1.0
    memo(mu, n, zeta + 0.01)  # another ζ: computed
    assert func.calls == 2
    memo(mu, n * 2, zeta)  # a third grid pushes out the least recently used (the first)
    memo(mu, n, zeta)
    assert func.calls == 4


def test_grid_memo_leaves_small_inputs_alone():
    func = _Counting()
    memo = _peaks.GridMemo(func, least=100)
    for _ in range(3):
        memo(np.array([0.3, 0.7]), np.array([2.5, 2.5]), np.array([0.1, 0.1]))
    assert func.calls == 3


def _parabola_kernel(mu, top, slopes=True):
    """−(μ − top)²: its maximum is at ``top``."""
    d = mu - top
    return (-d * d,) if not slopes else (-d * d, -2.0 * d, np.full_like(d, -2.0))


def test_candidates_start_newton_at_the_parabola_vertex_inside_the_bracket():
    top = np.array([0.1234, 0.5, 0.95, 0.0, 1.0])
    grid = np.linspace(0.0, 1.0, 17)[None, :]
    row, start, lo, hi, node, value = _peaks.candidates((top,), np.arange(top.size), grid, _parabola_kernel)
    assert row.tolist() == [0, 1, 2, 3, 4]  # one maximum each
    assert np.all((lo <= start) & (start <= hi)) and np.all((lo <= node) & (node <= hi))
    np.testing.assert_allclose(start[:3], top[:3], rtol=0, atol=1e-15)  # interior: the vertex itself
    np.testing.assert_array_equal(start[3:], node[3:])  # an end node starts from itself


def test_one_newton_for_all_pieces_equals_each_row_searched_alone():
    """search() polishes the candidates of every grid at once; the maxima (and where) must be
    those of every row searched on its own grid, for the damped contact force (both signs)."""
    n = np.concatenate([np.geomspace(0.1, 9.9, 60), np.geomspace(10.0, 60.0, 12)])
    zeta = np.full_like(n, 0.1)
    r = np.full_like(n, 0.7)
    margin = shock_spectrum._force_windows(zeta, n)
    for kernel in (shock_spectrum._force_kernel, shock_spectrum._minus_force_kernel):
        peak, where = _peaks.maximum(n, kernel, zeta, r, margin=margin)
        for i in range(n.size):
            alone, at = _peaks.maximum(n[i:i + 1], kernel, zeta[i:i + 1], r[i:i + 1], margin=margin[i:i + 1])
            assert peak[i] == pytest.approx(alone[0], rel=1e-14, abs=1e-15)
            assert where[i] == pytest.approx(at[0], abs=1e-12)
