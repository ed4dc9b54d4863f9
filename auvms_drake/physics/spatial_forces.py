"""One list of spatial forces for the plant from several sources (C++ multiplexer).

The plant has a single applied_spatial_force input; thrusters, disturbances and anything
else that makes ExternallyAppliedSpatialForce lists meet in Drake's C++
ExternallyAppliedSpatialForceMultiplexer, whose output goes to the plant (and, with water,
to the added-mass system through add_water(applied_spatial_force=...), so that it sees
every force).
"""

from __future__ import annotations

from pydrake.multibody.plant import ExternallyAppliedSpatialForceMultiplexer


def sum_spatial_forces(builder, ports, name="spatial_forces"):
    """The output port of the concatenation of `ports` (one port is returned as is)."""
    ports = list(ports)
    if not ports:
        raise ValueError("sum_spatial_forces needs at least one port")
    if len(ports) == 1:
        return ports[0]
    mux = builder.AddSystem(ExternallyAppliedSpatialForceMultiplexer(len(ports)))
    mux.set_name(name)
    for i, port in enumerate(ports):
        builder.Connect(port, mux.get_input_port(i))
    return mux.get_output_port()
