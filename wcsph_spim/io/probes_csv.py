"""Probe histories as CSV: `time_s` then `<probe>_<quantity>_<unit>` columns, one row a sample,
flushed row by row so an interrupted run keeps every sample it took."""

from __future__ import annotations

from pathlib import Path
from ..core import Checkpointed


class ProbeCSV(Checkpointed):
    """`resume=True` keeps the file: `start` checks its header, `reopen` (after a checkpoint has
    restored `rows`) cuts it back to those rows and appends from there."""

    CHECKPOINT_FIELDS = ('rows',)

    def __init__(self, path: Path, resume: bool = False):
        self.path = path
        self._fh = None
        self.rows = 0
        self.resume = resume

    def start(self, columns: list[str]) -> None:
        if self.resume:
            with open(self.path, encoding="utf-8") as fh:
                header = fh.readline().strip().split(",")
            if header != columns:
                raise ValueError(f"{self.path}: its columns {header} are not this case's {columns}")
            return
        self._fh = open(self.path, "w", encoding="utf-8", newline="")
        self._fh.write(",".join(columns) + "\n")
        self._fh.flush()

    def reopen(self) -> None:
        with open(self.path, encoding="utf-8") as fh:
            lines = fh.readlines()[: 1 + self.rows]
        if len(lines) < 1 + self.rows:
            raise ValueError(f"{self.path}: {len(lines) - 1} rows, the checkpoint expects {self.rows}")
        with open(self.path, "w", encoding="utf-8", newline="") as fh:
            fh.writelines(lines)
        self._fh = open(self.path, "a", encoding="utf-8", newline="")

    def write(self, row: list[float]) -> None:
        self._fh.write(",".join(f"{v:.10g}" for v in row) + "\n")
        self._fh.flush()
        self.rows += 1

    def close(self) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None


def read_probe_csv(path: Path):
    """Probe CSV -> dict column -> numpy array."""
    import numpy as np

    with open(path, encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}
