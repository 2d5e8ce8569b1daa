"""Particle frames as XDMF 3 + HDF5, readable by ParaView, meshio and h5py.

Each frame is a group `/frame_NNNNNN` in `fields.h5` (position, velocity, pressure, density,
kind), written and closed before the XDMF index is rewritten atomically, so a run stopped at any
point leaves a valid pair of files up to its last frame.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from ..state import ParticleState
from .atomic import write_text_atomic
from ..core import Checkpointed

KIND_FLUID = 0
KIND_DUMMY = 1


def drop_frames_after(h5_path: Path, keep: int) -> None:
    """Delete the frames a resumed run will write again (index >= keep)."""
    with h5py.File(h5_path, "a") as h5:
        for name in [k for k in h5 if k.startswith("frame_") and int(k[6:]) >= keep]:
            del h5[name]


class ParticleFieldWriter(Checkpointed):
    """`resume=True` keeps the file; `reopen` (after a checkpoint restored `times`) drops later frames."""

    CHECKPOINT_FIELDS = ('times', 'n')

    def __init__(self, directory: Path, stem: str = "fields", resume: bool = False):
        self.h5_path = directory / f"{stem}.h5"
        self.xdmf_path = directory / f"{stem}.xdmf"
        self.times: list[float] = []
        self.n = 0                       # the first frame's particle count (its connectivity is shared)
        self.counts: list[int] = []      # each frame's (splitting and merging change it)
        if resume:
            return
        with h5py.File(self.h5_path, "w") as h5:
            h5.attrs["description"] = "wcsph-spim particle frames; SI units; kind 0 fluid, 1 dummy (wall/body)"

    def write_frame(self, t_s: float, state: ParticleState) -> None:
        k = len(self.times)
        n = state.n
        if k == 0:
            self.n = n
        kind = np.full(n, KIND_DUMMY, np.int8)
        kind[: state.n_fluid] = KIND_FLUID
        with h5py.File(self.h5_path, "a") as h5:
            if k == 0:
                h5.create_dataset("connectivity", data=np.arange(n, dtype=np.int64).reshape(n, 1))
            g = h5.create_group(f"frame_{k:06d}")
            g.attrs["time_s"] = t_s
            if n != self.n:                 # another count than the first frame's: its own connectivity
                g.create_dataset("connectivity", data=np.arange(n, dtype=np.int64).reshape(n, 1))
            g.create_dataset("position_m", data=np.column_stack([state.x, state.y, np.zeros(n)]))
            g.create_dataset("velocity_m_per_s", data=np.column_stack([state.vx, state.vy, np.zeros(n)]))
            g.create_dataset("pressure_Pa", data=state.p)
            g.create_dataset("density_kg_per_m3", data=state.rho)
            g.create_dataset("kind", data=kind)
            g.create_dataset("particle_id", data=state.ident)
            g.create_dataset("smoothing_length_m", data=state.h)
        self.times.append(t_s)
        self.counts.append(n)
        self._write_index()

    def reopen(self) -> None:
        drop_frames_after(self.h5_path, len(self.times))
        with h5py.File(self.h5_path, "r") as h5:
            self.counts = [int(h5[f"frame_{k:06d}/pressure_Pa"].shape[0]) for k in range(len(self.times))]
        self._write_index()

    def _write_index(self) -> None:
        h5name = self.h5_path.name
        grids = []
        for k, (t, n) in enumerate(zip(self.times, self.counts)):
            frame = f"{h5name}:/frame_{k:06d}"
            connectivity = f"{h5name}:/connectivity" if n == self.n else f"{frame}/connectivity"
            grids.append(f"""      <Grid Name="frame_{k:06d}" GridType="Uniform">
        <Time Value="{t:.12g}"/>
        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1">
          <DataItem DataType="Int" Precision="8" Dimensions="{n} 1" Format="HDF">{connectivity}</DataItem>
        </Topology>
        <Geometry GeometryType="XYZ">
          <DataItem DataType="Float" Precision="8" Dimensions="{n} 3" Format="HDF">{frame}/position_m</DataItem>
        </Geometry>
{self._attr("position_m", "Vector", f"{n} 3", f"{frame}/position_m")}
{self._attr("velocity_m_per_s", "Vector", f"{n} 3", f"{frame}/velocity_m_per_s")}
{self._attr("pressure_Pa", "Scalar", f"{n}", f"{frame}/pressure_Pa")}
{self._attr("density_kg_per_m3", "Scalar", f"{n}", f"{frame}/density_kg_per_m3")}
{self._attr("kind", "Scalar", f"{n}", f"{frame}/kind", dtype="Int", precision=1)}
{self._attr("particle_id", "Scalar", f"{n}", f"{frame}/particle_id", dtype="Int", precision=8)}
{self._attr("smoothing_length_m", "Scalar", f"{n}", f"{frame}/smoothing_length_m")}
      </Grid>""")
        text = ("<?xml version=\"1.0\"?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
                "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
                + "\n".join(grids) + "\n    </Grid>\n  </Domain>\n</Xdmf>\n")
        write_text_atomic(self.xdmf_path, text)

    @staticmethod
    def _attr(name: str, kind: str, dims: str, ref: str, dtype: str = "Float", precision: int = 8) -> str:
        return (f"        <Attribute Name=\"{name}\" AttributeType=\"{kind}\" Center=\"Node\">\n"
                f"          <DataItem DataType=\"{dtype}\" Precision=\"{precision}\" Dimensions=\"{dims}\" "
                f"Format=\"HDF\">{ref}</DataItem>\n        </Attribute>")
