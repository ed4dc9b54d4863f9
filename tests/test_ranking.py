"""The ranking Table 2 states: ordering, ties, failed runs, and the text against the numbers."""

import json
import math
import re

import pytest
from conftest import within

from auvms_drake.studies.ranking import comparison_lines, rank, ranking_text, rankings, same_order


def test_rank_orders_ascending():
    assert rank({"a": 3.0, "b": 1.0, "c": 2.0}) == [["b"], ["c"], ["a"]]


def test_values_within_tolerance_share_a_place():
    values = {"a": 1.0, "b": 1.005, "c": 2.0}
    assert rank(values, rel_tol=0.01) == [["a", "b"], ["c"]]
    assert rank(values, rel_tol=0.001) == [["a"], ["b"], ["c"]]


def test_exact_tie_with_zero_tolerance():
    assert rank({"b": 0.5, "a": 0.5, "c": 0.7}, rel_tol=0.0) == [["a", "b"], ["c"]]


def test_ties_do_not_chain():
    # c is within 1 % of b but 1.8 % from the group's best, a: it starts the next place.
    assert rank({"a": 1.0, "b": 1.009, "c": 1.018}, rel_tol=0.01) == [["a", "b"], ["c"]]


def test_failed_run_ranks_last():
    assert rank({"a": math.nan, "b": 2.0, "c": 1.0}) == [["c"], ["b"], ["a"]]


def test_bad_tolerance_is_refused():
    with pytest.raises(ValueError):
        rank({"a": 1.0}, rel_tol=-0.1)


def test_text_and_comparison_of_orders():
    assert ranking_text([["l-pid"], ["nl-pid", "proposed"]]) == "l-pid < nl-pid = proposed"
    assert same_order([["a", "b"], ["c"]], [["b", "a"], ["c"]])
    assert not same_order([["a"], ["b"], ["c"]], [["a", "b"], ["c"]])


# The paper's Table 2 (PAPER.md section 6), written out here rather than taken from the code.
PAPER = {
    "l-pid": {"x": {"max_error": 0.0117, "rms": 0.0037, "l2": 0.0520}, "y": {"max_error": 0.0065, "rms": 0.0021, "l2": 0.0295}},
    "nl-pid": {"x": {"max_error": 0.0041, "rms": 0.0010, "l2": 0.0149}, "y": {"max_error": 0.0027, "rms": 5.9587e-4, "l2": 0.0084}},
    "proposed": {"x": {"max_error": 0.0038, "rms": 5.3609e-4, "l2": 0.0076}, "y": {"max_error": 0.0024, "rms": 3.6017e-4, "l2": 0.0051}},
}


def test_the_papers_table_ranks_proposed_first_everywhere():
    for key, groups in rankings(PAPER).items():
        assert groups == [["proposed"], ["nl-pid"], ["l-pid"]], key


def test_comparison_says_where_the_order_differs():
    ours = json.loads(json.dumps(PAPER))
    ours["l-pid"]["x"]["rms"] = 1e-4  # best on x RMS only
    ours["nl-pid"]["y"]["l2"] = ours["proposed"]["y"]["l2"] * 1.001  # a tie on y L2
    lines = comparison_lines(ours, PAPER)
    assert "x RMS: ours l-pid < proposed < nl-pid; the paper's proposed < nl-pid < l-pid (differs)" in lines
    assert "y L2: ours proposed = nl-pid < l-pid; the paper's proposed < nl-pid < l-pid (differs)" in lines
    assert "x ME: ours proposed < nl-pid < l-pid; the paper's proposed < nl-pid < l-pid (same)" in lines
    assert lines[-1].startswith("The paper's order holds on 4 of 6 (axis, metric) pairs; best here: proposed on 5, l-pid on 1, nl-pid on 1 of 6")


def test_table2_states_the_ranking_its_numbers_give(tmp_path):
    """A short table2 run: every ranking line in table2.md agrees with table2.json's numbers
    ('<' means more than 1 % worse than the place before, '=' within 1 %), and the
    console summary points to the analysis."""
    from auvms_drake.scenario import apply_overrides, load_scenario
    from auvms_drake.studies.table2 import table2

    scenario = apply_overrides(load_scenario("paper"), ["duration=1.0", "controller.implementation=fused"])
    out = tmp_path / "t2"
    with within(120):
        table2(scenario, out)
    data = json.loads((out / "table2.json").read_text())
    text = (out / "table2.md").read_text()
    assert "docs/results.md" in text
    names = {"ME": "max_error", "RMS": "rms", "L2": "l2"}
    found = 0
    for axis, metric, order in re.findall(r"^- (x|y) (ME|RMS|L2): ours ([a-z<=\- ]+?);", text, flags=re.M):
        found += 1
        values = data["ours"]
        places = [p.split(" = ") for p in order.split(" < ")]
        assert sorted(n for p in places for n in p) == sorted(values)
        for place in places:
            lead = values[place[0]][axis][names[metric]]
            for name in place:
                assert abs(values[name][axis][names[metric]] - lead) <= 0.01 * lead
        for a, b in zip(places, places[1:]):
            assert values[b[0]][axis][names[metric]] > 1.01 * values[a[0]][axis][names[metric]]
    assert found == 6
