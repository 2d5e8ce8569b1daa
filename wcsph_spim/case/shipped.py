"""The cases and reference data shipped inside the package (a wheel works as a checkout does).

`wcsph_spim/cases/*.yaml` name their reference curves as `../reference/<file>.csv`, which resolves
inside the installed package too; in a checkout `cases/` and `reference/` at the top are links to
these folders.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path


def shipped_cases_dir() -> Path:
    """The folder of the shipped case files."""
    return Path(str(files("wcsph_spim") / "cases"))


def shipped_case_names() -> list[str]:
    return sorted(p.stem for p in shipped_cases_dir().glob("*.yaml"))


def locate_case(path: Path) -> Path:
    """`path` if it exists; else the shipped case it names (`scolan_wedge` or `cases/scolan_wedge.yaml`
    from any folder); else `path` unchanged, for the loader to report as missing."""
    if path.exists():
        return path
    name = path.name if path.suffix in (".yaml", ".yml") else path.name + ".yaml"
    shipped = shipped_cases_dir() / name
    return shipped if shipped.is_file() else path
