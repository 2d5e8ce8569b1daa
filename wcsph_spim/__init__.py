"""wcsph-spim: WCSPH water with ES-PIM elastic solids, coupled through dummy particles."""

import os as _os

# numba's threads do this package's parallel work; BLAS threads that a library call wakes (a dot
# product over 10^4 or more entries) stay spinning for a while and take the cores from numba's:
# case 3 with 8,330 solid nodes ran every numba kernel 2-20 x slower (BENCHMARKS.md). One BLAS
# thread unless the user asks otherwise: set here for a BLAS not yet loaded, and held by
# runner.blas_threads() around the time loop for one numpy loaded before this package.
for _name in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_name, "1")

__version__ = "0.1.0"

__all__ = ["load_case", "run", "open_run", "Run"]


def __getattr__(name):
    """The Python API (api.py), imported on first use: `import wcsph_spim` loads no numerics."""
    if name in __all__:
        import importlib

        # by name: the package's own modules import __version__ from here, and the API sits above them all
        return getattr(importlib.import_module(f"{__name__}.api"), name)
    raise AttributeError(f"module 'wcsph_spim' has no attribute {name!r}")
