"""Fuzzy inference: exact centre of area and the surface's properties."""

import numpy as np
import pytest

from auvms_drake.control.fuzzy import PEAKS, RULES, infer, infer_scalar, memberships, small_signal_gain


def _brute_force(e, de, n=200_001):
    """Mamdani max-min with clipping, COA by dense numerical integration."""
    y = np.linspace(-1, 1, n)
    me, md = memberships(e), memberships(de)
    mu = np.zeros_like(y)
    for a in range(7):
        for b in range(7):
            s = min(me[a], md[b])
            if s > 0:
                tri = np.clip(1 - 3 * np.abs(y - PEAKS[RULES[a][b]]), 0, 1)
                mu = np.maximum(mu, np.minimum(s, tri))
    return np.trapezoid(y * mu, y) / np.trapezoid(mu, y)


def test_rule_base_is_table_1():
    names = ["NL", "NM", "NS", "Z", "PS", "PM", "PL"]
    # Table 1, row e' = PM (index 5): NS Z PS PM PL PL PL for e = NL .. PL
    assert [names[RULES[i][5]] for i in range(7)] == ["NS", "Z", "PS", "PM", "PL", "PL", "PL"]
    # row e' = NL: NL NL NL NL NM NS Z
    assert [names[RULES[i][0]] for i in range(7)] == ["NL", "NL", "NL", "NL", "NM", "NS", "Z"]


def test_memberships_cross_at_half_and_sum_to_one(rng):
    for x in rng.uniform(-1, 1, 200):
        m = memberships(x)
        assert sum(m) == pytest.approx(1.0)
        assert sum(1 for v in m if v > 0) <= 2
    mid = (PEAKS[2] + PEAKS[3]) / 2
    assert memberships(mid)[2] == pytest.approx(0.5) and memberships(mid)[3] == pytest.approx(0.5)
    assert memberships(-1.0)[0] == 1.0 and memberships(1.0)[6] == 1.0


def test_centre_of_area_is_exact(rng):
    for e, de in rng.uniform(-1.1, 1.1, (25, 2)):
        assert infer(e, de) == pytest.approx(_brute_force(e, de), abs=1e-9)


def test_exact_values_at_the_set_peaks():
    for i, pe in enumerate(PEAKS):
        for j, pd in enumerate(PEAKS):
            k = RULES[i][j]
            expected = {0: -8 / 9, 6: 8 / 9}.get(k, PEAKS[k])
            assert infer(pe, pd) == pytest.approx(expected, abs=1e-12)


def test_symmetries_zero_line_and_range(rng):
    pts = rng.uniform(-1.5, 1.5, (500, 2))
    for e, de in pts:
        u = infer_scalar(e, de)
        assert infer_scalar(-e, -de) == pytest.approx(-u, abs=1e-12)  # odd
        assert infer_scalar(de, e) == pytest.approx(u, abs=1e-12)  # E/dE symmetric
        assert -8 / 9 - 1e-12 <= u <= 8 / 9 + 1e-12
        assert infer_scalar(e, -e) == pytest.approx(0.0, abs=1e-12)
    assert infer(5.0, 5.0) == pytest.approx(8 / 9)  # inputs clip to the universe


def test_centre_of_area_is_not_monotone_near_saturation_and_that_is_exact():
    """Known Mamdani-COA behaviour, kept as a fact: where the truncated outer set NL enters
    the aggregate, raising E lowers the output a little (docs/control.md)."""
    values = infer(np.array([-0.55, -0.5, -0.45]), -0.7)
    assert values[2] < values[1]  # E went up, the output went down
    assert values[1] == pytest.approx(_brute_force(-0.5, -0.7), abs=1e-9)
    # In the interior (no outer set fires) the surface rises with E.
    inner = infer(np.linspace(-0.3, 0.3, 41), 0.1)
    assert np.all(np.diff(inner) > 0)


def test_arrays_broadcast_like_scalars():
    E = np.array([[0.1, -0.4], [0.9, 0.0]])
    out = infer(E, 0.2)
    assert out.shape == (2, 2)
    assert out[1, 0] == infer_scalar(0.9, 0.2)


def test_small_signal_gain_is_three_halves():
    """docs/control.md: the surface is E + dE at the peaks but 1.5x steeper at the origin."""
    assert small_signal_gain() == pytest.approx(1.5, abs=1e-5)
