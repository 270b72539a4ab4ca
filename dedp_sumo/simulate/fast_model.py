"""What the fused (numba) simulator needs besides its kernels
(:mod:`dedp_sumo.simulate.fast_kernels`): whether numba imports (``AVAILABLE``; the
torch path is the fallback, with a one-line notice), the choice of implementation
(:func:`resolve_impl`), and the model as the tuple of numpy arrays the kernels take
(:func:`flat_model`).
"""
from __future__ import annotations

import logging
import os

import numpy as np
import torch

log = logging.getLogger(__name__)

try:
    import numba
    from numba import njit

    AVAILABLE = True
except ImportError:  # the torch path stays the reference and the fallback
    numba = None
    AVAILABLE = False

    def njit(*args, **kwargs):
        if args and callable(args[0]):
            return args[0]
        return lambda f: f

#: as dynamics.BIG: a finite stand-in for an infinite capacity or storage
BIG = 1e12

_warned: set[str] = set()


def fused_possible(device: torch.device, what: str) -> bool:
    """Whether the fused path can serve ``what`` on ``device`` (numba imported, CPU);
    says once, in one line, why not when the CPU would have used it."""
    if device.type != "cpu":
        return False
    if not AVAILABLE:
        if what not in _warned:
            _warned.add(what)
            log.warning("%s: numba is not installed; using the torch path", what)
        return False
    return True


#: overrides the default (None) choice process-wide, e.g. to run a whole suite on torch
IMPL_ENV = "DEDP_SUMO_SAMPLER"


def resolve_impl(impl: str | None, device: torch.device, what: str) -> str:
    """``impl`` ("torch", "fused" or None for the default: ``$DEDP_SUMO_SAMPLER`` if set,
    else fused on the CPU and torch on other devices) -> the implementation to run;
    fused falls back to torch where numba does not import."""
    if impl is None:
        impl = os.environ.get(IMPL_ENV) or "fused"
        if impl == "fused" and device.type != "cpu":
            impl = "torch"
    if impl not in (None, "torch", "fused"):
        raise ValueError(f"{what}: impl {impl!r}; choose 'torch' or 'fused'")
    if impl == "torch":
        return "torch"
    if impl == "fused" and device.type != "cpu":
        raise ValueError(f"{what}: the fused path runs on the CPU, not {device}; use impl='torch'")
    return "fused" if fused_possible(device, what) else "torch"


def flat_model(cm, dep_of_loc: torch.Tensor) -> tuple:
    """The model arrays the kernels take, cached on ``cm`` per ``dep_of_loc``:

    ``(src, dst, is_link, p_ff, cap, sto, dep_of_loc, sig_ev, sig_ph, is_signal, K,
    in_ptr, in_ev, out_ptr, out_ev, sig_cap)`` (``dep_of_loc[m]`` past the last departure
    control: none); ``in_ev[in_ptr[j]:in_ptr[j+1]]`` are the events into ``j`` and
    ``out_ev[out_ptr[m]:out_ptr[m+1]]`` those out of ``m``, each in ascending order."""
    key = tuple(dep_of_loc.tolist())
    cache = cm.__dict__.setdefault("_fast_flat", {})
    if key in cache:
        return cache[key]
    f64 = lambda t: np.ascontiguousarray(t.detach().cpu().to(torch.float64).numpy())
    i64 = lambda t: np.ascontiguousarray(t.detach().cpu().to(torch.int64).numpy())
    src, dst = i64(cm.src), i64(cm.dst)

    def csr(loc):  # events grouped by location, stable: ascending event index within each
        ptr = np.zeros(cm.M + 1, dtype=np.int64)
        np.add.at(ptr, loc + 1, 1)
        return np.cumsum(ptr), np.argsort(loc, kind="stable").astype(np.int64)

    (in_ptr, in_ev), (out_ptr, out_ev) = csr(dst), csr(src)
    arrays = (src, dst, np.ascontiguousarray(cm.is_link.cpu().numpy().astype(np.bool_)),
              f64(cm.p_ff), np.minimum(f64(cm.cap_step), BIG), np.minimum(f64(cm.storage), BIG), i64(dep_of_loc),
              i64(cm.ev_phase_e), i64(cm.ev_phase_p),
              np.ascontiguousarray(cm.signal_event.cpu().numpy().astype(np.bool_)), i64(cm.K),
              in_ptr, in_ev, out_ptr, out_ev, np.minimum(f64(cm.sig_cap), BIG))
    cache[key] = arrays
    return arrays


def flat_controls(task) -> tuple:
    """The action -> controls map of a residual :class:`~dedp_sumo.learners.task.DedpTask`
    as the kernels take it, cached on the task:

    ``(curve [H, n_dep], dep_pos, split0 [E], div_events, div_seg, div_total,
    base_div_logit, phase_signal, base_sig_logit, sig_free, phase_min, phase_max,
    offsets [3], scales [3])``: offsets are where the departures', routes' and
    signals' actions start in ``a`` (-1: not controlled), scales what one unit of
    action moves (steps of the departure curve, logits)."""
    cached = task.__dict__.get("_fast_controls")
    if cached is not None and cached[0] is task.curve:
        return cached[1]
    cm, cmap = task.cm, task.cmap
    f64 = lambda t: np.ascontiguousarray(t.detach().cpu().to(torch.float64).numpy())
    i64 = lambda t: np.ascontiguousarray(t.detach().cpu().to(torch.int64).numpy())
    offs = np.array([task.segments[k].start if k in task.segments else -1 for k in ("departures", "routes", "signals")],
                    dtype=np.int64)
    scales = np.array([task.scale["departures"] / cm.dt, task.scale["routes"], task.scale["signals"]])
    arrays = (np.ascontiguousarray(f64(task.curve).T), i64(cmap.dep_pos), f64(cm.split0), i64(cmap.div_events),
              i64(cmap.div_seg), f64(cmap.div_total), f64(cmap.base_div_logit), i64(cm.phase_signal),
              f64(cmap.base_sig_logit), f64(cmap.sig_free), f64(cm.phase_min), f64(cm.phase_max), offs, scales)
    task.__dict__["_fast_controls"] = (task.curve, arrays)
    return arrays
