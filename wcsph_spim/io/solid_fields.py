"""Solid frames as XDMF 3 + HDF5: the reference triangle mesh once, then per frame the
displacement, velocity and von Mises stress at the nodes (and the deformed geometry), each frame
closed before the index is rewritten atomically."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from .atomic import write_text_atomic
from .fields import drop_frames_after
from ..core import Checkpointed


class SolidFieldWriter(Checkpointed):
    CHECKPOINT_FIELDS = ('times',)

    def __init__(self, directory: Path, nodes: np.ndarray, triangles: np.ndarray, stem: str = "solid",
                 resume: bool = False):
        self.h5_path = directory / f"{stem}.h5"
        self.xdmf_path = directory / f"{stem}.xdmf"
        self.n_nodes = len(nodes)
        self.n_cells = len(triangles)
        self.times: list[float] = []
        if resume:
            return
        with h5py.File(self.h5_path, "w") as h5:
            h5.attrs["description"] = "wcsph-spim solid frames; SI units; reference mesh in /mesh"
            h5.create_dataset("mesh/reference_position_m", data=np.column_stack([nodes, np.zeros(len(nodes))]))
            h5.create_dataset("mesh/triangles", data=triangles.astype(np.int64))

    def write_frame(self, t_s: float, solid) -> None:
        """`solid` gives its nodal fields (ElasticSolid.frame_fields): 2D vectors written as 3D, a
        scalar as it is."""
        k = len(self.times)
        zeros = np.zeros((self.n_nodes, 1))
        with h5py.File(self.h5_path, "a") as h5:
            g = h5.create_group(f"frame_{k:06d}")
            g.attrs["time_s"] = t_s
            for name, values in solid.frame_fields().items():
                g.create_dataset(name, data=np.hstack([values, zeros]) if values.ndim == 2 else values)
        self.times.append(t_s)
        self._write_index()

    def reopen(self) -> None:
        drop_frames_after(self.h5_path, len(self.times))
        self._write_index()

    def _write_index(self) -> None:
        h5 = self.h5_path.name
        n, m = self.n_nodes, self.n_cells
        grids = []
        for k, t in enumerate(self.times):
            f = f"{h5}:/frame_{k:06d}"
            attrs = "".join(
                f"""        <Attribute Name="{name}" AttributeType="{kind}" Center="Node">
          <DataItem DataType="Float" Precision="8" Dimensions="{dims}" Format="HDF">{f}/{name}</DataItem>
        </Attribute>
""" for name, kind, dims in (("displacement_m", "Vector", f"{n} 3"), ("velocity_m_per_s", "Vector", f"{n} 3"),
                             ("von_mises_Pa", "Scalar", f"{n}")))
            grids.append(f"""      <Grid Name="frame_{k:06d}" GridType="Uniform">
        <Time Value="{t:.12g}"/>
        <Topology TopologyType="Triangle" NumberOfElements="{m}">
          <DataItem DataType="Int" Precision="8" Dimensions="{m} 3" Format="HDF">{h5}:/mesh/triangles</DataItem>
        </Topology>
        <Geometry GeometryType="XYZ">
          <DataItem DataType="Float" Precision="8" Dimensions="{n} 3" Format="HDF">{f}/position_m</DataItem>
        </Geometry>
{attrs}      </Grid>""")
        text = ("<?xml version=\"1.0\"?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
                "    <Grid Name=\"solid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
                + "\n".join(grids) + "\n    </Grid>\n  </Domain>\n</Xdmf>\n")
        write_text_atomic(self.xdmf_path, text)
