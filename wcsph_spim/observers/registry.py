"""The registry of probe kinds: each family module registers, beside its observers, the builder of
each probe kind (schema class) it serves. `build_probes` asks the registry for every probe the case
declares; a kind nobody registered is an error, never a silent skip."""

from __future__ import annotations

from typing import Callable

BUILDERS: dict[type, Callable] = {}     # probe schema class -> builder(scene, [probes of that kind]) -> observers


def builds(*kinds: type):
    """Register a builder for these probe schema classes: called once with all of a case's probes of
    the kind (in case order), so a family can batch them (pressure points in one kernel call)."""
    def register(builder: Callable) -> Callable:
        for kind in kinds:
            if kind in BUILDERS:
                raise RuntimeError(f"two builders for probe kind {kind.__name__}")
            BUILDERS[kind] = builder
        return builder
    return register
