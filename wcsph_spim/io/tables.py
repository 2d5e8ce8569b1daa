"""Numeric tables of a case (reference curves, velocity histories): CSV with '#' comment lines."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def read_reference_csv(path: Path) -> np.ndarray:
    """Numeric rows of a reference CSV; '#' comment lines and a non-numeric header are skipped."""
    rows = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            try:
                rows.append([float(v) for v in text.split(",")])
            except ValueError:
                if rows:
                    raise ValueError(f"{path}: non-numeric row after data: {text!r}") from None
    if not rows:
        raise ValueError(f"{path}: no numeric rows")
    return np.array(rows)
