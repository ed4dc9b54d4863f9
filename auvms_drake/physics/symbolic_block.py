"""Turns a pure physics function into a C++ Drake block with named ports.

The force laws in this package are written once, with numpy operations, so the same
function runs on floats (tests, post-processing) and on pydrake symbolic Expressions. From
the symbolic form Drake builds a `SymbolicVectorSystem`, evaluated in C++ at every
integrator stage at ~2 us instead of the ~10-30 us of a Python LeafSystem. The wrapper
diagram gives the block named input and output ports, as Drake's own systems have.
"""

from __future__ import annotations

import numpy as np
from pydrake.symbolic import Expression, Variable
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer, SymbolicVectorSystem


def symbolic_block(name, inputs, output_name, function, uses_time=False):
    """A Diagram named `name` computing output = function(t, *inputs) in C++.

    inputs: list of (port name, size) or (port name, size, indices); function receives
    numpy object arrays of symbolic variables (and the time variable first when
    uses_time) and returns a sequence of Expressions. With indices, the port still takes
    the whole vector but the function sees only those entries, picked by a C++
    MatrixGain: the SymbolicVectorSystem builds a variable environment at every
    evaluation, so each variable it does not need costs time at every integrator stage.
    Returns the Diagram; its ports carry the given names.
    """
    t = Variable("t")
    inputs = [(entry[0], entry[1], list(entry[2]) if len(entry) > 2 else None) for entry in inputs]
    seen = [(port, len(indices) if indices is not None else size) for port, size, indices in inputs]
    variables = [[Variable(f"{port}[{i}]") for i in range(size)] for port, size in seen]
    # Expressions (not bare Variables) so numpy's ufuncs dispatch to symbolic sin, cos, ...
    symbols = [np.array([Expression(v) for v in vs]) for vs in variables]
    args = ([t] if uses_time else []) + symbols
    # numpy checks the FPU flags after dispatching sin/cos/tanh to pydrake on object arrays
    # and reports a spurious "invalid value"; nothing numeric happens at build time.
    with np.errstate(invalid="ignore"):
        outputs = [np.asarray(e).item() if np.ndim(e) == 0 else e for e in function(*args)]
    flat_inputs = [v for vs in variables for v in vs]
    # A SymbolicVectorSystem without state aborts in DoCalcTimeDerivatives (drake 1.51:
    # "dynamics_.size() > 0"), which every continuous step calls; one constant dummy
    # state (derivative 0) avoids that and never changes the output.
    dummy = Variable(f"{name}_unused_state")
    kwargs = {"input": flat_inputs, "output": outputs, "state": [dummy], "dynamics": [0.0 * dummy]}
    if uses_time:
        kwargs["time"] = t
    system = SymbolicVectorSystem(**kwargs)
    system.set_name(f"{name}_law")
    builder = DiagramBuilder()
    builder.AddSystem(system)
    sinks = [system.get_input_port(0)]
    if len(inputs) > 1:
        mux = builder.AddSystem(Multiplexer([size for _, size in seen]))
        mux.set_name(f"{name}_inputs")
        builder.Connect(mux.get_output_port(0), system.get_input_port(0))
        sinks = [mux.get_input_port(i) for i in range(len(inputs))]
    for sink, (port, size, indices) in zip(sinks, inputs):
        if indices is None:
            builder.ExportInput(sink, port)
            continue
        pick = builder.AddSystem(MatrixGain(np.eye(size)[indices]))
        pick.set_name(f"{name}_picks_{port}")
        builder.Connect(pick.get_output_port(), sink)
        builder.ExportInput(pick.get_input_port(), port)
    builder.ExportOutput(system.get_output_port(0), output_name)
    diagram = builder.Build()
    diagram.set_name(name)
    return diagram
