"""Particle splitting and merging between refinement levels (docs/NUMERICS-notes.md item 29).

After Vacondio et al. (2013, 2016): water entering finer water is split, water leaving it merged.
Levels here differ by two in spacing, so both operations work in fours:

- split: a particle of spacing s becomes four daughters of mass m/4 on the square (+-s/4, +-s/4)
  around it, the pattern of the graded start lattice, with its velocity and density. m/4 and the
  momentum 4 fl(m/4 v) = fl(m v) are exact in binary floating point, and so is the centre of mass.
- merge: four particles of one level, each within `reach` of the first, become one at their centre
  of mass, with their total mass M, the velocity sum(m_i v_i) / M and the density M / sum(m_i / rho_i)
  (their volume kept). Mass and momentum are kept to the round-off of a sum of four.

These are array functions; `wcsph_spim/adaptivity.py` decides which particles split or merge.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.spatial import cKDTree

SPLIT_OFFSETS = np.array([[-0.25, -0.25], [0.25, -0.25], [-0.25, 0.25], [0.25, 0.25]])   # in units of s
NEIGHBOURS_SEARCHED = 9          # nearest candidates looked at for a group of four


def split(fields: dict, spacing: np.ndarray) -> dict:
    """The daughters of every particle in `fields` (arrays of one length): four each, in the
    parents' order; `spacing` is the parents' [m]. Mass quartered, h halved, the rest copied."""
    n = spacing.size
    out = {name: np.repeat(arr, 4) for name, arr in fields.items()}
    off = np.tile(SPLIT_OFFSETS, (n, 1)) * np.repeat(spacing, 4)[:, None]
    out["x"] = out["x"] + off[:, 0]
    out["y"] = out["y"] + off[:, 1]
    out["mass"] = out["mass"] * 0.25
    out["h"] = out["h"] * 0.5
    return out


@njit(cache=True)
def _greedy_fours(neighbours, distances, reach, groups):
    """Groups of four unused candidates: each candidate in turn, if unused, with the first three
    unused of its nearest within `reach`; returns how many groups `groups` (k x 4) holds."""
    n = neighbours.shape[0]
    used = np.zeros(n, np.bool_)
    count = 0
    members = np.empty(4, np.int64)
    for a in range(n):
        if used[a]:
            continue
        members[0] = a
        found = 1
        for k in range(1, neighbours.shape[1]):
            b = neighbours[a, k]
            if b >= n or distances[a, k] > reach:
                break
            if not used[b]:
                members[found] = b
                found += 1
                if found == 4:
                    break
        if found == 4:
            for j in range(4):
                used[members[j]] = True
                groups[count, j] = members[j]
            count += 1
    return count


def merge_groups(x: np.ndarray, y: np.ndarray, reach: float) -> np.ndarray:
    """(k, 4) indices of disjoint groups of four among the candidate points, each member within
    `reach` of the group's first; candidates in their given order (cell order: deterministic)."""
    if x.size < 4:
        return np.zeros((0, 4), np.int64)
    tree = cKDTree(np.column_stack([x, y]))
    distances, neighbours = tree.query(np.column_stack([x, y]), k=min(NEIGHBOURS_SEARCHED, x.size))
    groups = np.empty((x.size // 4, 4), np.int64)
    count = _greedy_fours(np.ascontiguousarray(neighbours, dtype=np.int64), np.ascontiguousarray(distances),
                          reach, groups)
    return groups[:count]


def merge(fields: dict, groups: np.ndarray) -> dict:
    """One particle per group of four: mass summed, centre of mass, mass-weighted velocity, the
    group's volume kept; h doubled; the first member's ident; other fields mass-weighted."""
    m = fields["mass"][groups]
    total = m.sum(axis=1)
    out = {}
    for name, arr in fields.items():
        if name == "mass":
            out[name] = total
        elif name == "rho":
            out[name] = total / (m / arr[groups]).sum(axis=1)
        elif name == "h":
            out[name] = 2.0 * arr[groups[:, 0]]
        elif name == "ident" or arr.dtype.kind in "biu":
            out[name] = arr[groups[:, 0]]
        else:   # positions, velocities and rates: centre of mass, momentum
            out[name] = (m * arr[groups]).sum(axis=1) / total
    return out
