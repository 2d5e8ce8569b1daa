"""Splitting and merging as array operations: what each keeps exactly, and which fours merge."""

from __future__ import annotations

import math

import numpy as np

from wcsph_spim.fluid import split_merge


def parents(n: int, seed: int = 3) -> tuple[dict, np.ndarray]:
    rng = np.random.default_rng(seed)
    spacing = rng.choice([0.01, 0.02, 0.04], n)
    fields = {"x": rng.uniform(0, 2, n), "y": rng.uniform(0, 1, n), "vx": rng.normal(0, 3, n),
              "vy": rng.normal(0, 3, n), "rho": rng.uniform(990, 1010, n), "p": rng.uniform(0, 1e4, n),
              "mass": 1000.0 * spacing ** 2 * rng.uniform(0.99, 1.01, n), "h": 1.3 * spacing,
              "ident": np.arange(n, dtype=np.int64)}
    return fields, spacing


def test_split_keeps_each_parents_mass_and_momentum_bitwise_and_its_centre_of_mass():
    fields, spacing = parents(500)
    d = split_merge.split(fields, spacing)
    assert d["x"].size == 4 * 500
    m = d["mass"].reshape(-1, 4)
    assert np.array_equal(m.sum(axis=1), fields["mass"])                       # m/4 four times: exact
    for v in ("vx", "vy"):
        assert np.array_equal((m * d[v].reshape(-1, 4)).sum(axis=1), fields["mass"] * fields[v])
        assert np.array_equal(d[v].reshape(-1, 4), np.repeat(fields[v], 4).reshape(-1, 4))
    for c in ("x", "y"):
        com = (m * d[c].reshape(-1, 4)).sum(axis=1) / fields["mass"]
        np.testing.assert_allclose(com, fields[c], rtol=0, atol=1e-15 * 4)
    # the daughters sit on the square (+-s/4, +-s/4): spacing s/2, the graded lattice's pattern
    off = d["x"].reshape(-1, 4) - fields["x"][:, None]
    np.testing.assert_allclose(np.abs(off), np.repeat(spacing / 4, 4).reshape(-1, 4), rtol=1e-12)
    np.testing.assert_array_equal(d["h"], np.repeat(fields["h"] / 2, 4))
    np.testing.assert_array_equal(d["rho"], np.repeat(fields["rho"], 4))


def test_merge_keeps_mass_and_momentum_to_round_off_and_the_volume():
    fields, _ = parents(400)
    groups = np.arange(400).reshape(-1, 4)
    out = split_merge.merge(fields, groups)
    m = fields["mass"][groups]
    assert math.fsum(out["mass"]) == math.fsum(m.sum(axis=1))
    np.testing.assert_allclose(out["mass"], m.sum(axis=1), rtol=1e-16)
    for v in ("vx", "vy", "x", "y"):
        exact = np.array([math.fsum(row) for row in m * fields[v][groups]])
        np.testing.assert_allclose(out["mass"] * out[v], exact, rtol=4e-16, atol=1e-16 * np.abs(exact).max())
    volume = (m / fields["rho"][groups]).sum(axis=1)
    np.testing.assert_allclose(out["mass"] / out["rho"], volume, rtol=1e-15)
    np.testing.assert_array_equal(out["h"], 2 * fields["h"][groups[:, 0]])
    np.testing.assert_array_equal(out["ident"], groups[:, 0])


def test_split_then_merge_gives_the_parents_back():
    fields, spacing = parents(300)
    fields["x"] = np.arange(300) * 0.2            # far apart: each parent's daughters are their own four
    d = split_merge.split(fields, spacing)
    groups = split_merge.merge_groups(d["x"], d["y"], 1.6 * 0.5 * 0.04)
    assert groups.shape == (300, 4)
    back = split_merge.merge(d, groups[np.argsort(groups[:, 0])])
    assert np.array_equal(back["mass"], fields["mass"])
    for name in ("x", "y", "vx", "vy", "rho", "h"):
        np.testing.assert_allclose(back[name], fields[name], rtol=1e-15, atol=1e-15, err_msg=name)


def test_merge_groups_are_disjoint_fours_of_near_neighbours_on_a_lattice():
    s = 0.01
    gx, gy = np.meshgrid((np.arange(20) + 0.5) * s, (np.arange(12) + 0.5) * s)
    rng = np.random.default_rng(1)
    x = gx.ravel() + rng.uniform(-0.1, 0.1, gx.size) * s
    y = gy.ravel() + rng.uniform(-0.1, 0.1, gx.size) * s
    groups = split_merge.merge_groups(x, y, 1.6 * s)
    assert np.unique(groups).size == groups.size                       # disjoint
    reach = np.hypot(x[groups] - x[groups[:, :1]], y[groups] - y[groups[:, :1]])
    assert reach.max() <= 1.6 * s
    assert groups.shape[0] >= 0.8 * x.size / 4                          # most of a lattice merges
    assert split_merge.merge_groups(x[:3], y[:3], 1.6 * s).shape == (0, 4)
