"""Splitting and merging of fluid rings in the axisymmetric mode (SPEC section 5b).

A ring keeps the mass rho0 2 pi r0 dp^2 it started with. Where the flow carries rings
towards the axis their area V/dp^2 = m / (2 pi r rho dp^2) grows, and where it carries them
outwards it shrinks: after a few periods of forced heave the fluid under the body is a mix
of rings that started near the axis (area 0.1) and rings that came in from 5 dp out (area
4), so the meridian plane is no longer sampled at about one particle per dp^2. SPEC section
5b names splitting and merging as the cure. This module does it on the particle arrays
between two steps, vectorised (no Python loop over particles):

- split: a fluid ring of area above `split_above` becomes two rings of half its area, the
  same velocity and density, half a particle's width apart along z (offsets +- sqrt(A) dp / 4),
  or along r where that keeps both daughters clear of the walls and the axis (the inner
  and outer daughters carry the mass m r_i / (2 r) and m r_o / (2 r), so both have area A/2);
  a split is skipped where neither direction keeps both daughters 0.5 dp from every
  boundary particle;
- merge: a fluid ring of area below `merge_below` and its nearest fluid ring (another small
  one where the two are each other's nearest small ring, else the nearest of any area), less
  than `merge_distance` dp apart and of summed area at most `merge_max`, become one ring at
  their mass centroid with the summed mass, the mass-weighted velocity (vertical momentum
  kept exactly) and the density that keeps their summed volume.

Mass is conserved exactly by both, vertical momentum by both.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .particles import FLUID


@dataclass(frozen=True)
class RemeshLimits:
    split_above: float = 1.7     # areas V/dp^2 above this are split
    merge_below: float = 0.6     # areas below this may merge with a neighbour alike
    merge_max: float = 1.4       # a merged ring's area may not exceed this
    merge_distance: float = 1.25  # [dp] the farthest two merging rings may be apart (h = 1.7 dp)
    wall_clearance: float = 0.5  # [dp] a daughter must be this far from every boundary particle


@dataclass
class RemeshResult:
    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    source: np.ndarray     # index in the input of each output row (a merged ring: its first parent)
    split: int
    merged: int            # pairs merged


def areas(pos, rho, mass, dp):
    """Particle area V/dp^2 = m / (2 pi r rho dp^2) of each ring."""
    return mass / (2.0 * math.pi * np.maximum(pos[:, 0], 1e-300) * rho * dp * dp)


def _splits(pos, mass, area, fluid, dp, btree, limits):
    """The rings to split and their daughters: (daughter positions, masses, source rows, the
    split flags, how many split). Each splits along z if both daughters clear the walls (and
    the axis), else along r, else not at all; along r the masses go as the daughters' radii."""
    big = np.flatnonzero(fluid & (area > limits.split_above))
    r, z = pos[big, 0], pos[big, 2]
    off = 0.25 * np.sqrt(area[big]) * dp

    def clear(rr, zz):
        ok = rr > 0.1 * dp
        if btree is not None and len(rr):
            d, _ = btree.query(np.column_stack([rr, zz]), k=1)
            ok &= d >= limits.wall_clearance * dp
        return ok
    along_z = clear(r, z - off) & clear(r, z + off)
    along_r = ~along_z & clear(r - off, z) & clear(r + off, z)
    sz, sr = big[along_z], big[along_r]
    oz, orr = off[along_z], off[along_r]
    ez, er = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    d_pos = [pos[sz] - oz[:, None] * ez, pos[sz] + oz[:, None] * ez, pos[sr] - orr[:, None] * er, pos[sr] + orr[:, None] * er]
    rr = pos[sr, 0]
    d_mass = [0.5 * mass[sz], 0.5 * mass[sz], mass[sr] * (rr - orr) / (2 * rr), mass[sr] * (rr + orr) / (2 * rr)]
    split = np.zeros(len(pos), bool)
    split[sz] = split[sr] = True
    return d_pos, d_mass, [sz, sz, sr, sr], split, int(len(sz) + len(sr))


def _merge_pairs(pos, area, fluid, split, dp, limits):
    """The pairs (pa, pb) to merge: first the small rings that are each other's nearest small
    ring, then each small ring left with its nearest fluid ring of any area (summed area at
    most merge_max), a partner claimed twice going to the first claim."""
    from scipy.spatial import cKDTree
    pa = pb = np.zeros(0, int)
    small = np.flatnonzero(fluid & (area < limits.merge_below) & ~split)
    if len(small) >= 2:
        tree = cKDTree(pos[small][:, [0, 2]])
        dist, nn = tree.query(pos[small][:, [0, 2]], k=2)
        d1, n1 = dist[:, 1], nn[:, 1]
        idx = np.arange(len(small))
        mutual = (n1[n1] == idx) & (idx < n1) & (d1 < limits.merge_distance * dp)
        i, j = small[idx[mutual]], small[n1[mutual]]
        keep = area[i] + area[j] <= limits.merge_max
        pa, pb = i[keep], j[keep]
    used = split.copy()
    used[pa] = used[pb] = True
    left = np.flatnonzero(fluid & (area < limits.merge_below) & ~used)
    free = np.flatnonzero(fluid & ~used)
    if len(left) and len(free) >= 2:
        tree = cKDTree(pos[free][:, [0, 2]])
        dist, nn = tree.query(pos[left][:, [0, 2]], k=2)
        j = free[nn[:, 1]]           # nn[:, 0] is the ring itself
        ok = (dist[:, 1] < limits.merge_distance * dp) & (area[left] + area[j] <= limits.merge_max)
        i, j = left[ok], j[ok]
        # a partner may be claimed once, and may not itself be merging as a claimant
        _, first = np.unique(j, return_index=True)
        one = np.zeros(len(j), bool)
        one[first] = True
        claim = np.zeros(len(pos), bool)
        claim[i] = True
        ok = one & ~claim[j]
        pa, pb = np.concatenate([pa, i[ok]]), np.concatenate([pb, j[ok]])
    return pa, pb


def split_merge(pos, vel, rho, mass, kind, dp, limits: RemeshLimits = RemeshLimits()) -> RemeshResult:
    """Split the fluid rings that grew too large and merge pairs that shrank too small.

    pos, vel: (n, 3) with x the radius and z the height; rho, mass (ring masses), kind: (n,).
    The output keeps every boundary particle first, in input order, then the fluid rings
    (kept ones in input order, then daughters, then merged rings).
    """
    from scipy.spatial import cKDTree
    pos, vel = np.asarray(pos, float), np.asarray(vel, float)
    rho, mass, kind = np.asarray(rho, float), np.asarray(mass, float), np.asarray(kind)
    fluid = kind == FLUID
    area = np.where(fluid, areas(pos, rho, mass, dp), 1.0)
    bound = np.flatnonzero(~fluid)
    btree = cKDTree(pos[bound][:, [0, 2]]) if len(bound) else None
    d_pos, d_mass, d_src, split, n_split = _splits(pos, mass, area, fluid, dp, btree, limits)
    pa, pb = _merge_pairs(pos, area, fluid, split, dp, limits)
    # a merged ring at the pair's centre of mass, with its momentum and summed volume
    ma, mb = mass[pa], mass[pb]
    m = ma + mb
    m_pos = (ma[:, None] * pos[pa] + mb[:, None] * pos[pb]) / m[:, None]
    m_vel = (ma[:, None] * vel[pa] + mb[:, None] * vel[pb]) / m[:, None]
    m_rho = m / (ma / rho[pa] + mb / rho[pb])
    gone = split.copy()
    gone[pa] = gone[pb] = True

    kept = np.flatnonzero(fluid & ~gone)
    src = np.concatenate([bound, kept] + d_src + [pa])
    out_pos = np.concatenate([pos[bound], pos[kept]] + d_pos + [m_pos])
    out_vel = np.concatenate([vel[bound], vel[kept]] + [vel[s] for s in d_src] + [m_vel])
    out_rho = np.concatenate([rho[bound], rho[kept]] + [rho[s] for s in d_src] + [m_rho])
    out_mass = np.concatenate([mass[bound], mass[kept]] + d_mass + [m])
    out_kind = np.concatenate([kind[bound], np.full(len(out_pos) - len(bound), FLUID, kind.dtype)])
    return RemeshResult(out_pos, out_vel, out_rho, out_mass, out_kind, src, n_split, int(len(pa)))
