"""Fig. 1: the box, dense and expanded, for both readings of the paper's height."""

from edmd.geometry import area_fraction, box_size, lattice_positions
from edmd.model import RunSpec
from edmd.plots import save
from edmd.plots.box import box_figure
from script_common import redirect_output

redirect_output(snakemake)
box = snakemake.params.box


def state(reading, phi):
    # Not validated: phi = 1 (the jammed packing) is drawn, never simulated.
    spec = RunSpec(geometry=reading, lx=box["lx"], ly=box["ly"], phi=phi)
    width, height = box_size(spec)
    positions = lattice_positions(spec.lx, spec.ly, phi, reading, height)
    return dict(phi=phi, positions=positions, width=width, height=height,
                area_fraction=area_fraction(len(positions), width, height))


panels = [dict(reading=reading, lx=box["lx"], ly=box["ly"],
               dense=state(reading, box["phi_dense"]),
               expanded=state(reading, box["phi_expanded"]))
          for reading in ("tight", "literal")]
save(box_figure(panels), snakemake.output)
