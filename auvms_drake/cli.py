"""The `auvms` command line.

    auvms run [--scenario NAME|FILE] [--controller proposed|nl-pid|l-pid|none] [--out DIR]
              [--set KEY=VALUE ...]
              [--duration S] [--seed N] [--meshcat] [--no-recording]
    auvms scenario show NAME|FILE [--set KEY=VALUE ...]
    auvms scenario list
    auvms table2 [--scenario NAME|FILE] [--out DIR]
    auvms diagram [--out DIR] [--scenario NAME|FILE] [--controller ...]

Bad input exits with status 2 and one line naming the key and value; a diverging run exits
with status 1 and names the time; nothing is written unless the run completes.
"""

from __future__ import annotations

import argparse
import pathlib
import shutil
import subprocess
import sys

from auvms_drake.scenario_io import (
    ScenarioError,
    apply_overrides,
    builtin_names,
    dump_scenario,
    load_scenario,
)

CONTROLLERS = ("proposed", "nl-pid", "l-pid", "none")


def _resolved_scenario(args):
    scenario = load_scenario(args.scenario)
    overrides = list(args.set or [])
    if getattr(args, "duration", None) is not None:
        overrides.append(f"duration={args.duration!r}")
    if getattr(args, "seed", None) is not None:
        overrides.append(f"seed={args.seed}")
    return apply_overrides(scenario, overrides)


def render_diagram(diagram, directory) -> list[pathlib.Path]:
    """diagram.dot, and diagram.svg when Graphviz's `dot` is installed."""
    directory = pathlib.Path(directory)
    dot_text = diagram.GetGraphvizString(max_depth=2, options={"plant/split": "I/O"})
    written = [directory / "diagram.dot"]
    written[0].write_text(dot_text)
    if shutil.which("dot"):
        svg = directory / "diagram.svg"
        subprocess.run(["dot", "-Tsvg", str(written[0]), "-o", str(svg)], check=True, capture_output=True)
        written.append(svg)
    return written


def cmd_run(args) -> int:
    from auvms_drake.outputs import atomic_directory
    from auvms_drake.runner import simulate_run, write_run
    from auvms_drake.visualization import start_meshcat

    scenario = _resolved_scenario(args)
    record = not args.no_recording
    meshcat = start_meshcat() if (args.meshcat or record) else None
    if args.meshcat:
        print(f"Meshcat: {meshcat.web_url()}", flush=True)
    sim, series, metrics = simulate_run(scenario, args.controller, meshcat=meshcat, record=record)
    with atomic_directory(args.out) as tmp:
        write_run(tmp, scenario, args.controller, sim, series, metrics, meshcat=meshcat, record=record)
    wall = metrics["wall_time_s"]
    summary = ""
    if "tracking" in metrics:
        tr = metrics["tracking"]
        summary = f"; max error x {1000 * tr['x']['max_error']:.2f} mm, y {1000 * tr['y']['max_error']:.2f} mm"
    print(
        f"{args.controller}: simulated {scenario.duration:g} s in {wall:.2f} s "
        f"({metrics['realtime_factor']:.0f}x real time){summary}; outputs in {args.out}"
    )
    return 0


def cmd_table2(args) -> int:
    from auvms_drake.runner import table2

    scenario = _resolved_scenario(args)
    results = table2(scenario, args.out)
    for name, axes in results.items():
        print(f"{name:9s} " + "  ".join(f"{a}: ME {1000 * m['max_error']:.2f} mm RMS {1000 * m['rms']:.3f} mm" for a, m in axes.items()))
    print(f"table in {args.out}/table2.md")
    return 0


def cmd_scenario(args) -> int:
    if args.action == "list":
        print("\n".join(builtin_names()))
        return 0
    if not args.scenario:
        raise ScenarioError("scenario show needs a NAME or FILE")
    print(dump_scenario(_resolved_scenario(args)), end="")
    return 0


def cmd_diagram(args) -> int:
    from auvms_drake.outputs import atomic_directory
    from auvms_drake.simulate import build_simulation

    scenario = _resolved_scenario(args)
    sim = build_simulation(scenario, controller=args.controller)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with atomic_directory(out / ".render") as tmp:
        files = render_diagram(sim.diagram, tmp)
    for f in files:
        (out / ".render" / f.name).replace(out / f.name)
    shutil.rmtree(out / ".render", ignore_errors=True)
    print("wrote " + ", ".join(str(out / f.name) for f in files))
    return 0


class _OneLineParser(argparse.ArgumentParser):
    """Bad options give one line (and exit status 2), like bad scenario values."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} -h)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _OneLineParser(prog="auvms", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)

    def scenario_args(p, positional=False):
        if positional:
            p.add_argument("scenario", nargs="?", help="built-in name or YAML file")
        else:
            p.add_argument("--scenario", default="paper", help="built-in name or YAML file (default: paper)")
        p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one scenario value (repeatable)")

    run = sub.add_parser("run", help="simulate a scenario and write its outputs")
    scenario_args(run)
    run.add_argument("--controller", default="proposed", choices=CONTROLLERS)
    run.add_argument("--out", default="out/run", help="output folder (replaced whole on success)")
    run.add_argument("--duration", type=float, help="simulated seconds (overrides the scenario)")
    run.add_argument("--seed", type=int, help="random seed (overrides the scenario)")
    run.add_argument("--meshcat", action="store_true", help="serve Meshcat on localhost while running")
    run.add_argument("--no-recording", action="store_true", help="skip recording.html")
    run.set_defaults(func=cmd_run)

    scen = sub.add_parser("scenario", help="list or print scenarios")
    scen.add_argument("action", choices=("show", "list"))
    scenario_args(scen, positional=True)
    scen.set_defaults(func=cmd_scenario)

    t2 = sub.add_parser("table2", help="the paper's Table 2: three controllers on one scenario")
    scenario_args(t2)
    t2.add_argument("--out", default="out/table2")
    t2.add_argument("--duration", type=float, help="simulated seconds (overrides the scenario)")
    t2.add_argument("--seed", type=int, help="random seed (overrides the scenario)")
    t2.set_defaults(func=cmd_table2)

    diag = sub.add_parser("diagram", help="render the top-level diagram graph")
    scenario_args(diag)
    diag.add_argument("--controller", default="proposed", choices=CONTROLLERS)
    diag.add_argument("--out", default="diagrams")
    diag.set_defaults(func=cmd_diagram)
    return parser


def main(argv=None) -> int:
    from auvms_drake.simulate import SimulationDiverged

    args = _parser().parse_args(argv)
    try:
        return args.func(args)
    except ScenarioError as e:
        print(f"auvms: error: {e}", file=sys.stderr)
        return 2
    except SimulationDiverged as e:
        print(f"auvms: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
