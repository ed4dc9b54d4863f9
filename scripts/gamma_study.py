"""The estimator gain Gamma against the loop: what docs/results.md section 6 reports.

Three parts, each printing what it measured and saving it as JSON in --out:

  rate      the estimator's convergence rate, predicted from eqs. 21-22 as implemented
            and measured in the closed loop (estimator_rate.json, fig_estimator_rate.png)
  ablation  the runs that fail at high Gamma, again without the thruster lag, without
            the sensor lag, and without both (ablation.json)
  figure    per-axis ME and RMS against Gamma from a sweep's sweep.csv, log Gamma axis
            (fig_gamma_axes.png)
  ranks     from a sweep's sweep.csv (Gamma, optionally seed): at each Gamma, on how many
            of Table 2's six (axis, metric) pairs the paper's order proposed < nl-pid <
            l-pid holds, all three at that Gamma, and with the L-PID held at a Gamma it
            tolerates (ranks.md beside the sweep)
  mc        two Monte Carlo batches on the same draws (the paper's Gamma with the L-PID,
            a high Gamma with the model-based laws): medians and paired counts (mc.md)
  loop      a one-axis linear model of the sampled loop (plant mass, actuator lag,
            sensor lag, each law, the estimator as implemented): the Gamma at which it
            loses stability, and its slowest estimator mode (loop_model.json)

Predicted rate. With the nominal task dynamics Lambda^ mu'' + eta^ = tau_ct + tau_dis and
the command acting at once, eq. 21 gives tau^' = Upsilon' + Gamma mu'', and eq. 22 then
tau~' = -Gamma Lambda^-1 tau~ (the kappa term aside). Forward Euler every h, as
disturbance_estimator.upsilon_update does, makes it tau~[k+1] = (I - h Gamma
Lambda^(q_k)^-1) tau~[k]: along each eigenvector of Lambda^ (eigenvalue lam) the rate is
Gamma / lam, and the error decays while h Gamma / lam < 2.

Measured rate. Two runs equal in everything but the estimator's initial value
(controller.estimator.initial_range 1 and 0: the same draw, scaled; the same noise), so
their difference D(t) = tau^_1(t) - tau^_0(t) is the closed loop's own response to an
initial estimate error, thruster and sensor lags, model error and feedback included. The
prediction iterates the Euler map above along the run's logged q.

    python scripts/gamma_study.py rate [--gammas 2,20,120,150] [--laws l-pid,nl-pid,proposed]
    python scripts/gamma_study.py ablation
    python scripts/gamma_study.py figure docs/results/sweep_gamma_wide --seeds docs/results/sweep_gamma_wide_seeds
    python scripts/gamma_study.py ranks docs/results/sweep_gamma_wide_seeds [--lpid-gammas 2,10]
    python scripts/gamma_study.py mc out/mc_gamma2 out/mc_gamma120 [--name mc.md]
    python scripts/gamma_study.py loop
    (--out DIR, default docs/results/sweep_gamma_wide)
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib

import numpy as np

from auvms_drake.report.plotting import save_figure
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import advance, build_simulation, timeseries, tracking_metrics
from auvms_drake.planar.task_space import task_terms

LAWS = ("l-pid", "nl-pid", "proposed")


def _run(overrides, law):
    scenario = apply_overrides(load_scenario("paper"), ["controller.implementation=fused", *overrides])
    sim = build_simulation(scenario, controller=law)
    advance(sim, scenario.duration)
    return scenario, sim, timeseries(sim)


def _task_inertias(sim, scenario, q):
    """The nominal Lambda^ (2 x 2) at each logged configuration (posture terms do not enter it)."""
    zero = [0.0, 0.0, 0.0]
    return np.array([task_terms(sim.control.model, qk, [0.0] * 5, zero, zero, zero).Lambda for qk in q])


def _fall_time(t, ratio, level):
    """First time ratio(t) falls below level, interpolated in log between samples (nan if never)."""
    below = np.nonzero(ratio < level)[0]
    if not len(below):
        return math.nan
    k = below[0]
    if k == 0:
        return float(t[0])
    r0, r1 = math.log(ratio[k - 1]), math.log(max(ratio[k], 1e-300))
    return float(t[k - 1] + (t[k] - t[k - 1]) * (r0 - math.log(level)) / (r0 - r1))


def rate(args):
    out = pathlib.Path(args.out)
    gammas = [float(g) for g in args.gammas.split(",")]
    laws = args.laws.split(",")
    duration = args.duration
    h = load_scenario("paper").controller.period
    results, curves = [], {}
    for law in laws:
        for gamma in gammas:
            common = [f"duration={duration}", f"controller.Gamma=[{gamma}, {gamma}]"]
            scenario, sim0, s0 = _run(common + ["controller.estimator.initial_range=0"], law)
            _, _, s1 = _run(common + ["controller.estimator.initial_range=1"], law)
            t = s0["t"]
            D = s1["tau_dis_hat"] - s0["tau_dis_hat"]
            measured = np.linalg.norm(D, axis=1) / np.linalg.norm(D[0])
            L = _task_inertias(sim0, scenario, s0["q"])
            # The rate's range over the first second (a run that loses the path later
            # wanders through other configurations).
            early = t <= 1.0
            lam = np.linalg.eigvalsh(0.5 * (L[early] + np.transpose(L[early], (0, 2, 1))))
            predicted_D = np.empty_like(D)
            predicted_D[0] = D[0]
            for k in range(len(t) - 1):
                predicted_D[k + 1] = predicted_D[k] - h * gamma * np.linalg.solve(L[k], predicted_D[k])
            predicted = np.linalg.norm(predicted_D, axis=1) / np.linalg.norm(D[0])
            row = {
                "law": law, "Gamma": gamma,
                "lambda_min_kg": float(lam[:, 0].min()), "lambda_max_kg": float(lam[:, 1].max()),
                "rate_range_per_s": [gamma / float(lam[:, 1].max()), gamma / float(lam[:, 0].min())],
                "euler_factor_range": [1 - h * gamma / float(lam[:, 0].min()), 1 - h * gamma / float(lam[:, 1].max())],
                "initial_gap_N": D[0].tolist(),
            }
            for name, ratio in (("measured", measured), ("predicted", predicted)):
                t1, t3 = _fall_time(t, ratio, math.exp(-1)), _fall_time(t, ratio, math.exp(-3))
                later = ratio[t > t3] if not math.isnan(t3) else ratio
                row[name] = {
                    "t_1e_s": t1, "t_3e_s": t3, "rate_1e_per_s": 1 / t1 if t1 > 0 else math.nan,
                    "rate_3e_per_s": 3 / t3 if t3 > 0 else math.nan,
                    # after falling to 5 %: does it come back (oscillation) or stay down?
                    "max_ratio_after_3e": float(later.max()) if len(later) else math.nan,
                    "ratio_at_end": float(ratio[-1]),
                }
            # The ringing: the strongest frequency of D over 0.05-1 s (after the first samples).
            window = (t >= 0.05) & (t <= 1.0)
            seg = D[window] - D[window].mean(axis=0)
            spectrum = np.abs(np.fft.rfft(seg, axis=0)).sum(axis=1)
            freqs = np.fft.rfftfreq(len(seg), t[1] - t[0])
            row["strongest_frequency_hz"] = float(freqs[1 + int(np.argmax(spectrum[1:]))])
            results.append(row)
            curves[(law, gamma)] = (t, measured, predicted)
            m, p = row["measured"], row["predicted"]
            print(f"{law:9s} Gamma {gamma:6g}: rate Gamma/lam {row['rate_range_per_s'][0]:.3g}-{row['rate_range_per_s'][1]:.3g} /s; "
                  f"t(1/e) measured {m['t_1e_s']:.3g} s, predicted {p['t_1e_s']:.3g} s; t(e^-3) {m['t_3e_s']:.3g} / {p['t_3e_s']:.3g} s; "
                  f"max |D|/|D0| after e^-3: {m['max_ratio_after_3e']:.3g} (predicted {p['max_ratio_after_3e']:.3g}); at {duration:g} s {m['ratio_at_end']:.3g}; "
                  f"strongest frequency in D over 0.05-1 s {row['strongest_frequency_hz']:.3g} Hz",
                  flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "estimator_rate.json").write_text(json.dumps({"duration_s": duration, "h_s": h, "runs": results}, indent=1) + "\n")
    _rate_figure(curves, laws, gammas, out)
    print(f"wrote {out / 'estimator_rate.json'}, {out / 'fig_estimator_rate.png'}")


def _rate_figure(curves, laws, gammas, out):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(laws), figsize=(5 * len(laws), 4), sharey=True, squeeze=False)
    colors = plt.get_cmap("tab10")
    for ax, law in zip(axes[0], laws):
        for i, gamma in enumerate(gammas):
            t, measured, predicted = curves[(law, gamma)]
            ax.semilogy(t, np.maximum(measured, 1e-8), color=colors(i), lw=1.4, label=f"Gamma {gamma:g}: measured")
            ax.semilogy(t, np.maximum(predicted, 1e-8), color=colors(i), lw=1.0, ls="--", label=f"Gamma {gamma:g}: predicted")
        ax.set_title(law)
        ax.set_xlabel("t (s)")
        ax.set_ylim(1e-4, 30)
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].set_ylabel("|D(t)| / |D(0)|, D = estimate difference of two runs")
    axes[0][-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.suptitle("Estimator convergence from a 0.83 N initial error (seed 0): closed loop (solid) against the nominal Euler map of eqs. 21-22 (dashed)")
    fig.tight_layout()
    save_figure(fig, out / "fig_estimator_rate.png")


def _no_thruster_lag() -> str:
    """The override that takes every thruster's lag out (the lags are per thruster)."""
    import dataclasses
    import json

    units = [{**dataclasses.asdict(u), "time_constant": 0.0} for u in load_scenario("paper").thrusters.units]
    return "thrusters.units=" + json.dumps(units)


ABLATIONS = {
    "as in the paper scenario": [],
    "no thruster lag": [_no_thruster_lag()],
    "no joint-motor lag": ["joints.motors.time_constant=0"],
    "no sensor lag": ["sensors.dynamics_enabled=false"],
    "no sensor or motor lag": ["sensors.dynamics_enabled=false", "joints.motors.time_constant=0"],
}


def ablation(args):
    out = pathlib.Path(args.out)
    cases = [("l-pid", 20), ("l-pid", 30), ("l-pid", 50), ("l-pid", 120), ("nl-pid", 150), ("proposed", 120), ("proposed", 150)]
    results = []
    for law, gamma in cases:
        for name, extra in ABLATIONS.items():
            try:
                _, _, s = _run([f"duration={args.duration}", f"controller.Gamma=[{gamma}, {gamma}]", *extra], law)
                err = np.linalg.norm(s["ee_desired"] - s["ee"], axis=1)
                tr = tracking_metrics(s, after=5.0)
                t = s["t"]
                saturated = s["saturation_scale"] < 1.0

                def first(mask):
                    return float(t[np.argmax(mask)]) if mask.any() else None

                row = {"law": law, "Gamma": gamma, "case": name, "status": "ok",
                       "rms_norm_after_5s_mm": 1000 * float(np.sqrt(np.mean(err[t >= 5] ** 2))),
                       "max_norm_mm": 1000 * float(err.max()),
                       "x_rms_after_5s_mm": 1000 * tr["x"]["rms"], "y_rms_after_5s_mm": 1000 * tr["y"]["rms"],
                       "saturated_fraction": float(np.mean(saturated)),
                       # how a run that loses the path does it
                       "first_error_over_1cm_s": first(err > 0.01), "first_saturated_s": first(saturated),
                       "max_abs_tau_ct_N": float(np.abs(s["tau_ct"]).max()),
                       "max_abs_tau_dis_hat_N": float(np.abs(s["tau_dis_hat"]).max()),
                       "max_vehicle_speed_m_s": float(np.hypot(s["v"][:, 0], s["v"][:, 1]).max()),
                       "th2_range_deg": [float(np.degrees(s["q"][:, 4].min())), float(np.degrees(s["q"][:, 4].max()))]}
            except Exception as e:  # a diverging run is a result here
                row = {"law": law, "Gamma": gamma, "case": name, "status": f"failed: {' '.join(str(e).split())[:120]}"}
            results.append(row)
            if row["status"] == "ok":
                print(f"{law:9s} Gamma {gamma:5g} {name:25s} RMS ||e|| t>=5 s {row['rms_norm_after_5s_mm']:9.3f} mm, "
                      f"max {row['max_norm_mm']:9.1f} mm, saturated {100 * row['saturated_fraction']:5.1f} % "
                      f"(from {row['first_saturated_s']} s); |e| > 1 cm from {row['first_error_over_1cm_s']} s; "
                      f"max |tau_ct| {row['max_abs_tau_ct_N']:.3g} N, |tau^| {row['max_abs_tau_dis_hat_N']:.3g} N; "
                      f"vehicle {row['max_vehicle_speed_m_s']:.2f} m/s; th2 {row['th2_range_deg'][0]:.0f}..{row['th2_range_deg'][1]:.0f} deg",
                      flush=True)
            else:
                print(f"{law:9s} Gamma {gamma:5g} {name:25s} {row['status']}", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "ablation.json").write_text(json.dumps({"duration_s": args.duration, "runs": results}, indent=1) + "\n")
    print(f"wrote {out / 'ablation.json'}")


def figure(args):
    import matplotlib
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    def read(folder):
        return [r for r in csv.DictReader(open(pathlib.Path(folder) / "sweep.csv")) if r["status"] == "ok"]

    rows = read(args.sweep)
    spread = read(args.seeds) if args.seeds else []
    out = pathlib.Path(args.out)
    colors = {"l-pid": "tab:green", "nl-pid": "tab:orange", "proposed": "tab:blue"}  # as figures.COLORS
    offset = {"l-pid": 0.94, "nl-pid": 1.0, "proposed": 1.06}  # the seed bars side by side
    limits = {"max_error": (1.5, 40.0), "rms": (0.6, 4.0)}
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True, layout="constrained")
    for i, (metric, name) in enumerate((("max_error", "ME"), ("rms", "RMS"))):
        lo, hi = limits[metric]
        for j, axis in enumerate("xy"):
            ax = axes[i][j]
            for law, color in colors.items():
                pts = sorted((float(r["controller.Gamma"]), 1000 * float(r[f"{axis}_{metric}"])) for r in rows if r["controller"] == law)
                if not pts:
                    continue
                g, v = (np.array(x) for x in zip(*pts))
                inside = v <= hi
                top = hi * 0.93
                ax.plot(g, np.minimum(v, top), "-", color=color, lw=1.5, label=f"{law} (seed 0)")
                ax.plot(g[inside], v[inside], "o", color=color, ms=4)
                ax.plot(g[~inside], np.full((~inside).sum(), top), "^", color=color, ms=7)
                by_gamma = {}
                for r in spread:
                    if r["controller"] == law:
                        by_gamma.setdefault(float(r["controller.Gamma"]), []).append(1000 * float(r[f"{axis}_{metric}"]))
                for k, (gg, vals) in enumerate(sorted(by_gamma.items())):
                    a, b = min(vals), max(vals)
                    if a <= hi:
                        ax.plot([gg * offset[law]] * 2, [a, min(b, hi)], color=color, lw=3, alpha=0.35,
                                label=f"{law}: range over {len(vals)} seeds" if k == 0 else None)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_ylim(lo, hi)
            ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            ax.axvline(2.0, color="0.4", ls=":", lw=1)
            ax.set_title(f"{axis} {name}, whole run (triangles at the top: off the scale)")
            ax.set_ylabel("mm (log)")
            ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("Gamma (kg/s, log); dotted: the paper's 2")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle("Table 2's metrics against the estimator gain (paper scenario, 180 s). "
                 "L-PID off the scale from Gamma = 30 (errors 0.15 m to metres)", fontsize=11)
    save_figure(fig, out / "fig_gamma_axes.png")
    print(f"wrote {out / 'fig_gamma_axes.png'}")


def ranks(args):
    from auvms_drake.studies.ranking import METRIC_NAMES, rank, same_order

    sweep = pathlib.Path(args.sweep)
    rows = [r for r in csv.DictReader(open(sweep / "sweep.csv")) if r["status"] == "ok"]
    paper = [["proposed"], ["nl-pid"], ["l-pid"]]
    pairs = [(a, m) for a in "xy" for m in ("max_error", "rms", "l2")]
    table = {(r["controller"], float(r["controller.Gamma"]), int(r.get("seed") or 0)): r for r in rows}
    seeds = sorted({k[2] for k in table})
    gammas = sorted({k[1] for k in table})
    value = lambda law, g, seed, axis, metric: float(table[(law, g, seed)][f"{axis}_{metric}"])  # noqa: E731
    header = "| Gamma | " + " | ".join(f"{a} {METRIC_NAMES[m]}" for a, m in pairs) + " | all six |"
    rule = "|---|" + "---|" * (len(pairs) + 1)
    lines = [f"# Where Table 2's order appears ({sweep.name}, seeds {', '.join(map(str, seeds))})", "",
             f"Each cell: in how many of the {len(seeds)} seeds the order holds on that axis and metric "
             "(rank() of auvms_drake/studies/ranking.py: a difference within 1 % is a tie, and a tie does not hold).", "",
             f"`python scripts/gamma_study.py ranks {sweep} --lpid-gammas {args.lpid_gammas}`", ""]

    def count(test):
        cells, every = [], 0
        for axis, metric in pairs:
            cells.append(sum(test(seed, axis, metric) for seed in seeds))
        every = sum(all(test(seed, a, m) for a, m in pairs) for seed in seeds)
        return cells + [every]

    def have(keys):
        return all(k in table for k in keys)

    lines += ["## The proposed law better than NL-PID (more than 1 %), both at Gamma", "", header, rule]
    for g in gammas:
        if not have([(law, g, s) for law in ("proposed", "nl-pid") for s in seeds]):
            continue
        cells = count(lambda seed, a, m: rank({n: value(n, g, seed, a, m) for n in ("proposed", "nl-pid")}) == [["proposed"], ["nl-pid"]])
        lines.append(f"| {g:g} | " + " | ".join(str(c) for c in cells) + " |")
    for lpid_gamma in [None] + [float(x) for x in args.lpid_gammas.split(",")]:
        head = "the L-PID at the same Gamma" if lpid_gamma is None else f"the L-PID held at Gamma = {lpid_gamma:g}"
        for title, test_of in (
            ("Both model-based laws better than", lambda g, lg: lambda seed, a, m: rank(
                {"proposed": value("proposed", g, seed, a, m), "nl-pid": value("nl-pid", g, seed, a, m), "l-pid": value("l-pid", lg, seed, a, m)}
            )[-1] == ["l-pid"]),
            ("The paper's order proposed < nl-pid < l-pid, with", lambda g, lg: lambda seed, a, m: same_order(rank(
                {"proposed": value("proposed", g, seed, a, m), "nl-pid": value("nl-pid", g, seed, a, m), "l-pid": value("l-pid", lg, seed, a, m)}
            ), paper)),
        ):
            lines += ["", f"## {title} {head}", "", header, rule]
            for g in gammas:
                lg = g if lpid_gamma is None else lpid_gamma
                if not have([(law, g, s) for law in ("proposed", "nl-pid") for s in seeds] + [("l-pid", lg, s) for s in seeds]):
                    continue
                lines.append(f"| {g:g} | " + " | ".join(str(c) for c in count(test_of(g, lg))) + " |")
    lines += ["", f"## The numbers: median (min - max) over the {len(seeds)} seeds, mm", ""]
    for axis, metric in (("x", "rms"), ("y", "rms"), ("x", "max_error"), ("y", "max_error")):
        lines += [f"{axis} {METRIC_NAMES[metric]}:", "", "| Gamma | proposed | nl-pid | l-pid |", "|---|---|---|---|"]
        for g in gammas:
            cells = []
            for law in ("proposed", "nl-pid", "l-pid"):
                vals = [1000 * value(law, g, s, axis, metric) for s in seeds if (law, g, s) in table]
                cells.append(f"{np.median(vals):.4g} ({min(vals):.4g} - {max(vals):.4g})" if vals else "-")
            lines.append(f"| {g:g} | " + " | ".join(cells) + " |")
        lines.append("")
    text = "\n".join(lines) + "\n"
    (sweep / "ranks.md").write_text(text)
    print(text)
    print(f"wrote {sweep / 'ranks.md'}")


def mc(args):
    from auvms_drake.studies.ranking import rank

    def load(folder):
        rows = csv.DictReader(open(pathlib.Path(folder) / "montecarlo.csv"))
        return {(r["controller"], int(r["draw"])): r for r in rows if r["status"] == "ok"}

    low, high = load(args.low), load(args.high)
    lpid = {d: r for (c, d), r in low.items() if c == "l-pid"}
    draws = sorted(d for d in lpid if ("proposed", d) in high and ("nl-pid", d) in high)
    columns = ["x ME", "x RMS", "x L2", "y ME", "y RMS", "y L2"]
    lines = [f"# Same draws: the L-PID from {args.low}, the model-based laws from {args.high} ({len(draws)} draws)", "",
             f"`python scripts/gamma_study.py mc {args.low} {args.high}`; mm; counts: draws in which the first is "
             "better by more than 1 % (rank() of auvms_drake/studies/ranking.py).", "",
             "| metric | L-PID median | proposed median | NL-PID median | proposed better than L-PID | NL-PID better than L-PID "
             "| proposed better than NL-PID | the paper's order |", "|---|---|---|---|---|---|---|---|"]
    for c in columns:
        v = {d: {"l-pid": float(lpid[d][c]), "proposed": float(high[("proposed", d)][c]), "nl-pid": float(high[("nl-pid", d)][c])} for d in draws}

        def better(a, b):
            return sum(rank({a: v[d][a], b: v[d][b]})[0] == [a] for d in draws)

        order = sum(rank(v[d]) == [["proposed"], ["nl-pid"], ["l-pid"]] for d in draws)
        med = {k: 1000 * float(np.median([v[d][k] for d in draws])) for k in ("l-pid", "proposed", "nl-pid")}
        lines.append(f"| {c} | {med['l-pid']:.3f} | {med['proposed']:.3f} | {med['nl-pid']:.3f} | {better('proposed', 'l-pid')} "
                     f"| {better('nl-pid', 'l-pid')} | {better('proposed', 'nl-pid')} | {order} |")
    text = "\n".join(lines) + "\n"
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / args.name).write_text(text)
    print(text)
    print(f"wrote {out / args.name}")


def _expm(A):
    """exp(A) by scaling and squaring a Taylor series (small matrices; numpy only)."""
    n = max(0, int(math.ceil(math.log2(max(np.abs(A).sum(axis=1).max(), 1e-300)))) + 1)
    X = A / 2**n
    E, term = np.eye(len(A)), np.eye(len(A))
    for k in range(1, 20):
        term = term @ X / k
        E = E + term
    for _ in range(n):
        E = E @ E
    return E


def loop_matrix(law, gamma, m, m_hat, tau_act, tau_sensor, h, scenario):
    """The closed loop's one-sample map on one task axis, linearized about the path.

    Plant m x'' = u_a, actuator tau_act u_a' = u_c - u_a, sensors tau_s y' = x - y on x and
    x' (the paper scenario's first-order lags), all integrated exactly over a sample with
    u_c held. The controller at sample k does what fused_controller does, with reference
    0, no drag (eta^ = 0) and the fuzzy surface replaced by its slope at the origin:
    S or chi from the measured (y_x, y_v), tau^ = Upsilon + Gamma y_v, u_c = W - tau^ with
    W the law's model-based or PID part, then Upsilon and the integral by forward Euler.
    State [x, v, u_a, y_x, y_v, Upsilon, I].
    """
    c = scenario.controller
    Lam, Kc, kappa = c.Lambda[0], c.Kc[0], c.estimator.s_coupling
    Ac = np.zeros((5, 5))
    Bc = np.zeros(5)
    Ac[0, 1] = 1.0
    if tau_act > 0:
        Ac[1, 2] = 1.0 / m
        Ac[2, 2], Bc[2] = -1.0 / tau_act, 1.0 / tau_act
    else:
        Bc[1] = 1.0 / m  # no lag: the held command is the force (u_a only records it)
    if tau_sensor > 0:
        Ac[3, 0], Ac[3, 3] = 1.0 / tau_sensor, -1.0 / tau_sensor
        Ac[4, 1], Ac[4, 4] = 1.0 / tau_sensor, -1.0 / tau_sensor
    big = np.zeros((6, 6))
    big[:5, :5], big[:5, 5] = Ac * h, Bc * h
    E = _expm(big)
    Ad, Bd = E[:5, :5], E[:5, 5]
    slope = 1.5  # the fuzzy surface's slope at the origin (docs/control.md section 4)

    def step(state):
        x, v, ua, yx, yv, ups, integ = state
        e, de = -yx, -yv
        if law == "proposed":
            f = c.fuzzy
            u = slope * (f.Ke[0] * e + f.Kd[0] * de)
            S = f.K1[0] * u + f.K2[0] * integ
            next_integ = integ + h * u
        else:
            g = c.lpid if law == "l-pid" else c.nlpid
            S = g.KP[0] * e + g.KI[0] * integ + g.KD[0] * de
            next_integ = integ + h * e
        tau_hat = ups + gamma * yv
        W = S if law == "l-pid" else m_hat * (2 * Lam * de + Lam * Lam * e + Kc * S)
        uc = W - tau_hat
        next_ups = ups - h * (gamma * (uc + ups + gamma * yv) + kappa * S) / m_hat
        plant = Ad @ np.array([x, v, ua, yx, yv]) + Bd * uc
        if tau_act == 0:
            plant[2] = uc  # no lag: the force is the command
        if tau_sensor == 0:
            plant[3], plant[4] = plant[0], plant[1]  # no lag: the sensors read the state
        return np.array([*plant, next_ups, next_integ])

    return np.column_stack([step(col) for col in np.eye(7)])


def loop(args):
    out = pathlib.Path(args.out)
    scenario = load_scenario("paper")
    h = scenario.controller.period
    tau_s = scenario.sensors.time_constant_v
    gammas = np.unique(np.round(np.geomspace(1, 400, 400), 2))
    # True task inertia eigenvalues along the paper run ~1.25 and ~4.06 kg; the model's 0.8 of
    # them. The end effector's response to a task force comes through the joint motors
    # (99.5 % of it; the hull's share is 0.2-0.5 %), so their lag is the actuator lag here.
    tau_m = scenario.joints.motors.time_constant
    cases = [(m, tau, ts) for m in (1.25, 4.06) for tau, ts in ((tau_m, tau_s), (0.0, tau_s), (tau_m, 0.0), (0.0, 0.0))]
    results = []
    for law in LAWS:
        for m, tau, ts in cases:
            radius = [max(abs(np.linalg.eigvals(loop_matrix(law, g, m, 0.8 * m, tau, ts, h, scenario)))) for g in gammas]
            unstable = [g for g, r in zip(gammas, radius) if r >= 1.0]
            row = {"law": law, "m_kg": m, "m_hat_kg": 0.8 * m, "actuator_lag_s": tau, "sensor_lag_s": ts,
                   "gamma_critical": float(unstable[0]) if unstable else None,
                   "spectral_radius_at": {str(g): float(radius[int(np.argmin(abs(gammas - g)))]) for g in (2, 20, 30, 50, 120, 150, 200)}}
            results.append(row)
            crit = f"{row['gamma_critical']:.1f}" if unstable else "> 400"
            print(f"{law:9s} m {m:4.2f} kg, motor lag {tau:4.2f} s, sensor lag {ts:4.2f} s: unstable from Gamma = {crit} kg/s; "
                  + ", ".join(f"|z|max({g}) {r:.3f}" for g, r in row["spectral_radius_at"].items()), flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "loop_model.json").write_text(json.dumps({"h_s": h, "fuzzy_slope": 1.5, "cases": results}, indent=1) + "\n")
    print(f"wrote {out / 'loop_model.json'}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/results/sweep_gamma_wide", help="folder for JSON and figures (default: docs/results/sweep_gamma_wide)")
    sub = parser.add_subparsers(dest="part", required=True)
    r = sub.add_parser("rate")
    r.add_argument("--gammas", default="2,20,50,120,150", help="(default: 2,20,50,120,150)")
    r.add_argument("--laws", default=",".join(LAWS), help="(default: l-pid,nl-pid,proposed)")
    r.add_argument("--duration", type=float, default=6.0, help="simulated seconds per run (default: 6)")
    r.set_defaults(func=rate)
    a = sub.add_parser("ablation")
    a.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run (default: 60)")
    a.set_defaults(func=ablation)
    f = sub.add_parser("figure")
    f.add_argument("sweep", help="a sweep's output folder holding sweep.csv")
    f.add_argument("--seeds", help="a second sweep (Gamma x seed) whose range per Gamma is drawn as bars")
    f.set_defaults(func=figure)
    rk = sub.add_parser("ranks")
    rk.add_argument("sweep", help="a sweep's output folder holding sweep.csv")
    rk.add_argument("--lpid-gammas", default="2,10", help="Gammas at which to hold the L-PID (default: 2,10)")
    rk.set_defaults(func=ranks)
    m = sub.add_parser("mc")
    m.add_argument("low", help="montecarlo output with the L-PID (the paper's Gamma)")
    m.add_argument("high", help="montecarlo output with nl-pid and proposed on the same draws (a high Gamma)")
    m.add_argument("--name", default="mc.md", help="file name in --out (default: mc.md)")
    m.set_defaults(func=mc)
    lp = sub.add_parser("loop")
    lp.set_defaults(func=loop)
    args = parser.parse_args()
    args.func(args)


if __name__ == "__main__":
    main()
