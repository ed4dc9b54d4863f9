"""Batch statistics: Student t against printed tables, and the interval's real coverage."""

import io

import numpy as np
import pytest

from auvms_drake.report.progress import Progress
from auvms_drake.studies.statistics import paired, summarize, t_cdf, t_quantile


@pytest.mark.parametrize(
    "df, expected",  # two-sided 95 % critical values, any statistics textbook's t table
    [(1, 12.706), (2, 4.303), (5, 2.571), (10, 2.228), (30, 2.042), (99, 1.984), (1e6, 1.960)],
)
def test_t_quantile_matches_the_table(df, expected):
    assert t_quantile(0.975, df) == pytest.approx(expected, abs=6e-4)


def test_t_cdf_closed_forms():
    assert t_cdf(0.0, 7) == pytest.approx(0.5, abs=1e-14)
    assert t_cdf(1.0, 1) == pytest.approx(0.75, abs=1e-12)  # Cauchy: 1/2 + atan(1)/pi
    assert t_cdf(1.0, 2) == pytest.approx(0.5 + 1 / (2 * np.sqrt(3)), abs=1e-12)  # 1/2 + t/(2 sqrt(2 + t^2))
    assert t_quantile(0.025, 10) == pytest.approx(-t_quantile(0.975, 10), abs=1e-12)


def test_confidence_interval_covers_the_mean_95_percent_of_the_time():
    rng = np.random.default_rng(5)
    trials, n = 4000, 6
    covered = 0
    for _ in range(trials):
        s = summarize(rng.normal(3.0, 2.0, n))
        covered += s["ci_low"] <= 3.0 <= s["ci_high"]
    # binomial standard error sqrt(.95 .05 / 4000) = 0.0034: 0.95 +/- 4 sigma
    assert abs(covered / trials - 0.95) < 0.014
    # 1.96 instead of t_{0.975, 5} = 2.57 would cover only ~89 %: the test sees the difference


def test_summary_and_paired_ignore_missing_runs():
    s = summarize([1.0, 2.0, np.nan, 3.0])
    assert s["n"] == 3 and s["mean"] == pytest.approx(2.0) and s["std"] == pytest.approx(1.0)
    half = t_quantile(0.975, 2) / np.sqrt(3)
    assert (s["ci_low"], s["ci_high"]) == pytest.approx((2.0 - half, 2.0 + half))
    p = paired([1.0, 5.0, np.nan, 2.0], [2.0, 4.0, 1.0, 3.0])
    assert p["n"] == 3 and p["mean"] == pytest.approx(-1 / 3) and p["fraction_a_lower"] == pytest.approx(2 / 3)
    assert summarize([np.nan]) == {"n": 0}


def test_progress_line_counts_failures_and_time_left():
    stream = io.StringIO()
    bar = Progress("sweep", total=4, already=1, failed=0, stream=stream)
    bar.update(ok=True)
    bar.update(ok=False)
    line = stream.getvalue().strip().splitlines()[-1]
    assert "3/4 runs, 1 failed" in line and "left" in line
