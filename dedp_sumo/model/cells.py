"""Road links as chains of cells: the model the inference runs on.

Serial links between decision points (a link whose only way on, arrivals included,
is a move into a link that nothing else enters, departures included, with no signal
and no controlled split between them) form a *chain*, as the DEDP authors grouped
Berlin's OSM links.  A chain whose free-flow time
spans ``n >= 1`` steps becomes ``n`` cells in series, each one step of travel long,
with its share of the chain's storage and the least flow capacity of the links it
covers (the cell transmission model's discretisation).  A cell's vehicles leave within
one step at free flow with probability ``min(1, dt / t_cell)``, so a vehicle needs the
chain's free-flow time and a platoon keeps its shape, where one memoryless location per
link spreads its travel times geometrically and charges a whole step for every link,
however short.

Departures onto a chain enter its first cell; arrivals leave from its last.

Indices stay those of the user's model: a link's own index is the last cell it covers
(a chain's last link: the chain's last cell, which keeps the outgoing turns, diverges
and signals); further cells and events between cells are appended, and a link too
short to cover a cell keeps its index as a location that never holds anyone.  So
controls, exports and everything that names a link by index see the same model, and
:meth:`Cells.to_links` gives what the user sees: each cell's count shared over the
links it covers by travel time.
"""
from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass, replace

import numpy as np

from dedp_sumo.model.core import WHOLE_STEP_TOL, Event, Location, Model

#: the separator of a cell's id from its link's (``edge#1`` is a further cell of ``edge``)
CELL_SEP = "#"


def cell_count(loc: Location, dt: float, speed_dev: float = 0.0) -> int:
    """Cells of a link (or chain) at step ``dt``.

    Without speed deviation, whole steps of its free-flow time (a step short by under
    WHOLE_STEP_TOL of a step counts).  Vehicles whose desired speeds deviate by
    ``speed_dev`` (SUMO's vType ``speedDev``) spread their travel times by about that
    share: ``n`` cells that each hold a vehicle back with probability ``1 - n / tau``
    (``tau`` the free-flow time in steps) spread it by ``sqrt((1 - n / tau) / n)``, so
    ``n = tau / (1 + tau speed_dev^2)``, rounded.  At least one cell, and no more than
    its storage in vehicles (a cell holds at least one)."""
    if not loc.is_link:
        return 1
    tau = loc.free_flow_time_s / dt if dt > 0 else 0.0
    whole = int(math.floor(tau + WHOLE_STEP_TOL))
    n = min(whole, int(round(tau / (1.0 + tau * speed_dev ** 2)))) if speed_dev > 0 else whole
    return max(1, min(n, int(math.floor(loc.storage_veh)) if math.isfinite(loc.storage_veh) else n))


@dataclass(frozen=True)
class Cells:
    """The cell model of a user's model, and the maps back.

    ``cover`` lists ``(cell, link, seconds)``: the free-flow seconds of ``link`` that
    ``cell`` covers (facilities cover themselves with weight 1)."""

    model: Model  # locations: the user's indices first, then the appended cells
    cover: tuple[np.ndarray, np.ndarray, np.ndarray]
    n_user: int

    @property
    def identity(self) -> bool:
        """The user's own model (memoryless links): nothing to map."""
        return not self.model.cell_model

    @property
    def n_cells(self) -> int:
        """The cells the road links take (each link one where they are memoryless)."""
        cell, link, _ = self.cover
        return len(np.unique(cell[[self.model.locations[i].is_link for i in cell]]))

    def _weights(self, per: str) -> np.ndarray:
        cell, link, sec = self.cover
        tot = np.zeros(len(self.model.locations) if per == "cell" else self.n_user)
        np.add.at(tot, cell if per == "cell" else link, sec)
        return sec / np.where(tot > 0, tot, 1.0)[cell if per == "cell" else link]

    def to_links(self, counts):
        """A ``[..., M_cells]`` array (numpy or torch) as ``[..., n_user]``: each cell's
        count shared over the links it covers by the time it spends on each."""
        if self.identity:
            return counts
        cell, link, _ = self.cover
        w = self._weights("cell")
        if isinstance(counts, np.ndarray):
            out = np.zeros(counts.shape[:-1] + (self.n_user,), dtype=np.result_type(counts.dtype, np.float64))
            np.add.at(out, (..., link), counts[..., cell] * w)
            return out
        import torch

        dev = counts.device
        out = torch.zeros(counts.shape[:-1] + (self.n_user,), dtype=counts.dtype, device=dev)
        part = counts[..., torch.as_tensor(cell, device=dev)] * torch.as_tensor(w, dtype=counts.dtype, device=dev)
        return out.index_add(counts.dim() - 1, torch.as_tensor(link, device=dev), part)

    def spread(self, counts: np.ndarray) -> np.ndarray:
        """A count per user location (``[n_user]``) as one per cell: a link's vehicles
        shared by the cells it spans by travel time (an observation of the link only)."""
        if self.identity:
            return counts
        cell, link, _ = self.cover
        out = np.zeros(len(self.model.locations))
        np.add.at(out, cell, np.asarray(counts, dtype=float)[link] * self._weights("link"))
        return out


def chains(model: Model) -> list[list[int]]:
    """The road links in maximal serial chains (see the module), each in driving order;
    every link is in exactly one (most in a chain of one)."""
    ins, outs = defaultdict(list), defaultdict(list)
    for i, e in enumerate(model.events):
        outs[e.src].append(i)
        ins[e.dst].append(i)
    nxt = {}
    for L in model.road_links:
        if len(outs[L]) == 1:
            e = model.events[outs[L][0]]
            # arrivals from L or departures onto the next link end the chain: their
            # shares of a cell's flow are fixed, so they would mix the two streams
            if e.kind == "move" and e.signal < 0 and e.diverge < 0 and len(ins[e.dst]) == 1 and e.dst != L:
                nxt[L] = e.dst
    has_prev = set(nxt.values())
    out, seen = [], set()
    for L in model.road_links:
        if L in has_prev or L in seen:
            continue
        ch = [L]
        while ch[-1] in nxt and nxt[ch[-1]] not in seen and nxt[ch[-1]] not in ch:
            ch.append(nxt[ch[-1]])
        seen.update(ch)
        out.append(ch)
    out += [[L] for L in model.road_links if L not in seen]  # links on a ring of serial links
    return out


def with_cells(model: Model) -> Cells:
    """The model with its chains cut into :func:`cell_count` cells (see the module);
    the model itself where its file says its links are memoryless."""
    M = len(model.locations)
    if not model.road_cells or model.cell_model:
        idx = np.arange(M, dtype=np.int64)
        return Cells(model, (idx, idx, np.ones(M)), M)
    dt = model.time.step_s
    locs = list(model.locations)
    events = list(model.events)
    cover = [(i, i, 1.0) for i in model.facilities]
    extra: list[Event] = []

    by_src, by_dst = defaultdict(list), defaultdict(list)
    for i, e in enumerate(model.events):
        by_src[e.src].append(i)
        by_dst[e.dst].append(i)
    for ch in chains(model):
        L = [model.locations[i] for i in ch]
        tff = np.array([l.free_flow_time_s for l in L])
        T = float(tff.sum())
        stor = sum(l.storage_veh for l in L)
        n = cell_count(replace(L[0], length_m=T, freespeed_mps=1.0, storage_veh=stor), dt, model.speed_dev)
        h = T / n if T > 0 else 0.0
        ends = np.cumsum(tff)
        starts = ends - tff
        # seconds of link i inside cell j
        ov = np.array([[max(0.0, min(ends[i], (j + 1) * h) - max(starts[i], j * h)) if h > 0 else float(j == 0)
                        for i in range(len(ch))] for j in range(n)])
        ov[:, tff <= 0] = 0.0
        if T <= 0:  # links without length: one cell that covers them all
            ov = np.ones((1, len(ch)))
        owner = ov.argmax(axis=1)
        owner[-1] = len(ch) - 1
        cell_of_start = [min(n - 1, int(starts[i] / h + 1e-9)) if h > 0 else 0 for i in range(len(ch))]
        cell_of_end = [max(0, min(n - 1, int(math.ceil(ends[i] / h - 1e-9)) - 1)) if h > 0 else 0 for i in range(len(ch))]
        cell_of_end[-1] = n - 1
        # the cells' indices: each link's last owned cell takes the link's index
        index = [-1] * n
        for j in range(n - 1, -1, -1):
            i = owner[j]
            if ch[i] not in index:
                index[j] = ch[i]
            else:
                index[j] = len(locs)
                locs.append(None)
        for j in range(n):
            span = ov[j] > 1e-12
            own = L[owner[j]]
            share = np.where(tff > 0, ov[j] / np.where(tff > 0, tff, 1.0), 0.0)
            part = replace(own, id=own.id if index[j] == ch[owner[j]] else f"{own.id}{CELL_SEP}{j}",
                           length_m=h * own.freespeed_mps if own.freespeed_mps > 0 else own.length_m / n,
                           storage_veh=float(sum(share[i] * L[i].storage_veh for i in range(len(ch)))) or stor / n,
                           flow_capacity_vps=min((L[i].flow_capacity_vps for i in range(len(ch)) if span[i]),
                                                 default=own.flow_capacity_vps))
            locs[index[j]] = part
            cover += [(index[j], ch[i], float(ov[j, i])) for i in range(len(ch)) if span[i]]
        for i, li in enumerate(ch):
            if li not in index:  # shorter than any cell it lies in: it keeps its index, empty
                locs[li] = replace(L[i], storage_veh=1.0)
        # rewire: what enters a link enters the cell where it starts; what leaves it
        # (arrivals, and the chain's turns) leaves the cell where it ends, with the
        # link's share of what passes that cell
        internal = {by_src[ch[i]][k] for i in range(len(ch) - 1) for k in range(len(by_src[ch[i]]))
                    if model.events[by_src[ch[i]][k]].dst == ch[i + 1]}
        for i, li in enumerate(ch):
            for k in by_dst[li]:
                if k not in internal:
                    events[k] = replace(events[k], dst=index[cell_of_start[i]])
        through = [1.0] * n  # share of a cell's outflow that stays on the chain
        for i, li in enumerate(ch):
            j = cell_of_end[i]
            cont = sum(model.events[k].split for k in by_src[li] if k in internal) if i < len(ch) - 1 else 0.0
            for k in by_src[li]:
                if k not in internal:
                    events[k] = replace(events[k], src=index[j], split=model.events[k].split * through[j])
            if i < len(ch) - 1:
                through[j] *= cont
        spare = sorted(internal)
        for j in range(n - 1):
            ev = Event(index[j], index[j + 1], "move", split=through[j], via=model.locations[ch[owner[j]]].id)
            if spare:
                events[spare.pop(0)] = ev
            else:
                extra.append(ev)
        # more serial links than cells: each move left over leaves one of the links that
        # cover no cell, which nobody enters, so it carries nothing
        empty = [li for li in ch if li not in index]
        for k in spare:
            events[k] = replace(model.events[k], src=empty.pop(), dst=index[0], split=1.0)
    cm = replace(model, locations=tuple(locs), events=tuple(events) + tuple(extra), cell_model=True)
    c, li, s = (np.asarray(x) for x in zip(*cover)) if cover else (np.zeros(0, np.int64),) * 3
    return Cells(cm, (c.astype(np.int64), li.astype(np.int64), s.astype(float)), M)
