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
        # Left to right as in Fig. 6: the controller, its commands (red), the AUVMS in water.
        # Measurements and the plant's state fed back (to the sensors, thrusters, friction
        # and water) are drawn dashed, the loop's return path, and do not rank.
        crossing = src.cluster != dst.cluster
        back = (src.cluster == "plant" and dst.cluster == "controller") or out_name == "state"
        style = ""
        if back:
            style = ', constraint=false, color="#1f77b4", style=dashed'
        elif crossing:  # ranked: the plant's blocks come after the controller's, as in Fig. 6
            style = ', color="#b2182b", penwidth=1.5'
        # A return edge leaves and enters its ports on whichever side is nearer (no compass
        # point): pinned to the east and west sides it would loop around the whole figure.
        tail, head = (f'"y_{out_name}"', f'"u_{in_name}"') if back else (f'"y_{out_name}":e', f'"u_{in_name}":w')
        lines.append(f'{ids[id(s)]}:{tail} -> {ids[id(t)]}:{head} [tooltip="{out_name} -> {in_name}"{style}];')
    lines.append(_LEGEND)
    lines.append("}")
    return "\n".join(lines) + "\n"


# The overview's key to its edge styles, a node of its own below the clusters.
_LEGEND = (
    'legend [label=<<TABLE BORDER="1" CELLBORDER="0" CELLSPACING="0" CELLPADDING="3" COLOR="#888888">'
    '<TR><TD COLSPAN="2"><B>edges</B></TD></TR>'
    '<TR><TD><FONT COLOR="#444444">&#9472;&#9472;&#9472;</FONT></TD><TD ALIGN="LEFT">a signal within the controller or within the AUVMS</TD></TR>'
    '<TR><TD><FONT COLOR="#b2182b"><B>&#9473;&#9473;&#9473;</B></FONT></TD><TD ALIGN="LEFT">a command, controller to AUVMS</TD></TR>'
    '<TR><TD><FONT COLOR="#1f77b4">- - -</FONT></TD><TD ALIGN="LEFT">fed back: measurements to the controller, the state to the effects</TD></TR>'
    '<TR><TD COLSPAN="2" ALIGN="LEFT"><FONT POINT-SIZE="9">blocks: green, the AUVMS in water; blue, the controller</FONT></TD></TR>'
    '</TABLE>>];'
)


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


def _stacked_label(name, kind, inputs, outputs, fill) -> str:
    """A block for a top-to-bottom graph: its wired inputs along the top, its name, its
    wired outputs along the bottom (the edges enter from above and leave below)."""
    def row(ports, prefix):
        if not ports:
            return ""
        cells = "".join(f'<TD PORT="{prefix}_{html.escape(p)}">{html.escape(p)}</TD>' for p in ports)
        return f'<TR><TD><TABLE BORDER="0" CELLBORDER="0" CELLSPACING="3" CELLPADDING="1"><TR>{cells}</TR></TABLE></TD></TR>'

    title = f"<B>{html.escape(name)}</B><BR/><FONT POINT-SIZE='9'>{html.escape(kind)}</FONT>"
    return ('<<TABLE BORDER="1" CELLBORDER="0" CELLSPACING="0" CELLPADDING="2">' + row(inputs, "u")
            + f'<TR><TD BGCOLOR="{fill}">{title}</TD></TR>' + row(outputs, "y") + "</TABLE>>")


def controller_dot(controller_diagram) -> str:
    """The controller sub-diagram on its own, top to bottom: its inputs (the measurements)
    above, each block with the ports that are wired, its outputs (the commands and the
    diagnostics) below. Drake's own graph of it is one row of blocks, about 5:1 wide; this
    one is closer to square, readable at normal zoom."""
    nodes, edges = flatten(controller_diagram, expand=lambda d: False)
    order = sorted(nodes, key=lambda k: nodes[k].path)
    ids = {k: f"n{i}" for i, k in enumerate(order)}
    used_in, used_out = {}, {}
    for s, so, t, ti in edges:
        used_out.setdefault(id(s), []).append(s.get_output_port(so).get_name())
        used_in.setdefault(id(t), []).append(t.get_input_port(ti).get_name())
    inputs = [controller_diagram.get_input_port(i).get_name() for i in range(controller_diagram.num_input_ports())]
    outputs = [controller_diagram.get_output_port(i).get_name() for i in range(controller_diagram.num_output_ports())]
    for i in range(len(inputs)):  # ports fed from outside count as wired
        for system, index in controller_diagram.GetInputPortLocators(InputPortIndex(i)):
            used_in.setdefault(id(system), []).append(system.get_input_port(int(index)).get_name())
    for i in range(len(outputs)):
        system, index = controller_diagram.get_output_port_locator(OutputPortIndex(i))
        used_out.setdefault(id(system), []).append(system.get_output_port(int(index)).get_name())
    lines = [
        f"digraph {re.sub(r'[^A-Za-z0-9_]', '_', controller_diagram.get_name())} {{",
        "rankdir=TB; nodesep=0.3; ranksep=0.45;",
        'node [shape=plaintext, fontname="Helvetica", fontsize=11];',
        'edge [fontname="Helvetica", fontsize=9, color="#444444"];',
        f'label="{html.escape(controller_diagram.get_name())}: the controller sub-diagram (every block sampled at the '
        'control period)"; labelloc=t; fontname="Helvetica";',
        "inputs [label=" + _stacked_label("inputs", "the measured state", [], inputs, "#eeeeee") + "];",
        "outputs [label=" + _stacked_label("outputs", "to the AUVMS and the logs", outputs, [], "#eeeeee") + "];",
        "{ rank=source; inputs; }", "{ rank=sink; outputs; }",
    ]
    for k in order:
        system = nodes[k].system
        lines.append(f"{ids[k]} [label=" + _stacked_label(system.get_name(), type(system).__name__,
                                                          list(dict.fromkeys(used_in.get(k, []))),
                                                          list(dict.fromkeys(used_out.get(k, []))), "#dbe9f6") + "];")
    edge_lines = []
    for i, name in enumerate(inputs):
        for system, index in controller_diagram.GetInputPortLocators(InputPortIndex(i)):
            edge_lines.append(f'inputs:"y_{name}":s -> {ids[id(system)]}:"u_{system.get_input_port(int(index)).get_name()}":n '
                              '[color="#1f77b4"];')
    for i, name in enumerate(outputs):
        system, index = controller_diagram.get_output_port_locator(OutputPortIndex(i))
        edge_lines.append(f'{ids[id(system)]}:"y_{system.get_output_port(int(index)).get_name()}":s -> outputs:"u_{name}":n '
                          '[color="#b2182b"];')
    for s, so, t, ti in edges:
        edge_lines.append(f'{ids[id(s)]}:"y_{s.get_output_port(so).get_name()}":s -> '
                          f'{ids[id(t)]}:"u_{t.get_input_port(ti).get_name()}":n;')
    # The connection map is unordered: sorted, the same diagram gives the same text.
    lines += sorted(edge_lines)
    lines.append("}")
    return "\n".join(lines) + "\n"


class GraphRendering:
    """Graphviz rendering the SVGs in the background; wait() gives (files written, whether the
    SVGs could be made) once every `dot` has finished."""

    def __init__(self, written, processes, has_dot):
        self.written, self.processes, self.has_dot = written, processes, has_dot

    def wait(self) -> tuple[list[pathlib.Path], bool]:
        for svg, process in self.processes:
            _, err = process.communicate()
            if process.returncode != 0:
                raise subprocess.CalledProcessError(process.returncode, process.args, stderr=err)
            self.written.append(svg)
        self.processes = []
        return self.written, self.has_dot


def start_graphs(diagram, directory, controller_diagram=None) -> GraphRendering:
    """Writes diagram.dot (full), overview.dot and, for a controller made of blocks,
    controller.dot into `directory`, and starts Graphviz's `dot` on each (when installed) for
    an SVG beside it, without waiting for it."""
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
    processes = []
    if has_dot:
        for name in texts:
            svg = directory / f"{name}.svg"
            processes.append((svg, subprocess.Popen(["dot", "-Tsvg", str(directory / f"{name}.dot"), "-o", str(svg)],
                                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE)))
    return GraphRendering(written, processes, has_dot)


def render_graphs(diagram, directory, controller_diagram=None) -> tuple[list[pathlib.Path], bool]:
    """start_graphs, waited for: (files written, whether the SVGs could be made)."""
    return start_graphs(diagram, directory, controller_diagram).wait()


__all__ = ["GRAPHVIZ_HINT", "flatten", "overview_graph", "overview_dot", "full_dot", "controller_dot", "render_graphs", "start_graphs", "GraphRendering"]
