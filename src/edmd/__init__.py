"""Event-driven molecular dynamics of hard disks with tangentially inelastic collisions.

Reproduces Taguchi & Takayasu (1995). Heavy modules load lazily so that light jobs stay light.
"""

__version__ = "0.1.0"


def simulate(spec, out=None, progress=None, initial=None):
    """Run one simulation described by a `RunSpec`; write `out` (HDF5) if given; return a
    `Run`. See `edmd.sim.runner.simulate`."""
    from edmd.sim.runner import simulate as _simulate

    return _simulate(spec, out=out, progress=progress, initial=initial)
