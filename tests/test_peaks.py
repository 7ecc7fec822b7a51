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
