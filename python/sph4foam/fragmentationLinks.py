"""The fragmentation tree's core: link the droplet tables of two consecutive labelled steps.

A droplet is its set of particle ids (docs/formulation.md section 13): the same key in both
frames is the same droplet. Otherwise each particle present in both frames links its droplet
in frame k (a mother) to its droplet in frame k+1 (a child), weighted by the particles they
share. The connected components of that bipartite graph are the events:

    1 mother, 0 children        vanished (left the domain or fell below minParticles)
    0 mothers, 1 child          born (from dismissed particles or an inlet)
    1 mother, 1 child           the same droplet (identical key, or particles shed/gained)
    1 mother, >= 2 children     breakup
    >= 2 mothers, 1 child       coalescence
    >= 2 mothers, >= 2 children mixed (both in one interval)

An event is partial when particles of its mothers are in no child (dismissed or left).
Its position is Eq. 18, the mass-weighted barycentre of mothers and children; its time the
mean of the mothers' last and the children's first time. Everything here is numpy joins on
the ids (argsort + searchsorted): no loop over particles, one over events only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

__all__ = ["KINDS", "FATES", "FrameLinks", "link_frames", "barycentre", "Store", "TreeBuilder"]

# the event kinds, as stored in the tables (code = index)
KINDS = ("breakup", "coalescence", "mixed")
# what became of a droplet (code = index): in the last frame, gone, or ended by an event
FATES = ("present", "vanished", "broke", "merged", "mixed")


@dataclass
class FrameLinks:
    """The links between frame k (n_a droplets) and frame k+1 (n_b droplets)."""
    mother: np.ndarray        # (m,) row in frame k of each link
    child: np.ndarray         # (m,) row in frame k+1
    shared: np.ndarray        # (m,) particles in both
    component: np.ndarray     # (n_a + n_b,) component label of each droplet (mothers first)
    n_mothers: np.ndarray     # (n_components,)
    n_children: np.ndarray    # (n_components,)
    lost: np.ndarray          # (n_a,) particles of each mother in no droplet of frame k+1
    gained: np.ndarray        # (n_b,) particles of each child in no droplet of frame k


def _owner(offsets: np.ndarray) -> np.ndarray:
    """The droplet row of each id of a CSR table."""
    return np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))


def link_frames(ids_a, offsets_a, ids_b, offsets_b) -> FrameLinks:
    """Link two CSR tables by their particle ids (the ids of one frame are unique)."""
    n_a, n_b = len(offsets_a) - 1, len(offsets_b) - 1
    owner_a, owner_b = _owner(offsets_a), _owner(offsets_b)
    order = np.argsort(ids_b, kind="stable")
    sorted_b = ids_b[order]
    pos = np.searchsorted(sorted_b, ids_a)
    pos_c = np.minimum(pos, max(len(sorted_b) - 1, 0))
    found = (pos < len(sorted_b)) & (sorted_b[pos_c] == ids_a) if len(sorted_b) else np.zeros(len(ids_a), bool)
    a, b = owner_a[found], owner_b[order[pos_c[found]]]
    # one link per (mother, child) pair, weighted by the particles they share
    code, shared = np.unique(a.astype(np.int64) * max(n_b, 1) + b, return_counts=True)
    mother, child = code // max(n_b, 1), code % max(n_b, 1)
    graph = coo_matrix((np.ones(len(code)), (mother, n_a + child)), shape=(n_a + n_b, n_a + n_b))
    n_comp, comp = connected_components(graph, directed=False)
    n_mothers = np.bincount(comp[:n_a], minlength=n_comp)
    n_children = np.bincount(comp[n_a:], minlength=n_comp)
    kept_a = np.bincount(mother, weights=shared, minlength=n_a).astype(np.int64)
    kept_b = np.bincount(child, weights=shared, minlength=n_b).astype(np.int64)
    return FrameLinks(mother, child, shared, comp, n_mothers, n_children,
                      np.diff(offsets_a) - kept_a, np.diff(offsets_b) - kept_b)


def barycentre(mass: np.ndarray, position: np.ndarray) -> np.ndarray:
    """Eq. 18: the event position, sum m x / sum m over its mothers and children."""
    return (mass[:, None] * position).sum(axis=0) / mass.sum()


class Store:
    """Columns of a table that grows by rows (amortised doubling: no list of small arrays)."""

    def __init__(self, **columns):
        self._spec = columns           # name -> (dtype, shape of one row)
        self.n = 0
        self._cap = 0
        self._a = {k: np.zeros((0, *shape), dtype) for k, (dtype, shape) in columns.items()}

    def _reserve(self, n: int) -> None:
        if n <= self._cap:
            return
        self._cap = max(n, 2 * self._cap, 64)
        for k, a in self._a.items():
            b = np.zeros((self._cap, *a.shape[1:]), a.dtype)
            b[:self.n] = a[:self.n]
            self._a[k] = b

    def append(self, count: int, **values) -> np.ndarray:
        """Add count rows (values: arrays or scalars; others zero); their indices."""
        self._reserve(self.n + count)
        rows = np.arange(self.n, self.n + count)
        for k, v in values.items():
            self._a[k][rows] = v
        self.n += count
        return rows

    def __getitem__(self, k: str) -> np.ndarray:
        return self._a[k][:self.n]

    def columns(self) -> dict[str, np.ndarray]:
        return {k: a[:self.n] for k, a in self._a.items()}


class TreeBuilder:
    """The tree, built one frame at a time: only the previous frame is held (streamed reading).

    partial: an event is partial when the lost mass fraction of its mothers exceeds it."""

    def __init__(self, partial: float = 0.0):
        self.partial = partial
        self.nodes = Store(first_time=(float, ()), last_time=(float, ()), first_index=(np.int64, ()),
                           last_index=(np.int64, ()), n_particles=(np.int64, ()), volume=(float, ()),
                           diameter=(float, ()), centre_first=(float, (3,)), centre_last=(float, (3,)),
                           diameter_last=(float, ()), parent_event=(np.int64, ()), end_event=(np.int64, ()),
                           fate=(np.int8, ()), breakups=(np.int64, ()))
        self.keys: list[str] = []      # each droplet's key when it first appeared
        self.events = Store(kind=(np.int8, ()), time=(float, ()), position=(float, (3,)), mass=(float, ()),
                            n_mothers=(np.int64, ()), n_children=(np.int64, ()), lost=(float, ()),
                            gained=(float, ()), partial=(bool, ()), frame=(np.int64, ()))
        self.links = Store(event=(np.int64, ()), mother=(np.int64, ()), child=(np.int64, ()),
                           shared=(np.int64, ()), d_mother=(float, ()), d_child=(float, ()))
        self.frames: list[tuple[float, int]] = []
        self.counts = {"vanished": 0, "born": 0, "shed": 0}
        self._prev = None
        self._prev_nodes = np.zeros(0, np.int64)

    def _new_nodes(self, t, rows, parent, breakups) -> np.ndarray:
        nodes = self.nodes.append(len(rows), first_time=t.time, last_time=t.time, first_index=t.time_index,
                                  last_index=t.time_index, n_particles=t.n_particles[rows], volume=t.volume[rows],
                                  diameter=t.diameter[rows], centre_first=t.centre[rows], centre_last=t.centre[rows],
                                  diameter_last=t.diameter[rows], parent_event=parent, end_event=-1, fate=0,
                                  breakups=breakups)
        self.keys.extend(t.key[rows].tolist())
        return nodes

    def add(self, t) -> None:
        """The next frame (a droplets.DropletTable)."""
        self.frames.append((t.time, t.time_index))
        a, self._prev = self._prev, t
        if a is None:
            self._prev_nodes = self._new_nodes(t, np.arange(len(t)), -1, 0)
            return
        nodes_a = self._prev_nodes
        nodes_b = np.full(len(t), -1, np.int64)
        L = link_frames(a.ids, a.offsets, t.ids, t.offsets)
        n_a = len(a)
        comp_a, comp_b = L.component[:n_a], L.component[n_a:]
        nm, nc = L.n_mothers, L.n_children
        mother_of = np.full(len(nm), -1, np.int64)
        mother_of[comp_a] = np.arange(n_a)
        # the same droplet: one mother, one child (its key equal, or a few particles shed or gained)
        same = (nm[comp_b] == 1) & (nc[comp_b] == 1)
        rows_b = np.flatnonzero(same)
        rows_a = mother_of[comp_b[rows_b]]
        cont = nodes_a[rows_a]
        nodes_b[rows_b] = cont
        nd = self.nodes
        nd["last_time"][cont], nd["last_index"][cont] = t.time, t.time_index
        nd["centre_last"][cont], nd["diameter_last"][cont] = t.centre[rows_b], t.diameter[rows_b]
        self.counts["shed"] += int(np.count_nonzero(L.lost[rows_a]))
        gone = nodes_a[nc[comp_a] == 0]
        nd["fate"][gone] = FATES.index("vanished")
        self.counts["vanished"] += len(gone)
        born = np.flatnonzero(nm[comp_b] == 0)
        nodes_b[born] = self._new_nodes(t, born, -1, 0)
        self.counts["born"] += len(born)
        self._events(a, t, L, nodes_a, nodes_b)
        self._prev_nodes = nodes_b

    def _events(self, a, b, L, nodes_a, nodes_b) -> None:
        n_a = len(a)
        nm, nc = L.n_mothers, L.n_children
        event_comp = np.flatnonzero((nm >= 1) & (nc >= 1) & (nm + nc >= 3))
        if not len(event_comp):
            return
        comp_a, comp_b = L.component[:n_a], L.component[n_a:]
        by_a, by_b = np.argsort(comp_a, kind="stable"), np.argsort(comp_b, kind="stable")
        start_a = np.searchsorted(comp_a[by_a], event_comp)
        start_b = np.searchsorted(comp_b[by_b], event_comp)
        link_comp = comp_a[L.mother]
        by_link = np.argsort(link_comp, kind="stable")
        start_l = np.searchsorted(link_comp[by_link], event_comp)
        n_links = np.bincount(link_comp, minlength=len(nm))
        per_particle_a = a.volume / np.maximum(a.n_particles, 1)
        per_particle_b = b.volume / np.maximum(b.n_particles, 1)
        for c, sa, sb, sl in zip(event_comp, start_a, start_b, start_l):
            m, ch = by_a[sa:sa + nm[c]], by_b[sb:sb + nc[c]]
            kind = 0 if nm[c] == 1 else (1 if nc[c] == 1 else 2)
            # mass is volume: one phase, one reference density
            mass = np.concatenate([a.volume[m], b.volume[ch]])
            pos = barycentre(mass, np.concatenate([a.centre[m], b.centre[ch]]))
            lost = float((L.lost[m] * per_particle_a[m]).sum() / a.volume[m].sum())
            gained = float((L.gained[ch] * per_particle_b[ch]).sum() / b.volume[ch].sum())
            e = int(self.events.append(1, kind=kind, time=0.5 * (a.time + b.time), position=pos,
                                       mass=float(a.volume[m].sum()), n_mothers=nm[c], n_children=nc[c],
                                       lost=lost, gained=gained, partial=lost > self.partial,
                                       frame=len(self.frames) - 2)[0])
            mothers = nodes_a[m]
            self.nodes["end_event"][mothers] = e
            self.nodes["fate"][mothers] = FATES.index(("broke", "merged", "mixed")[kind])
            prior = int(self.nodes["breakups"][mothers].max()) + (1 if nc[c] >= 2 else 0)
            nodes_b[ch] = self._new_nodes(b, ch, e, prior)
            li = by_link[sl:sl + n_links[c]]
            self.links.append(len(li), event=e, mother=nodes_a[L.mother[li]], child=nodes_b[L.child[li]],
                              shared=L.shared[li], d_mother=a.diameter[L.mother[li]],
                              d_child=b.diameter[L.child[li]])
