"""Splitting and merging: the water keeps the spacing of the resolution map where it goes
(docs/NUMERICS-notes.md item 29; the operations themselves in `fluid/split_merge.py`).

Every `interval_steps` steps the time loop asks `SplitMerge.adapt`:
- a particle of spacing s where the map asks for s/2 or finer splits into four (one level a pass:
  water reaching a box two levels down splits twice, band after band);
- particles of spacing s whose whole merged support (2 h of spacing 2 s) lies where the map asks for
  2 s or coarser merge in fours. The margin keeps a merged particle from splitting again at once.
Each pass counts its splits and merges and measures what it changed of the fluid's mass and
momentum (exact sums of what it removed and what it added); the run summary reports both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .fluid import split_merge
from .resolution import ResolutionMap
from .state import ParticleState
from .core import Checkpointed

MERGE_REACH = 1.6          # a group's members lie within 1.6 s of its first (a 2 x 2 block: s, s, 1.41 s)
SPLIT_CLEARANCE = 0.6      # daughters (spacing s/2) at least 0.6 s/2 from the water that stays
MERGE_CLEARANCE = 1.0      # a merged particle at least s (its members' spacing) from the water that stays


@dataclass
class SplitMerge(Checkpointed):
    CHECKPOINT_FIELDS = ('next_ident', 'splits', 'merges', 'max_mass_change', 'max_momentum_change')

    resolution_map: ResolutionMap    # where the boxes are now
    interval_steps: int
    next_ident: int                  # the number the next new particle gets
    splits: int = 0
    merges: int = 0
    max_mass_change: float = 0.0     # largest |change of the fluid's mass| / its mass in one pass [-]
    max_momentum_change: float = 0.0  # largest |change of momentum| / sum m |v| in one pass [-]

    @classmethod
    def for_scene(cls, resolution_map: ResolutionMap, interval_steps: int, initial: ParticleState) -> "SplitMerge":
        return cls(resolution_map=resolution_map, interval_steps=interval_steps,
                   next_ident=int(initial.ident.max()) + 1)

    def wanted(self, x: np.ndarray, y: np.ndarray, spacing: np.ndarray,
               state: ParticleState | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(split, merge candidate) masks of particles at (x, y) of the given spacings, the boxes where
        they are in `state` (default: where they start)."""
        resolution = self.resolution_map.resolution
        shifts = self.resolution_map.shifts(state)
        here = resolution.spacing_at(x, y, shifts)
        to_split = here <= 0.5 * spacing * (1.0 + 1e-9)
        margin = 2.0 * resolution.h_ratio * 2.0 * spacing
        coarsest_near = here
        for ox, oy in ((-1, -1), (-1, 1), (1, -1), (1, 1), (-1, 0), (1, 0), (0, -1), (0, 1)):
            coarsest_near = np.minimum(coarsest_near, resolution.spacing_at(x + ox * margin, y + oy * margin, shifts))
        to_merge = (coarsest_near >= 2.0 * spacing * (1.0 - 1e-9)) & (spacing < resolution.dx_m * (1 - 1e-9))
        return to_split, to_merge

    def adapt(self, solver) -> tuple[dict, np.ndarray] | None:
        """One pass over the solver's fluid: the new fluid (`ParticleState`'s fluid fields) and its
        kernel sums, for the time loop to put in place, or None when nothing split or merged."""
        s, nf = solver.state, solver.state.n_fluid
        fields = {name: getattr(s, name)[:nf] for name in ParticleState.FLUID_FIELDS}
        fields["kernel_sum"] = solver.rates.kernel_sum
        spacing = s.h[:nf] / self.resolution_map.resolution.h_ratio
        to_split, to_merge = self.wanted(s.x[:nf], s.y[:nf], spacing, s)
        groups = []
        for level in np.unique(spacing[to_merge]):
            cand = np.flatnonzero(to_merge & (spacing == level))
            g = split_merge.merge_groups(s.x[cand], s.y[cand], MERGE_REACH * level)
            groups.append(cand[g])
        groups = np.concatenate(groups) if groups else np.zeros((0, 4), np.int64)
        if not to_split.any() and groups.size == 0:
            return None
        parents, groups = self._with_room(s.x[:nf], s.y[:nf], spacing, np.flatnonzero(to_split), groups)
        if parents.size == 0 and groups.size == 0:
            return None
        removed = np.concatenate([parents, groups.ravel()])
        keep = np.ones(nf, bool)
        keep[removed] = False
        daughters = split_merge.split({k: v[parents] for k, v in fields.items()}, spacing[parents])
        merged = split_merge.merge(fields, groups)
        # new numbers for all but the first daughter of each parent (it keeps its parent's)
        fresh = np.ones(daughters["ident"].size, bool)
        fresh[::4] = False
        daughters["ident"][fresh] = self.next_ident + np.arange(int(fresh.sum()))
        self.next_ident += int(fresh.sum())
        new = {k: np.concatenate([fields[k][keep], daughters[k], merged[k]]) for k in fields}
        self._measure(fields, removed, (daughters, merged))
        self.splits += parents.size
        self.merges += groups.shape[0]
        kernel_sum = new.pop("kernel_sum")
        return new, kernel_sum

    @staticmethod
    def _with_room(x, y, spacing, parents, groups):
        """The splits and merges whose new particles keep clear of the water that stays: every
        daughter at least SPLIT_CLEARANCE of its spacing s/2 from it, a merged particle at least
        MERGE_CLEARANCE of its members' spacing (a particle dropped in on top of another is pushed
        off by the pressure, and the still tank churned: VALIDATION.md, 'Splitting and merging')."""
        stays = np.ones(x.size, bool)
        stays[parents] = False
        stays[groups.ravel()] = False
        if not stays.any():
            return parents, groups
        tree = cKDTree(np.column_stack([x[stays], y[stays]]))
        if parents.size:
            off = np.tile(split_merge.SPLIT_OFFSETS, (parents.size, 1)) * np.repeat(spacing[parents], 4)[:, None]
            near, _ = tree.query(np.column_stack([np.repeat(x[parents], 4), np.repeat(y[parents], 4)]) + off)
            parents = parents[(near.reshape(-1, 4).min(axis=1) >= SPLIT_CLEARANCE * 0.5 * spacing[parents])]
        if groups.size:
            cx, cy = x[groups].mean(axis=1), y[groups].mean(axis=1)
            near, _ = tree.query(np.column_stack([cx, cy]))
            groups = groups[near >= MERGE_CLEARANCE * spacing[groups[:, 0]]]
        return parents, groups

    def _measure(self, fields: dict, removed: np.ndarray, added: tuple) -> None:
        """What the pass changed of mass and momentum: exact sums (math.fsum) of the removed and the
        added particles, relative to the fluid's mass and to sum m |v|."""
        m = fields["mass"]
        total_mass = math.fsum(m)
        scale = math.fsum(m * np.hypot(fields["vx"], fields["vy"])) or 1.0
        d_mass = math.fsum(np.concatenate([a["mass"] for a in added])) - math.fsum(m[removed])
        d_p = [math.fsum(np.concatenate([a["mass"] * a[v] for a in added])) - math.fsum(m[removed] * fields[v][removed])
               for v in ("vx", "vy")]
        self.max_mass_change = max(self.max_mass_change, abs(d_mass) / total_mass)
        self.max_momentum_change = max(self.max_momentum_change, math.hypot(*d_p) / scale)

    def summary(self) -> dict:
        return {"splits": self.splits, "merges": self.merges,
                "max_mass_change_per_pass": self.max_mass_change,
                "max_momentum_change_per_pass": self.max_momentum_change}

