"""`auvms montecarlo`: N randomized conditions, each run by every controller (paired).

The distributions are the scenario's `montecarlo` branch (scenario.MonteCarloConfig). Draw
i uses numpy's generator seeded [scenario.seed, 7, i] (7 names this stream), in a fixed
order: one model factor per uncertain parameter of the controller's task model
(scenario.uncertain_names), current speed, current direction, disturbance scale, run seed. So draw i depends on (seed, i) alone,
whatever the batch size, the number of workers or the controllers, and a longer batch
extends a shorter one (`auvms montecarlo --runs 200 --resume` on a 100-draw batch runs
draws 100-199 and keeps the first 100 records as they are).

Summary per controller and metric: mean, std, 95 % confidence interval of the mean
(Student t); per pair of controllers the paired difference over the same draws and the
share of draws each wins; plots of the distributions.
"""

from __future__ import annotations

import copy
import csv
import json
import math
import pathlib

import numpy as np

from auvms_drake.control.controller_names import CONTROLLERS
from auvms_drake.control.task_axes import ordered
from auvms_drake.errors import ScenarioError
from auvms_drake.report.outputs import write_atomically
from auvms_drake.report.plotting import moving_rms, save_figure
from auvms_drake.scenario import dump_scenario, uncertain_names, validate
from auvms_drake.scenario.tree import MonteCarloConfig, Scenario, Wrench
from auvms_drake.studies.batch import RunSpec, controllers_of, load_series, read_manifest, record_metric
from auvms_drake.studies.statistics import paired, summarize

STREAM = 7
# (label, metrics group, axis or None, metric): what the summary reports.
def metrics_for(axes=("x", "y")) -> tuple:
    """The summary's rows for a task with these axes (planar x, y; 3-D x, y, z; the pose
    task adds rx, ry, rz and the orientation error's norm ‖φ‖, in rad)."""
    rows = tuple((f"{a} {name}", "tracking", a, key) for a in axes for name, key in (("ME", "max_error"), ("RMS", "rms"), ("L2", "l2")))
    rows += (
        ("‖e‖ RMS", "norm", None, "rms"),
        ("‖e‖ max, t>=5s", "norm_after_5s", None, "max_error"),
        ("‖e‖ RMS, t>=5s", "norm_after_5s", None, "rms"),
    )
    if "rx" in axes:
        rows += (
            ("‖φ‖ RMS", "orientation_norm", None, "rms"),
            ("‖φ‖ max, t>=5s", "orientation_norm_after_5s", None, "max_error"),
            ("‖φ‖ RMS, t>=5s", "orientation_norm_after_5s", None, "rms"),
        )
    return rows


METRICS = metrics_for()


def _axes_of(records) -> tuple:
    """The task axes the records hold (those of the first finished run), in the task's
    order (x, y, z, rx, ry, rz: a record read back from JSON may hold them sorted)."""
    for r in records:
        tracking = (r.get("metrics") or {}).get("tracking")
        if tracking:
            return ordered(tracking)
    return ("x", "y")


def _sample(dist, rng) -> float:
    if hasattr(dist, "std"):  # Normal, truncated to [low, high] by redrawing
        for _ in range(10000):
            x = rng.normal(dist.mean, dist.std)
            if dist.low <= x <= dist.high:
                return float(x)
        raise ScenarioError(f"montecarlo: N({dist.mean}, {dist.std}) almost never falls in [{dist.low}, {dist.high}]")
    return float(rng.uniform(dist.low, dist.high)) if dist.high > dist.low else float(dist.low)


def draw(scenario: Scenario, index: int) -> dict:
    """The random conditions of draw `index` (a plain dict: it goes into the records)."""
    mc = scenario.montecarlo
    rng = np.random.default_rng([scenario.seed, STREAM, index])
    factors = {name: _sample(mc.uncertainty_factor, rng) for name in uncertain_names(scenario)}
    if "restoring" in factors and mc.tie_restoring_to_mass:  # drawn all the same: the stream stays put
        factors["restoring"] = factors["mass"]
    speed = _sample(mc.current_speed, rng)
    direction = _sample(mc.current_direction_deg, rng)
    scale = _sample(mc.disturbance_scale, rng)
    seed = int(rng.integers(0, 2**31 - 1)) if mc.randomize_seed else scenario.seed
    return {"draw": index, "uncertainty_factors": factors, "current_speed": speed, "current_direction_deg": direction,
            "disturbance_scale": scale, "seed": seed}


def apply_draw(scenario: Scenario, d: dict) -> Scenario:
    """The scenario with draw d's conditions; everything else as given."""
    s = copy.deepcopy(scenario)
    s.controller.uncertainty_factors = dict(d["uncertainty_factors"])
    angle = math.radians(d["current_direction_deg"])
    constant = hasattr(s.current, "velocity_W")  # ConstantCurrent; else Gauss-Markov
    # The horizontal current is drawn; its vertical component is kept as given.
    velocity = [d["current_speed"] * math.cos(angle), d["current_speed"] * math.sin(angle),
                (s.current.velocity_W if constant else s.current.mean_W)[2]]
    for entry in s.disturbances:  # every disturbance's constant part is scaled
        if isinstance(entry, Wrench):
            entry.wrench = [d["disturbance_scale"] * c for c in entry.wrench]
        else:
            entry.constant = [d["disturbance_scale"] * c for c in entry.constant]
    if constant:
        s.current.velocity_W = velocity
    else:  # Gauss-Markov: keep its dynamics, draw its mean
        s.current.mean_W = velocity
    s.seed = d["seed"]
    validate(s)
    return s


def montecarlo_specs(scenario: Scenario, controllers, runs: int | None = None) -> list[RunSpec]:
    """Draws 0 .. runs-1, each run by every controller. A run's scenario does not say how
    many draws its batch has (montecarlo.runs is left at its default in it), so a longer
    batch's first specs are a shorter one's, whichever way the size was given."""
    runs = scenario.montecarlo.runs if runs is None else runs
    if runs < 1:
        raise ScenarioError(f"--runs {runs}: must be >= 1")
    base = copy.deepcopy(scenario)
    base.montecarlo.runs = MonteCarloConfig().runs
    specs = []
    for i in range(runs):
        d = draw(base, i)
        text = dump_scenario(apply_draw(base, d))
        labels = {k: v for k, v in d.items() if k != "uncertainty_factors"}
        labels["uncertainty_factor_mean"] = float(np.mean(list(d["uncertainty_factors"].values())))
        for controller in controllers:
            specs.append(RunSpec(f"d{i:04d}-{controller}", controller, text, labels))
    return specs


def recorded_batch(out) -> tuple[int, list[str]] | None:
    """(draws, controllers) of the Monte Carlo batch in `out`, None if there is none: what
    `--resume` continues when --runs or --controllers is not given (so a resume does not
    grow the batch to the scenario's montecarlo.runs by accident)."""
    manifest = read_manifest(out)
    if manifest is None or manifest.get("kind") != "montecarlo" or not manifest["runs"]:
        return None
    draws = {r.get("labels", {}).get("draw") for r in manifest["runs"]}
    if not all(isinstance(d, int) for d in draws):
        return None
    names = {r.get("controller") for r in manifest["runs"]}
    return max(draws) + 1, [c for c in CONTROLLERS if c in names]


# ---------------------------------------------------------------- summary
def _by_draw(records, controller, group, axis, metric, draws) -> np.ndarray:
    values = {r["labels"]["draw"]: record_metric(r, group, metric, axis) for r in records
              if r["controller"] == controller and r["status"] == "ok"}
    return np.array([values.get(d, math.nan) for d in draws])


# A run counts as saturated when the allocator scaled the wrench down in more than this
# share of its samples: the conditions then exceed the thrusters' authority.
SATURATED_SHARE = 0.01


def summary(records) -> dict:
    controllers = controllers_of(records)
    draws = sorted({r["labels"]["draw"] for r in records})
    out = {"runs": len(records), "draws": len(draws), "controllers": {}, "paired": {}}
    rows = metrics_for(_axes_of(records))
    for c in controllers:
        mine = [r for r in records if r["controller"] == c]
        saturated = [r for r in mine if r["status"] == "ok" and r["metrics"]["saturated_fraction"] > SATURATED_SHARE]
        out["controllers"][c] = {
            "ok": sum(r["status"] == "ok" for r in mine),
            "failed": [{"run_id": r["run_id"], "status": r["status"], "error": r.get("error", "")} for r in mine if r["status"] != "ok"],
            "saturated": [{"run_id": r["run_id"], "saturated_fraction": r["metrics"]["saturated_fraction"], **r["labels"]} for r in saturated],
            "metrics": {label: summarize(_by_draw(records, c, g, a, m, draws)) for label, g, a, m in rows},
        }
    for i, a in enumerate(controllers):
        for b in controllers[i + 1:]:
            out["paired"][f"{a} - {b}"] = {
                label: paired(_by_draw(records, a, g, ax, m, draws), _by_draw(records, b, g, ax, m, draws))
                for label, g, ax, m in rows
            }
    return out


def _mean_ci(s: dict) -> str:
    if not s.get("n"):
        return "-"
    if "std" not in s:
        return f"{1000 * s['mean']:.3f}"
    return f"{1000 * s['mean']:.3f} ± {1000 * s['std']:.3f} [{1000 * s['ci_low']:.3f}, {1000 * s['ci_high']:.3f}]"


def _quartiles(s: dict) -> str:
    if not s.get("n"):
        return "-"
    return f"{1000 * s['median']:.3f} [{1000 * s['q25']:.3f}, {1000 * s['q75']:.3f}]"


def _table(stats_by_column: dict, cell) -> list[str]:
    columns = list(stats_by_column)
    lines = ["| metric | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns)]
    for label in next(iter(stats_by_column.values())):
        lines.append(f"| {label} | " + " | ".join(cell(stats_by_column[c][label]) for c in columns) + " |")
    return lines


SENSITIVITY_METRIC = ("‖e‖ RMS, t>=5s", "norm_after_5s", None, "rms")


def _ranks(x: np.ndarray) -> np.ndarray:
    return np.argsort(np.argsort(x)).astype(float)


def sensitivity(records, scenario: Scenario, top: int = 6) -> dict:
    """Per controller, the drawn variables most rank-correlated (Spearman) with the
    settled error: which random condition explains the spread. The hull keeps heading
    ~0, so the current is also split into its along-hull and cross-hull parts."""
    label, g, a, m = SENSITIVITY_METRIC
    draws = sorted({r["labels"]["draw"] for r in records})
    variables = {}
    for i in draws:
        d = draw(scenario, i)
        angle = math.radians(d["current_direction_deg"])
        row = {f"model factor {k}": v for k, v in d["uncertainty_factors"].items()}
        row.update({"current speed": d["current_speed"], "current along hull": d["current_speed"] * abs(math.cos(angle)),
                    "current across hull": d["current_speed"] * abs(math.sin(angle)), "disturbance scale": d["disturbance_scale"]})
        for k, v in row.items():
            variables.setdefault(k, []).append(v)
    out = {}
    for c in controllers_of(records):
        y = _by_draw(records, c, g, a, m, draws)
        keep = np.isfinite(y)
        if keep.sum() < 3:
            continue
        ry = _ranks(y[keep])
        rho = {k: float(np.corrcoef(_ranks(np.asarray(v)[keep]), ry)[0, 1]) for k, v in variables.items()}
        out[c] = dict(sorted(rho.items(), key=lambda kv: -abs(kv[1]))[:top])
    return out


def write_summary(records, out, scenario: Scenario | None = None) -> list[pathlib.Path]:
    """montecarlo.json, .md, .csv and the figures, each written atomically. With the
    batch's scenario, also which drawn conditions explain the spread."""
    out = pathlib.Path(out)
    records = sorted(records, key=lambda r: r["run_id"])
    stats = summary(records)
    if scenario is not None:
        stats["sensitivity"] = {"metric": SENSITIVITY_METRIC[0], "spearman_rho": sensitivity(records, scenario)}
    written = [write_atomically(out / "montecarlo.json", lambda f: json.dump(stats, f, indent=1))]
    per_controller = {c: s["metrics"] for c, s in stats["controllers"].items()}
    units = "mm (rx, ry, rz, ‖φ‖: mrad)" if "rx" in _axes_of(records) else "mm"
    lines = [
        f"# Monte Carlo: {stats['draws']} random conditions x {len(per_controller)} controllers",
        "",
        "Runs finished: " + ", ".join(f"{c} {s['ok']}" for c, s in stats["controllers"].items()) + ".",
        "",
        f"Task-space error in {units}, median [quartiles 25 %, 75 %] (‖e‖: the tool point's error norm):",
        "",
        *_table(per_controller, _quartiles),
        "",
        "Mean ± standard deviation [95 % confidence interval of the mean] (sensitive to the saturated draws below):",
        "",
        *_table(per_controller, _mean_ci),
    ]
    by_draw = {}
    for c, s in stats["controllers"].items():
        for r in s["saturated"]:
            by_draw.setdefault(r["draw"], (r, []))[1].append(f"{c} {100 * r['saturated_fraction']:.0f} %")
    if by_draw:
        lines += ["", f"Draws in which the thrust allocator scaled the wrench down in more than {100 * SATURATED_SHARE:g} % of the samples "
                  "(the conditions exceed the thrusters' authority):", ""]
        for draw_index, (r, shares) in sorted(by_draw.items()):
            lines.append(f"- draw {draw_index}: current {r['current_speed']:.3f} m/s towards {r['current_direction_deg']:.0f} deg, "
                         f"disturbance x {r['disturbance_scale']:.2f}; saturated: {', '.join(shares)} of the time")
    if stats["paired"]:
        lines += ["", f"Paired differences A - B over the same draws, {units} (negative: A has less error): median [quartiles], "
                  "and the share of draws in which A has less error:", ""]
        lines += _table(stats["paired"], lambda p: f"{_quartiles(p)}; A wins {100 * p.get('fraction_a_lower', math.nan):.0f} %")
        lines += ["", "The same as mean ± std [95 % confidence interval]:", ""]
        lines += _table(stats["paired"], _mean_ci)
    if stats.get("sensitivity"):
        lines += ["", f"What explains the spread: Spearman rank correlation of {SENSITIVITY_METRIC[0]} with each drawn "
                  "variable, the strongest first (for 100 draws |rho| > 0.2 is beyond chance at 95 %; among ~30 variables one or two pass that by chance):", ""]
        for c, rho in stats["sensitivity"]["spearman_rho"].items():
            lines.append(f"- {c}: " + ", ".join(f"{k} {v:+.2f}" for k, v in rho.items()))
    failed = [f for s in stats["controllers"].values() for f in s["failed"]]
    if failed:
        lines += ["", "Runs that did not finish:", ""] + [f"- {f['run_id']}: {f['status']}: {f['error']}" for f in failed]
    written.append(write_atomically(out / "montecarlo.md", lambda f: f.write("\n".join(lines) + "\n")))

    label_keys = ["draw", "seed", "current_speed", "current_direction_deg", "disturbance_scale", "uncertainty_factor_mean"]

    rows = metrics_for(_axes_of(records))

    def csv_text(f):
        w = csv.writer(f)
        w.writerow(["run_id", "controller", "status", *label_keys, *(label for label, *_ in rows), "error"])
        for r in records:
            w.writerow([r["run_id"], r["controller"], r["status"], *(r["labels"].get(k) for k in label_keys),
                        *(f"{record_metric(r, g, m, a):.6g}" for _, g, a, m in rows), r.get("error", "")])

    written.append(write_atomically(out / "montecarlo.csv", csv_text))
    written += figures(records, out)
    return written


def figures(records, out) -> list[pathlib.Path]:
    import matplotlib.pyplot as plt

    from auvms_drake.report.plotting import COLORS, log_bottom

    out = pathlib.Path(out)
    controllers = controllers_of(records)
    draws = sorted({r["labels"]["draw"] for r in records})
    shown = [m for m in METRICS if m[0] in ("x ME", "y ME", "x RMS", "y RMS", "‖e‖ RMS, t>=5s", "‖e‖ max, t>=5s")]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    jitter = np.random.default_rng(0).uniform(-0.12, 0.12, len(draws))  # display only
    for ax, (label, g, a, m) in zip(axes.flat, shown):
        data = [1000 * _by_draw(records, c, g, a, m, draws) for c in controllers]
        ax.boxplot([d[np.isfinite(d)] for d in data], showfliers=False)
        ax.set_xticks(range(1, len(controllers) + 1), controllers)
        for k, d in enumerate(data):
            ax.plot(k + 1 + jitter, d, ".", ms=3, alpha=0.5, color=COLORS.get(controllers[k]))
        if any(np.isfinite(d).any() for d in data):
            ax.set_yscale("log")  # a few saturated draws are a hundred times the rest
        else:
            ax.text(0.5, 0.5, "no finished run has this metric", transform=ax.transAxes, ha="center")
        ax.set_title(label)
        ax.set_ylabel("mm (log)")
        ax.grid(True, axis="y", which="both", alpha=0.3)
    fig.suptitle(f"Task-space error over {len(draws)} random conditions (boxes: quartiles; dots: runs)")
    fig.tight_layout()
    paths = [save_figure(fig, out / "fig_mc_distributions.png")]

    pairs = [(a, b) for i, a in enumerate(controllers) for b in controllers[i + 1:]]
    if pairs:
        fig, axes = plt.subplots(1, len(pairs), figsize=(4.5 * len(pairs), 3.6), squeeze=False)
        for ax, (a, b) in zip(axes[0], pairs):
            shown = {}
            for label, g, ax_, m in (("‖e‖ RMS, t>=5s", "norm_after_5s", None, "rms"), ("x ME", "tracking", "x", "max_error")):
                d = 1000 * (_by_draw(records, a, g, ax_, m, draws) - _by_draw(records, b, g, ax_, m, draws))
                shown[label] = d[np.isfinite(d)]
            values = np.concatenate(list(shown.values()))
            # The view spans the 2-98 % range: a saturated draw 100x the rest would squash the others.
            lo, hi = np.percentile(values, [2, 98]) if values.size else (-1.0, 1.0)
            pad = 0.1 * (hi - lo) or 0.1
            bins = np.linspace(min(lo, 0.0) - pad, max(hi, 0.0) + pad, 30)  # shared, so bars compare
            for label, d in shown.items():
                outside = int(np.sum((d < bins[0]) | (d > bins[-1])))
                ax.hist(np.clip(d, bins[0], bins[-1]), bins=bins, alpha=0.6,
                        label=label + (f" ({outside} beyond the view, at its edges)" if outside else ""))
            ax.set_ylabel("draws")
            ax.axvline(0, color="k", lw=0.8)
            ax.set_title(f"{a} - {b}")
            ax.set_xlabel("paired difference (mm); < 0: first is better")
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.22), frameon=False)
        fig.tight_layout()
        paths.append(save_figure(fig, out / "fig_mc_paired.png"))

    fig, ax = plt.subplots(figsize=(9, 4))
    bands = []
    for c in controllers:
        curves = [load_series(out, r["run_id"]) for r in records if r["controller"] == c and r["status"] == "ok"]
        curves = [s for s in curves if s is not None]
        if not curves:
            continue
        n = min(len(s["t"]) for s in curves)
        t = curves[0]["t"][:n]
        stack = np.array([moving_rms(t, s["error_norm"][:n], 2.0) for s in curves]) * 1000
        line, = ax.semilogy(t, np.median(stack, axis=0), color=COLORS.get(c), lw=1.6, label=f"{c} (median)")
        ax.fill_between(t, np.percentile(stack, 5, axis=0), np.percentile(stack, 95, axis=0), color=line.get_color(), alpha=0.2,
                        label=f"{c} (5-95 %)")
        bands.append(np.percentile(stack, 5, axis=0)[t >= 1.0])
    log_bottom(ax, bands, share=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("||mu_d - mu|| (mm, log)")
    ax.set_title("Task-space error norm (RMS over 2 s): median and 5-95 % band over the draws")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(ncol=1, loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, frameon=False)
    paths.append(save_figure(fig, out / "fig_mc_error_norm.png"))
    return paths
