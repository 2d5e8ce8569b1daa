"""Field snapshots of a run, off-screen with pyvista (like the paper's figures 6 and 11).

The fluid particles coloured by pressure [MPa] (their cloud's edge is the free surface), wall and
body dummies in grey, and every elastic solid as its deformed mesh coloured by von Mises stress
[MPa]; the frame nearest each requested time is drawn. `animate` writes all frames as a GIF with one
colour range for the whole sequence.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

UNIT_S = {"s": 1.0, "ms": 1e-3, "us": 1e-6}


def parse_times(text: str) -> list[float]:
    """'1.0ms,2ms,0.5e-3s' -> seconds; every value needs its unit (s, ms, us)."""
    out = []
    for item in (v.strip() for v in text.split(",")):
        m = re.fullmatch(r"([-+0-9.eE]+)\s*(s|ms|us)", item)
        if m is None:
            raise ValueError(f"{item!r}: give a time with its unit, e.g. 1.5ms, 2e-3s or 800us")
        out.append(float(m.group(1)) * UNIT_S[m.group(2)])
    return out


@dataclass
class Frames:
    """Frame times of one field file and the way to read a frame's arrays."""

    path: Path
    times_s: np.ndarray

    @classmethod
    def open(cls, path: Path) -> "Frames":
        with h5py.File(path, "r") as h5:
            names = sorted(k for k in h5 if k.startswith("frame_"))
            times = np.array([h5[k].attrs["time_s"] for k in names])
        return cls(path, times)

    def nearest(self, t_s: float) -> int:
        return int(np.argmin(np.abs(self.times_s - t_s)))

    def read(self, index: int, names: tuple[str, ...]) -> dict[str, np.ndarray]:
        with h5py.File(self.path, "r") as h5:
            g = h5[f"frame_{index:06d}"]
            out = {n: g[n][()] for n in names}
            if "mesh" in h5:
                out["triangles"] = h5["mesh/triangles"][()]
            return out


def _solid_files(run_dir: Path) -> list[Path]:
    return sorted(p for p in run_dir.glob("solid*.h5"))


def default_region(run_dir: Path, frames: Frames | None) -> tuple[float, float, float, float]:
    """Around the elastic solids if there are any (where they start and end, plus a third of their
    span around), else the whole particle cloud."""
    solids = _solid_files(run_dir)
    if solids:
        with h5py.File(solids[0], "r") as h5:
            names = sorted(k for k in h5 if k.startswith("frame_"))
            xy = np.vstack([h5["mesh/reference_position_m"][()][:, :2]]
                           + [h5[f"{n}/position_m"][()][:, :2] for n in names[-1:]])
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        pad = float(np.max(hi - lo)) / 3.0
        return lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad
    xy = frames.read(0, ("position_m",))["position_m"]
    return float(xy[:, 0].min()), float(xy[:, 0].max()), float(xy[:, 1].min()), float(xy[:, 1].max())


class SnapshotRenderer:
    """Draws frames of one run; one pressure and one stress range for all frames it draws."""

    def __init__(self, run_dir: Path, size_px: tuple[int, int] = (1200, 800),
                 region: tuple[float, float, float, float] | None = None):
        import pyvista as pv
        import vtk

        vtk.vtkObject.GlobalWarningDisplayOff()   # no X server here: VTK falls back to off-screen, says so
        pv.OFF_SCREEN = True
        self.pv = pv
        self.run_dir, self.size = run_dir, size_px
        fluid = run_dir / "fields.h5"
        self.fluid = Frames.open(fluid) if fluid.is_file() else None
        self.solids = [Frames.open(p) for p in _solid_files(run_dir)]
        if self.fluid is None and not self.solids:
            raise FileNotFoundError(f"{run_dir}: no fields.h5 or solid*.h5 (was output.field_interval_s null?)")
        self.times_s = (self.fluid or self.solids[0]).times_s
        self.region = region or default_region(run_dir, self.fluid)
        self.pressure_MPa = self._range(self.fluid, "pressure_Pa", fluid_only=True)
        self.stress_MPa = self._range(self.solids[0], "von_mises_Pa") if self.solids else None

    def _range(self, frames: Frames, name: str, fluid_only: bool = False) -> tuple[float, float]:
        """1st-99th percentile of the values inside the region over all frames, in MPa."""
        if frames is None:
            return (0.0, 1.0)
        x0, x1, y0, y1 = self.region
        lo, hi = [], []
        for k in range(frames.times_s.size):
            f = frames.read(k, (name, "position_m") + (("kind",) if fluid_only else ()))
            xy = f["position_m"]
            keep = (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
            if fluid_only:
                keep &= f["kind"] == 0
            v = f[name][keep] * 1e-6
            if v.size:
                lo.append(np.percentile(v, 1))
                hi.append(np.percentile(v, 99))
        if not lo:
            return (0.0, 1.0)
        a, b = float(min(lo)), float(max(hi))
        return (a, b if b > a else a + 1e-6)

    def render(self, index: int):
        """The image (height x width x 3, uint8) of frame `index`."""
        pv = self.pv
        x0, x1, y0, y1 = self.region
        p = pv.Plotter(off_screen=True, window_size=list(self.size))
        p.set_background("white")
        t = self.times_s[index]
        if self.fluid is not None:
            f = self.fluid.read(self.fluid.nearest(t), ("position_m", "pressure_Pa", "kind"))
            xy = f["position_m"]
            inside = (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
            fluid, dummy = inside & (f["kind"] == 0), inside & (f["kind"] == 1)
            if fluid.any():
                cloud = pv.PolyData(xy[fluid])
                cloud["pressure [MPa]"] = f["pressure_Pa"][fluid] * 1e-6
                p.add_mesh(cloud, scalars="pressure [MPa]", cmap="viridis", clim=self.pressure_MPa, point_size=3,
                           scalar_bar_args={"title": "fluid pressure [MPa]", "color": "black",
                                            "position_x": 0.55, "position_y": 0.03, "width": 0.4})
            if dummy.any():
                p.add_mesh(pv.PolyData(xy[dummy]), color="#9a9a9a", point_size=3)
        for frames in self.solids:
            s = frames.read(frames.nearest(t), ("position_m", "von_mises_Pa"))
            tri = s["triangles"]
            faces = np.hstack([np.full((len(tri), 1), 3), tri]).ravel()
            mesh = pv.PolyData(s["position_m"] + np.array([0.0, 0.0, 1e-6]), faces)
            mesh["von Mises [MPa]"] = s["von_mises_Pa"] * 1e-6
            p.add_mesh(mesh, scalars="von Mises [MPa]", cmap="inferno", clim=self.stress_MPa,
                       scalar_bar_args={"title": "solid von Mises stress [MPa]", "color": "black",
                                        "position_x": 0.05, "position_y": 0.03, "width": 0.4})
        p.add_text(f"{self.run_dir.name}   t = {t * 1e3:.4g} ms", font_size=11, color="black", position="upper_left")
        p.view_xy()
        p.camera.focal_point = (0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0)
        p.camera.position = (0.5 * (x0 + x1), 0.5 * (y0 + y1), 10.0 * max(x1 - x0, y1 - y0))
        p.camera.parallel_projection = True
        aspect = self.size[0] / self.size[1]
        p.camera.parallel_scale = 0.5 * max(1.25 * (y1 - y0), (x1 - x0) / aspect)   # room for the bars below
        image = p.screenshot(return_img=True)
        p.close()
        return image

    def snapshot(self, t_s: float, out: Path) -> tuple[Path, float]:
        """PNG of the frame nearest t_s; returns the path and the frame's time."""
        from PIL import Image

        k = int(np.argmin(np.abs(self.times_s - t_s)))
        out.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(self.render(k)).save(out)
        return out, float(self.times_s[k])

    def animate(self, out: Path, frame_ms: int = 300) -> Path:
        """GIF of every frame in order (Pillow, already a matplotlib dependency)."""
        from PIL import Image

        images = [Image.fromarray(self.render(k)) for k in range(self.times_s.size)]
        out.parent.mkdir(parents=True, exist_ok=True)
        images[0].save(out, save_all=True, append_images=images[1:], duration=frame_ms, loop=0)
        return out
