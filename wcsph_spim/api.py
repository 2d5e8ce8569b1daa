"""The Python API: what the command line does, for scripts and notebooks.

    import wcsph_spim as w
    case = w.load_case("zhao_wedge", set=["discretisation.dx_m=0.01"])
    run = w.run(case, out="runs/zhao_coarse")
    run.probes["body_force_y_N_per_m"].plot()          # a pandas DataFrame indexed by time_s
    later = w.open_run("runs/zhao_coarse")             # the same run read back from its folder

A case is a shipped case's name or a YAML file, with `--set`-style overrides; a run writes the
folder `wcsph-spim run` writes, and a `Run` reads that folder: probes, summary, errors, theory,
surface profiles and field frames.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from .case.loader import LoadedCase, load_case as _load_case
from .case.shipped import locate_case
from .errors import CaseError


def load_case(case: str | Path, set: Sequence[str] = ()) -> LoadedCase:   # noqa: A002 - the CLI's --set
    """A validated case: a YAML file, or the name of a shipped case (`wcsph-spim cases`), with
    overrides `dotted.path=value` as `--set` takes them. CaseError names the file, field and range."""
    return _load_case(locate_case(Path(case)), list(set))


def run(case: LoadedCase | str | Path, out: str | Path | None = None, overwrite: bool = False,
        progress: Callable[[float, int], None] | None = None) -> "Run":
    """Run a case into `out` (default runs/<case name>) and return the finished run. A folder that
    holds an earlier run is refused (CaseError) unless `overwrite`. A run a guard stopped is returned
    too: `Run.completed` is False and `Run.summary["cause"]` names why."""
    from .runner import run_case             # numba kernels load only when a run needs them

    loaded = case if isinstance(case, LoadedCase) else load_case(case)
    out_dir = Path(out) if out is not None else Path("runs") / loaded.case.name
    run_case(loaded, out_dir, progress=progress, overwrite=overwrite)
    return Run(out_dir)


def open_run(directory: str | Path) -> "Run":
    """A finished (or stopped) run read from its folder."""
    path = Path(directory)
    if not (path / "summary.json").is_file():
        raise CaseError(f"{path}: no summary.json: not the folder of a finished run")
    return Run(path)


@dataclass
class Run:
    """A run's folder, read on demand. Tables are pandas DataFrames indexed by `time_s` [s]."""

    directory: Path

    def __post_init__(self) -> None:
        self.directory = Path(self.directory)

    @property
    def summary(self) -> dict:
        """summary.json: status, cause, sizes, wall time, balances, errors, theory."""
        return json.loads((self.directory / "summary.json").read_text())

    @property
    def completed(self) -> bool:
        return self.summary["status"] == "completed"

    @property
    def case(self) -> LoadedCase:
        """The resolved case the run used (its case.yaml)."""
        return _load_case(self.directory / "case.yaml")

    @property
    def probes(self):
        """probes.csv: one column per probe quantity, units in the names."""
        return self._table("probes.csv")

    @property
    def errors(self):
        """The run's errors against its references and its theory, one row each (relative L2, peak
        value and time errors; columns as in summary.json)."""
        import pandas as pd

        return pd.DataFrame(self.summary["errors"])

    @property
    def theory(self):
        """theory.csv, the semi-analytical answer written beside the run; None for a case without one."""
        return self._table("theory.csv") if (self.directory / "theory.csv").is_file() else None

    def surface(self, name: str):
        """A surface profile's samples (surface_<name>.csv): each window's load pressure over time."""
        return self._table(f"surface_{name}.csv")

    @property
    def field_times(self) -> list[float]:
        """The times of the particle frames in fields.h5 [s]."""
        import h5py

        with h5py.File(self.directory / "fields.h5", "r") as h5:
            return [float(h5[k].attrs["time_s"]) for k in sorted(k for k in h5 if k.startswith("frame_"))]

    def field(self, index: int = -1):
        """One particle frame as a meshio.Mesh (vertex cells; point data pressure_Pa, velocity_m_per_s,
        density_kg_per_m3, kind 0 fluid / 1 dummy): `pyvista.wrap(run.field())` for a picture."""
        import h5py
        import meshio
        import numpy as np

        with h5py.File(self.directory / "fields.h5", "r") as h5:
            names = sorted(k for k in h5 if k.startswith("frame_"))
            if not names:
                raise CaseError(f"{self.directory}: fields.h5 holds no frame")
            frame = h5[names[index]]
            points = frame["position_m"][:]
            data = {k: frame[k][:] for k in frame if k not in ("position_m", "connectivity")}
        cells = [("vertex", np.arange(len(points)).reshape(-1, 1))]
        return meshio.Mesh(points, cells, point_data=data)

    def _table(self, name: str):
        import pandas as pd

        return pd.read_csv(self.directory / name, comment="#").set_index("time_s")
