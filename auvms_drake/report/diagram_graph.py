"""Diagram graphs: the full Drake graph, a curated overview laid out like the paper's
Fig. 6, and the controller sub-diagram on its own.

Drake's own `GetGraphvizString` shows every system and every port, loggers and the
plant's forty-odd unused ports included, which buries the block diagram a reader wants.
The overview is built here from the diagram's connection maps instead: the controller
sub-diagram is opened up, loggers (and what feeds only loggers) and the SceneGraph
plumbing are left out, and each block lists only the ports that are wired. Every edge of
the overview is a real connection of the simulated diagram; nothing is drawn by hand.

DOT text needs nothing; SVG needs Graphviz's `dot` (Debian/Ubuntu: `apt install
graphviz`, macOS: `brew install graphviz`, conda: `conda install graphviz`).
"""

from __future__ import annotations

import dataclasses
import html
import pathlib
import re
import shutil
import subprocess

from pydrake.systems.framework import InputPortIndex, OutputPortIndex

GRAPHVIZ_HINT = "install Graphviz for the SVG (apt install graphviz / brew install graphviz / conda install graphviz)"

# Clusters of the overview, left to right as in the paper's Fig. 6.
_CONTROLLER_LABEL = "controller (paper Fig. 6): sampled every control period"
_PLANT_LABEL = "AUVMS in water: MultibodyPlant and one block per physical effect"


@dataclasses.dataclass(frozen=True)
class Node:
    system: object
    path: str  # e.g. "controller_proposed/fuzzy_pid"
    cluster: str  # "controller" or "plant"


def _is_diagram(system) -> bool:
    return hasattr(system, "GetSystems") and hasattr(system, "connection_map")


def _leaf_endpoints(system, port_index, output: bool, expand):
    """The (leaf system, port index) pairs a port of `system` stands for, following
    exported ports down into expanded sub-diagrams."""
    if not (_is_diagram(system) and expand(system)):
        return [(system, port_index)]
    if output:
        inner, inner_index = system.get_output_port_locator(OutputPortIndex(port_index))
        return _leaf_endpoints(inner, int(inner_index), True, expand)
    found = []
    for inner, inner_index in system.GetInputPortLocators(InputPortIndex(port_index)):
        found += _leaf_endpoints(inner, int(inner_index), False, expand)
    return found


def flatten(diagram, expand):
    """Leaf nodes and edges [(src, out_index, dst, in_index)] of `diagram`, opening every
    sub-diagram for which expand(sub) is true."""
    nodes, edges = {}, []

    def walk(d, prefix, cluster):
        for sub in d.GetSystems():
            path = f"{prefix}{sub.get_name()}"
            if _is_diagram(sub) and expand(sub):
                walk(sub, path + "/", "controller" if sub.get_name().startswith("controller") else cluster)
            else:
                nodes[id(sub)] = Node(sub, path, "controller" if sub.get_name().startswith("controller") else cluster)
        for (dst, in_index), (src, out_index) in d.connection_map().items():
            for s, so in _leaf_endpoints(src, int(out_index), True, expand):
                for t, ti in _leaf_endpoints(dst, int(in_index), False, expand):
                    edges.append((s, so, t, ti))

    walk(diagram, "", "plant")
    return nodes, edges


def _hidden(system) -> bool:
    name = system.get_name()
    return name.startswith("log_") or type(system).__name__ in ("SceneGraph", "MeshcatVisualizer")


def overview_graph(diagram):
    """(nodes, edges) of the curated overview: loggers, SceneGraph, and every block whose
    outputs reach only hidden blocks (diagnostics multiplexer and hold) left out."""
    nodes, edges = flatten(diagram, expand=lambda d: d.get_name().startswith("controller"))
    keep = {k for k, n in nodes.items() if not _hidden(n.system)}
    while True:
        consumers = {}
        for s, _, t, _ in edges:
            if id(s) in keep and id(t) in keep:
                consumers.setdefault(id(s), set()).add(id(t))
        # A block with outputs that feed nothing visible exists for logging only.
        orphans = {k for k in keep if nodes[k].system.num_output_ports() > 0 and k not in consumers
                   and nodes[k].system.num_input_ports() > 0}
        if not orphans:
            break
        keep -= orphans
    nodes = {k: n for k, n in sorted(nodes.items(), key=lambda kv: kv[1].path) if k in keep}
    edges = [e for e in edges if id(e[0]) in keep and id(e[2]) in keep]
    # The connection maps are unordered: sort so a re-render of the same diagram gives the
    # same DOT text (and no noise in a diff of diagrams/).
    paths = {id(n.system): n.path for n in nodes.values()}
    edges.sort(key=lambda e: (paths[id(e[0])], e[1], paths[id(e[2])], e[3]))
    return nodes, edges


def _node_label(node: Node, inputs: list[str], outputs: list[str]) -> str:
    system = node.system
    title = f"<B>{html.escape(system.get_name())}</B><BR/><FONT POINT-SIZE='9'>{html.escape(type(system).__name__)}</FONT>"
    rows = max(len(inputs), len(outputs), 1)
    cells = []
    for i in range(rows):
        left = inputs[i] if i < len(inputs) else None
        right = outputs[i] if i < len(outputs) else None
        lc = f'<TD PORT="u_{html.escape(left)}" ALIGN="LEFT">{html.escape(left)}</TD>' if left else "<TD></TD>"
        rc = f'<TD PORT="y_{html.escape(right)}" ALIGN="RIGHT">{html.escape(right)}</TD>' if right else "<TD></TD>"
        cells.append(f"<TR>{lc}{rc}</TR>")
    return (
        '<<TABLE BORDER="1" CELLBORDER="0" CELLSPACING="0" CELLPADDING="2">'
        f'<TR><TD COLSPAN="2" BGCOLOR="{_fill(node)}">{title}</TD></TR>' + "".join(cells) + "</TABLE>>"
    )


def _fill(node: Node) -> str:
    return "#dbe9f6" if node.cluster == "controller" else "#e3f1e0"


def overview_dot(diagram) -> str:
    """DOT text of the curated overview (see the module docstring)."""
    nodes, edges = overview_graph(diagram)
    ids = {k: f"n{i}" for i, k in enumerate(nodes)}
    used_in, used_out = {}, {}
    for s, so, t, ti in edges:
        used_out.setdefault(id(s), []).append(s.get_output_port(so).get_name())
        used_in.setdefault(id(t), []).append(t.get_input_port(ti).get_name())
    lines = [
        "digraph auvms_overview {",
        "rankdir=LR; newrank=true; nodesep=0.25; ranksep=0.6;",
        'node [shape=plaintext, fontname="Helvetica", fontsize=11];',
        'edge [fontname="Helvetica", fontsize=9, color="#444444"];',
        f'label="{html.escape(diagram.get_name())}: overview (loggers and unused ports hidden; '
        'diagram.svg is the full graph)"; labelloc=t; fontname="Helvetica";',
    ]
    for cluster, label in (("controller", _CONTROLLER_LABEL), ("plant", _PLANT_LABEL)):
        members = [k for k, n in nodes.items() if n.cluster == cluster]
        if not members:
            continue
        lines.append(f'subgraph cluster_{cluster} {{ label="{label}"; style=rounded; color="#888888";')
        for k in members:
            ins = list(dict.fromkeys(used_in.get(k, [])))
            outs = list(dict.fromkeys(used_out.get(k, [])))
            lines.append(f"{ids[k]} [label={_node_label(nodes[k], ins, outs)}];")
        lines.append("}")
    for s, so, t, ti in edges:
        src, dst = nodes[id(s)], nodes[id(t)]
        out_name = s.get_output_port(so).get_name()
        in_name = t.get_input_port(ti).get_name()
        # The controller sits above the plant, as in Fig. 6: edges between the two clusters
        # do not rank one after the other. Measurements and the plant's state fed back
        # (to the sensors, thrusters, friction and water) are drawn dashed, the loop's
        # return path.
        crossing = src.cluster != dst.cluster
        back = (src.cluster == "plant" and dst.cluster == "controller") or out_name == "state"
        style = ""
        if back:
            style = ', constraint=false, color="#1f77b4", style=dashed'
        elif crossing:
            style = ', constraint=false, color="#b2182b", penwidth=1.5'
        lines.append(f'{ids[id(s)]}:"y_{out_name}":e -> {ids[id(t)]}:"u_{in_name}":w [tooltip="{out_name} -> {in_name}"{style}];')
    lines.append("}")
    return "\n".join(lines) + "\n"


# Drake's graph names each system by its process-wide system id (digraph _N, clusterNdiagram,
# clustersNin, sN, sNin, sNout), which depends on how many systems the process made before.
_DRAKE_ID = re.compile(r"(?m)(^digraph _|^subgraph clusters?|^s|-> s)(\d+)(?=[a-z]*[ :{])")


def _reproducible(drake_dot: str) -> str:
    """Drake's DOT text made the same for the same diagram in any process: the system ids
    renumbered 0, 1, ... in order of first appearance (the systems' order), and each run of
    edge lines sorted (Drake lists them in its connection map's order, keyed by pointer)."""
    numbers = {}
    text = _DRAKE_ID.sub(lambda m: m.group(1) + str(numbers.setdefault(m.group(2), len(numbers))), drake_dot)
    lines, run = [], []
    for line in text.split("\n"):
        if " -> " in line:
            run.append(line)
            continue
        lines += sorted(run) + [line]
        run = []
    return "\n".join(lines + sorted(run))


def full_dot(diagram) -> str:
    """Drake's own graph of every system and port (two levels: sub-diagrams opened)."""
    return _reproducible(diagram.GetGraphvizString(max_depth=2, options={"plant/split": "I/O"}))


def controller_dot(controller_diagram) -> str:
    """Drake's graph of the controller sub-diagram alone."""
    return _reproducible(controller_diagram.GetGraphvizString(max_depth=1))


def render_graphs(diagram, directory, controller_diagram=None) -> tuple[list[pathlib.Path], bool]:
    """Writes diagram.dot (full), overview.dot and, for a controller made of blocks,
    controller.dot into `directory`, each with an SVG beside it when Graphviz's `dot` is
    installed. Returns (files written, whether the SVGs could be made)."""
    directory = pathlib.Path(directory)
    texts = {"diagram": full_dot(diagram), "overview": overview_dot(diagram)}
    if controller_diagram is not None and _is_diagram(controller_diagram):
        texts["controller"] = controller_dot(controller_diagram)
    written = []
    for name, text in texts.items():
        path = directory / f"{name}.dot"
        path.write_text(text)
        written.append(path)
    has_dot = shutil.which("dot") is not None
    if has_dot:
        for name in texts:
            svg = directory / f"{name}.svg"
            subprocess.run(["dot", "-Tsvg", str(directory / f"{name}.dot"), "-o", str(svg)], check=True, capture_output=True)
            written.append(svg)
    return written, has_dot


__all__ = ["GRAPHVIZ_HINT", "flatten", "overview_graph", "overview_dot", "full_dot", "controller_dot", "render_graphs"]
