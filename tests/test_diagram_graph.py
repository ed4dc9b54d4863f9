"""The curated overview graph: real connections only, loggers and unused ports hidden; the
committed graphs in diagrams/ are what `auvms diagram` writes."""

import pathlib
import re

import pytest

from auvms_drake.report import diagram_graph
from auvms_drake.report.diagram_graph import overview_dot, overview_graph, render_graphs
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import build_simulation

DIAGRAMS = pathlib.Path(__file__).resolve().parents[1] / "diagrams"
GRAPHS = ("overview.dot", "controller.dot", "diagram.dot")


@pytest.fixture(scope="module")
def sim():
    return build_simulation(load_scenario("paper"), controller="proposed")


@pytest.fixture(scope="module")
def sim_3d():
    return build_simulation(load_scenario("bluerov2_heavy_alpha"), controller="proposed")


def _edge_names(edges):
    return {(s.get_name(), s.get_output_port(so).get_name(), t.get_name(), t.get_input_port(ti).get_name())
            for s, so, t, ti in edges}


def _assert_edges_name_ports_in_labels(dot):
    # Edges name ports that exist in the node labels (otherwise dot draws loose arrows).
    ports = set(re.findall(r'PORT="([^"]+)"', dot))
    edges = re.findall(r'n\d+:"([^"]+)":e -> n\d+:"([^"]+)":w', dot)
    assert edges
    for src, dst in edges:
        assert src in ports and dst in ports


def _plant_line(dot):
    return next(line for line in dot.splitlines() if "<B>plant</B>" in line and "TABLE" in line)


def test_overview_edges_are_the_diagrams_connections(sim):
    nodes, edges = overview_graph(sim.diagram)
    names = _edge_names(edges)
    # Inside the controller sub-diagram (from its own connection map).
    assert ("fuzzy_pid", "S_PID", "control_law_proposed", "feedback") in names
    assert ("disturbance_estimator", "tau_dis_hat", "control_law_proposed", "tau_dis_hat") in names
    # Across the controller's exported ports, resolved to the blocks on either side.
    assert ("redundancy_resolution", "body_wrench_B", "body_wrench_hold", "u") in names
    assert ("sensors", "q_measured", "nominal_task_model", "q_measured") in names
    assert ("sensors", "q_measured", "redundancy_resolution", "q_measured") in names
    # Every overview edge is one Drake reports as connected.
    for s, so, t, ti in edges:
        assert t.get_input_port(ti).get_name() and s.get_output_port(so).get_name()
    shown = {n.system.get_name() for n in nodes.values()}
    assert not any(name.startswith("log_") for name in shown)
    # The diagnostics multiplexer and its hold feed only a logger: hidden with it.
    assert "diagnostics" not in shown and "diagnostics_hold" not in shown
    assert {"plant", "hydrodynamics", "thrusters", "fuzzy_pid", "redundancy_resolution"} <= shown


def test_overview_lists_only_wired_plant_ports(sim):
    dot = overview_dot(sim.diagram)
    plant_line = _plant_line(dot)
    assert "applied_generalized_force" in plant_line and ">state<" in plant_line
    for unused in ("geometry_query", "deformable_body_configuration", "body_spatial_accelerations", "actuation"):
        assert unused not in plant_line
    _assert_edges_name_ports_in_labels(dot)


def test_overview_of_the_3d_run_through_the_general_blocks(sim_3d):
    """The same overview for the BlueROV2 + arm: the general water systems and the general
    task model's blocks, wired as Drake has them; the plant's unused ports left out."""
    nodes, edges = overview_graph(sim_3d.diagram)
    names = _edge_names(edges)
    assert ("force_split", "body_wrench_B", "body_wrench_hold", "u") in names
    assert ("sensors", "q_measured", "plant_task_model", "q_measured") in names
    assert ("water_total_force", "sum", "plant", "applied_generalized_force") in names
    assert ("thrusters", "spatial_forces", "spatial_forces", "u0") in names
    shown = {n.system.get_name() for n in nodes.values()}
    assert not any(name.startswith("log_") for name in shown)
    assert "diagnostics" not in shown and "diagnostics_hold" not in shown
    assert {"plant", "water_drag", "water_added_mass", "water_buoyancy", "thrusters", "fuzzy_pid"} <= shown
    dot = overview_dot(sim_3d.diagram)
    plant_line = _plant_line(dot)
    assert "applied_spatial_force" in plant_line and ">state<" in plant_line
    for unused in ("geometry_query", "deformable_body_configuration", "body_spatial_accelerations"):
        assert unused not in plant_line
    _assert_edges_name_ports_in_labels(dot)


def test_no_graphviz_writes_dot_and_says_how_to_get_svg(tmp_path, monkeypatch, capsys):
    from auvms_drake import cli

    monkeypatch.setattr(diagram_graph.shutil, "which", lambda name: None)
    out = tmp_path / "d"
    assert cli.main(["diagram", "--out", str(out)]) == 0
    written = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert "overview.dot" in written and "controller.dot" in written and "diagram.dot" in written
    assert not any(name.endswith(".svg") for name in written)
    printed = capsys.readouterr().out
    hint = [line for line in printed.splitlines() if "Graphviz" in line]
    assert len(hint) == 1 and "install" in hint[0]


def test_fused_controller_has_no_controller_subgraph(tmp_path):
    scenario = apply_overrides(load_scenario("paper"), ["controller.implementation=fused"])
    fused = build_simulation(scenario, controller="proposed")
    files, _ = render_graphs(fused.diagram, tmp_path, fused.control.diagram)
    assert "controller.dot" not in {f.name for f in files}
    assert "controller_proposed_fused" in (tmp_path / "overview.dot").read_text()


def _graph_differences(committed, written):
    return [name for name in GRAPHS if (committed / name).read_text() != (written / name).read_text()]


def test_committed_graphs_are_what_auvms_diagram_writes(tmp_path, sim):
    """diagrams/*.dot equal a fresh `auvms diagram` (default scenario and controller), in this
    process after other diagrams were built (Drake's system ids renumbered, its edges sorted:
    report/diagram_graph.py), so the committed graphs are current. Regenerate them with
    `python3 -m auvms_drake.cli diagram` from the repository's root."""
    from auvms_drake.cli import main

    out = tmp_path / "fresh"
    assert main(["diagram", "--out", str(out)]) == 0
    stale = _graph_differences(DIAGRAMS, out)
    assert not stale, f"diagrams/{', diagrams/'.join(stale)} differ from what `auvms diagram` writes: regenerate them"
    # The comparison sees a change: one edge dropped from each written graph.
    changed = tmp_path / "changed"
    changed.mkdir()
    for name in GRAPHS:
        lines = (out / name).read_text().splitlines(keepends=True)
        edge = next(i for i, line in enumerate(lines) if " -> " in line)
        (changed / name).write_text("".join(lines[:edge] + lines[edge + 1:]))
    assert _graph_differences(DIAGRAMS, changed) == list(GRAPHS)
