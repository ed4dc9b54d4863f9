"""Which controller did best: the ranking of Table 2's numbers, per axis and metric.

A ranking is a list of groups, best (smallest error) first; controllers in one group are
tied: within `rel_tol` of the group's best value (relative), so a difference that the
table's four significant digits cannot show is not called a win. Pure functions of
{controller: {axis: {metric: value}}}, the shape of `tracking_metrics` per controller and
of vehicles/paper_auvms.TABLE2.
"""

from __future__ import annotations

import math

METRICS = ("max_error", "rms", "l2")
METRIC_NAMES = {"max_error": "ME", "rms": "RMS", "l2": "L2"}
DEFAULT_REL_TOL = 0.01


def rank(values: dict, rel_tol: float = DEFAULT_REL_TOL) -> list[list[str]]:
    """[[best, ...], [next, ...], ...] from {name: value}: ascending, ties grouped.

    A value joins the current group when it is within rel_tol * |group's best| of that
    best value; otherwise it starts the next group. NaN (a failed run) ranks last, alone
    in a group per name. Names in a group keep ascending order of value, then of name.
    """
    if rel_tol < 0 or math.isnan(rel_tol):
        raise ValueError(f"rel_tol must be >= 0, got {rel_tol}")
    finite = sorted(((v, n) for n, v in values.items() if not math.isnan(v)))
    groups: list[list[str]] = []
    best = None
    for value, name in finite:
        if best is not None and value - best <= rel_tol * abs(best):
            groups[-1].append(name)
        else:
            groups.append([name])
            best = value
    groups += [[n] for n in sorted(n for n, v in values.items() if math.isnan(v))]
    return groups


def rankings(results: dict, rel_tol: float = DEFAULT_REL_TOL) -> dict[str, list[list[str]]]:
    """{'x_max_error': rank(...), ..., 'y_l2': ...} over the controllers in results, for
    the axes the results have (x, y planar; x, y, z for a 3-D task), in their order."""
    axes = list(next(iter(results.values()))) if results else []
    return {
        f"{axis}_{metric}": rank({name: float(r[axis][metric]) for name, r in results.items()}, rel_tol)
        for axis in axes for metric in METRICS
    }


def ranking_text(groups: list[list[str]]) -> str:
    """'l-pid < nl-pid = proposed'."""
    return " < ".join(" = ".join(group) for group in groups)


def same_order(a: list[list[str]], b: list[list[str]]) -> bool:
    """Whether two rankings of the same names are the same (ties included)."""
    return [sorted(g) for g in a] == [sorted(g) for g in b]


def best(groups: list[list[str]]) -> list[str]:
    """The controller(s) ranked first."""
    return list(groups[0]) if groups else []


def comparison_lines(ours: dict, paper: dict, rel_tol: float = DEFAULT_REL_TOL) -> list[str]:
    """One line per axis and metric, 'x RMS: ours A < B < C; the paper's: ... (same|differs)',
    then a line counting the agreements and naming who is best most often."""
    mine, theirs = rankings(ours, rel_tol), rankings(paper, rel_tol)
    lines, agree, wins = [], 0, {}
    for key in mine:
        axis, metric = key.split("_", 1)
        same = same_order(mine[key], theirs[key])
        agree += same
        for name in best(mine[key]):
            wins[name] = wins.get(name, 0) + 1
        lines.append(
            f"{axis} {METRIC_NAMES[metric]}: ours {ranking_text(mine[key])}; "
            f"the paper's {ranking_text(theirs[key])} ({'same' if same else 'differs'})"
        )
    most = sorted(wins.items(), key=lambda kv: (-kv[1], kv[0]))
    lines.append(
        f"The paper's order holds on {agree} of {len(mine)} (axis, metric) pairs; best here: "
        + ", ".join(f"{name} on {count}" for name, count in most)
        + f" of {len(mine)} (ties within {100 * rel_tol:g} % share a place)."
    )
    return lines


# Where the ranking is explained: the Gamma study (sweep gamma_wide, seeds, estimator rate).
ANALYSIS = "docs/results.md, section 6 (Table 2's ranking and the estimator gain Gamma)"
