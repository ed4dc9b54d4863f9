"""Table 1 and the fuzzy inference against the paper, not against the module's own tables.

The rule base is written out below entry by entry from the paper (Londhe et al. 2017,
Table 1, "A general rule base for PID-like fuzzy control"; /work/shared/spec/paper-text.txt
lines 177-209, where the PDF text runs down the columns: column e = NL reads
"Z NS NM NL NL NL NL" for e' = PL .. NL). The inference values are worked out by hand from
the sets the module documents (seven triangles on [-1, 1], peaks -1 + k/3, half-width 1/3;
min for AND, clipping, max aggregation, centre of area over [-1, 1]).
"""

import numpy as np
import pytest

from auvms_drake.control.fuzzy import RULES, infer, infer_scalar

NAMES = ["NL", "NM", "NS", "Z", "PS", "PM", "PL"]

# Paper, Table 1: rows e' (top to bottom PL .. NL), columns e (left to right NL .. PL).
PAPER_COLUMNS_E = ["NL", "NM", "NS", "Z", "PS", "PM", "PL"]
PAPER_TABLE_1 = {
    "PL": ["Z", "PS", "PM", "PL", "PL", "PL", "PL"],
    "PM": ["NS", "Z", "PS", "PM", "PL", "PL", "PL"],
    "PS": ["NM", "NS", "Z", "PS", "PM", "PL", "PL"],
    "Z": ["NL", "NM", "NS", "Z", "PS", "PM", "PL"],
    "NS": ["NL", "NL", "NM", "NS", "Z", "PS", "PM"],
    "NM": ["NL", "NL", "NL", "NM", "NS", "Z", "PS"],
    "NL": ["NL", "NL", "NL", "NL", "NM", "NS", "Z"],
}


def paper_rule(e_set: str, de_set: str) -> str:
    return PAPER_TABLE_1[de_set][PAPER_COLUMNS_E.index(e_set)]


def test_every_entry_of_table_1_is_the_papers():
    # fuzzy.RULES[i][j] is the output set index for e in set i and e' in set j (0 = NL).
    assert len(RULES) == 7 and all(len(row) == 7 for row in RULES)
    for de_set, row in PAPER_TABLE_1.items():
        for e_set, expected in zip(PAPER_COLUMNS_E, row):
            got = NAMES[RULES[NAMES.index(e_set)][NAMES.index(de_set)]]
            assert got == expected, f"Table 1, e = {e_set}, e' = {de_set}: module says {got}, paper {expected}"


# ---------------------------------------------------------------- an independent Mamdani engine
def _triangle(y, peak):
    # The outer sets are the same triangles; only their inner halves lie in [-1, 1].
    return np.clip(1.0 - 3.0 * np.abs(y - peak), 0.0, 1.0)


PEAK = {name: -1.0 + k / 3.0 for k, name in enumerate(NAMES)}


def _reference_inference(e, de, n=120_001):
    """Max-min Mamdani with the paper's table and dense trapezoid integration of the COA."""
    e, de = float(np.clip(e, -1, 1)), float(np.clip(de, -1, 1))
    y = np.linspace(-1.0, 1.0, n)
    aggregate = np.zeros_like(y)
    for e_set in NAMES:
        for de_set in NAMES:
            strength = min(float(_triangle(e, PEAK[e_set])), float(_triangle(de, PEAK[de_set])))
            if strength > 0:
                out = paper_rule(e_set, de_set)
                aggregate = np.maximum(aggregate, np.minimum(strength, _triangle(y, PEAK[out])))
    return np.trapezoid(y * aggregate, y) / np.trapezoid(aggregate, y)


def test_inference_equals_an_independent_engine_on_the_papers_table(rng):
    points = [(PEAK[a], PEAK[b]) for a in NAMES for b in NAMES]  # one rule each
    points += [tuple(p) for p in rng.uniform(-1.05, 1.05, (30, 2))]  # two to four rules
    for e, de in points:
        assert infer_scalar(e, de) == pytest.approx(_reference_inference(e, de), abs=2e-8), (e, de)


# ---------------------------------------------------------------- three pairs by hand
def _polygon_centroid(points):
    """Area and first moment of a piecewise-linear membership through `points` (y, mu):
    per segment, area (y1 - y0)(f0 + f1)/2 and moment (y1 - y0)(f0 (2 y0 + y1) + f1 (y0 + 2 y1))/6."""
    area = moment = 0.0
    for (y0, f0), (y1, f1) in zip(points, points[1:]):
        area += (y1 - y0) * (f0 + f1) / 2
        moment += (y1 - y0) * (f0 * (2 * y0 + y1) + f1 * (y0 + 2 * y1)) / 6
    return area, moment


def test_hand_worked_pair_one_rule_pair_into_two_sets():
    """E = 0.1, dE = 0.

    Memberships: E lies between Z (peak 0) and PS (1/3): mu_Z = 1 - 3(0.1) = 0.7,
    mu_PS = 3(0.1) = 0.3. dE = 0 is Z alone: mu_Z = 1.
    Rules firing (Table 1): (e Z, e' Z) -> Z at min(0.7, 1) = 0.7; (e PS, e' Z) -> PS at 0.3.
    Aggregate max(min(0.7, Z(y)), min(0.3, PS(y))), corner by corner:
      Z rises 1 + 3y from (-1/3, 0) to 0.7 at y = -0.1; flat 0.7 to y = 0.1;
      Z falls 1 - 3y to PS's 0.3 at y = 7/30; flat 0.3 while PS's 2 - 3y >= 0.3, to 17/30;
      PS falls to 0 at y = 2/3.
    Area = 49/600 + 7/50 + 1/15 + 1/10 + 3/200 = 121/300,
    moment = -49/3375 + 0 + 71/6750 + 1/25 + 9/1000 = 9/200, COA = (9/200)/(121/300) = 27/242.
    """
    corners = [(-1 / 3, 0.0), (-0.1, 0.7), (0.1, 0.7), (7 / 30, 0.3), (17 / 30, 0.3), (2 / 3, 0.0)]
    area, moment = _polygon_centroid(corners)
    assert area == pytest.approx(121 / 300, abs=1e-15) and moment == pytest.approx(9 / 200, abs=1e-15)
    assert infer(0.1, 0.0) == pytest.approx(27 / 242, abs=1e-12)  # 0.111570...
    assert infer(-0.1, 0.0) == pytest.approx(-27 / 242, abs=1e-12)  # the table is odd


def test_hand_worked_pair_four_rules_and_a_max():
    """E = -0.25, dE = 0.4.

    Memberships: E between NS (-1/3) and Z (0): mu_Z = 3(-0.25 + 1/3) = 0.25, mu_NS = 0.75.
    dE between PS (1/3) and PM (2/3): mu_PM = 3(0.4 - 1/3) = 0.2, mu_PS = 0.8.
    Rules firing (Table 1, column e, row e'):
      (NS, PS) -> Z  at min(0.75, 0.8) = 0.75
      (NS, PM) -> PS at min(0.75, 0.2) = 0.2
      (Z,  PS) -> PS at min(0.25, 0.8) = 0.25
      (Z,  PM) -> PM at min(0.25, 0.2) = 0.2
    Max aggregation: Z 0.75, PS max(0.2, 0.25) = 0.25, PM 0.2. Corners:
      Z rises from (-1/3, 0) to 0.75 at y = -1/12; flat to 1/12; falls 1 - 3y to 0.25 at
      y = 1/4; flat 0.25 (PS) until PS's 2 - 3y = 0.25 at 7/12; PS falls to PM's 0.2 at
      y = 3/5; flat 0.2 until PM's 3 - 3y = 0.2 at 14/15; PM falls to 0 at y = 1.
    Area = 3/32 + 1/8 + 1/12 + 1/12 + 3/800 + 1/15 + 1/150 = 37/80,
    moment = -1/64 + 0 + 11/864 + 5/144 + 479/216000 + 23/450 + 43/6750 = 659/7200,
    COA = 659/3330 = 0.197898...
    """
    corners = [(-1 / 3, 0.0), (-1 / 12, 0.75), (1 / 12, 0.75), (1 / 4, 0.25), (7 / 12, 0.25), (3 / 5, 0.2),
               (14 / 15, 0.2), (1.0, 0.0)]
    area, moment = _polygon_centroid(corners)
    assert area == pytest.approx(37 / 80, abs=1e-15) and moment == pytest.approx(659 / 7200, abs=1e-15)
    assert infer(-0.25, 0.4) == pytest.approx(659 / 3330, abs=1e-12)
    # Sum aggregation (PS at 0.2 + 0.25) or product AND would give another value.


def test_hand_worked_pair_at_the_truncated_outer_set():
    """E = 0.8, dE = 0.5: every firing rule saturates at PL, which [-1, 1] truncates.

    Memberships: E between PM (2/3) and PL (1): mu_PL = 3(0.8 - 2/3) = 0.4, mu_PM = 0.6.
    dE between PS and PM: mu_PS = mu_PM = 0.5.
    Rules (Table 1): (PM, PS) -> PL at 0.5, (PM, PM) -> PL at 0.5, (PL, PS) -> PL at 0.4,
    (PL, PM) -> PL at 0.4. Aggregate: PL clipped at 0.5, i.e. rising 3y - 2 from (2/3, 0)
    to 0.5 at y = 5/6, flat to the universe's end y = 1 (not beyond).
    Area = 1/24 + 1/12 = 1/8; moment = 7/216 + 11/144 = 47/432; COA = 47/54 = 0.87037...
    (Integrating PL's whole triangle, to 4/3, would give 1.0.)
    """
    area, moment = _polygon_centroid([(2 / 3, 0.0), (5 / 6, 0.5), (1.0, 0.5)])
    assert area == pytest.approx(1 / 8, abs=1e-15) and moment == pytest.approx(47 / 432, abs=1e-15)
    assert infer(0.8, 0.5) == pytest.approx(47 / 54, abs=1e-12)
    assert infer(-0.8, -0.5) == pytest.approx(-47 / 54, abs=1e-12)
