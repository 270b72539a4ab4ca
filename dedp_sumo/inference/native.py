"""The fused engine's C++ kernels (``fused_native.cpp``), drop-in twins of
:func:`~dedp_sumo.inference.fused_kernels.forward_pass` and ``adjoint_pass``.

The extension ``_fused_native`` is an empty module that setup.py builds where a C++
compiler is found; importing this module raises ImportError where it was not built.
The kernels are reached through ctypes: the Static and Work namedtuples become the C
structs of the same fields (pointers to their arrays), built once per workspace and
cached, so that a call costs microseconds.  Every array is checked (dtype, C order,
writable where written; the pass arrays' shapes too) before its pointer goes to C: a
wrong one raises TypeError (ValueError for a wrong shape) naming it, instead of being
copied.  As with numba, the tables' and workspace's lengths are trusted (fused.py
builds them).
"""
from __future__ import annotations

import ctypes
import operator
import os
import threading

import numpy as np

from dedp_sumo.inference import _fused_native
from dedp_sumo.inference.fused_layout import Static, Work

# in a checkout, a source edited (or checked out) after the build would run stale code
_SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fused_native.cpp")
if os.path.isfile(_SRC) and os.path.getmtime(_SRC) > os.path.getmtime(_fused_native.__file__):
    raise ImportError(f"stale: {_fused_native.__file__} is older than {_SRC}; rebuild it with python setup.py build_ext --inplace")

_LIB = ctypes.CDLL(_fused_native.__file__)

_I8, _F8, _B1 = np.dtype(np.int64), np.dtype(np.float64), np.dtype(np.bool_)
_CT = {_I8: ctypes.POINTER(ctypes.c_int64), _F8: ctypes.POINTER(ctypes.c_double), _B1: ctypes.POINTER(ctypes.c_uint8)}

#: Static's scalars, and its arrays' dtypes (the rest are int64); Work's int64 arrays
_SCALARS = {"M": ctypes.c_int64, "E": ctypes.c_int64, "P": ctypes.c_int64, "D": ctypes.c_int64, "NS": ctypes.c_int64,
            "SL": ctypes.c_int64, "GM": ctypes.c_int64, "has_g": ctypes.c_uint8, "planned": ctypes.c_uint8}
_STATIC_F8 = {"p_ff", "capc", "ev_cap", "recv", "link_cap", "link_stor", "binom", "grid_w0", "grid_w1"}
_STATIC_B1 = {"is_link", "ev_sig", "ev_fast", "loc_fast"}
_WORK_I8 = {"lo", "hi", "glo", "ghi"}
_STATIC_DT = {f: _F8 if f in _STATIC_F8 else _B1 if f in _STATIC_B1 else _I8 for f in Static._fields if f not in _SCALARS}
_WORK_DT = {f: _I8 if f in _WORK_I8 else _F8 for f in Work._fields}
#: the lengths the C loops need, after the namedtuple's fields
_LENGTHS = ("n_ph", "n_dep_ev", "L", "recv_ld", "binom_ld")


class _Static(ctypes.Structure):
    _fields_ = ([(f, _SCALARS[f] if f in _SCALARS else _CT[_STATIC_DT[f]]) for f in Static._fields]
                + [(f, ctypes.c_int64) for f in _LENGTHS])


class _Work(ctypes.Structure):
    _fields_ = [(f, _CT[_WORK_DT[f]]) for f in Work._fields]


_P = ctypes.c_void_p
_LIB.dedp_forward_pass.argtypes = [ctypes.POINTER(_Static), ctypes.POINTER(_Work)] + [_P] * 9 + [ctypes.c_int64]
_LIB.dedp_forward_pass.restype = None
_LIB.dedp_adjoint_pass.argtypes = [ctypes.POINTER(_Static), ctypes.POINTER(_Work)] + [_P] * 14 + [ctypes.c_int64]
_LIB.dedp_adjoint_pass.restype = None


def _check(name, x, dtype, write=False, shape=None):
    """x's address, once it is an ndarray of dtype in C order (writable where the
    kernels write it) and of the shape given."""
    if not isinstance(x, np.ndarray) or x.dtype != dtype or not x.flags.c_contiguous:
        raise TypeError(f"{name}: need a C-contiguous {dtype} array, got "
                        + (f"{x.dtype} {'C' if x.flags.c_contiguous else 'non-C'}-ordered" if isinstance(x, np.ndarray)
                           else type(x).__name__))
    if write and not x.flags.writeable:
        raise TypeError(f"{name}: a read-only array, which the kernels write")
    if shape is not None and x.shape != shape:
        raise ValueError(f"{name}: shape {x.shape}, need {shape}")
    return x.ctypes.data


_CACHE: dict = {}  # id(Work tuple) -> (Work tuple, Static arrays, Work struct, Static struct, lock)
_STATIC_ARRAYS = tuple(f for f in Static._fields if f not in _SCALARS)
_arrays = operator.itemgetter(*[Static._fields.index(f) for f in _STATIC_ARRAYS])
_scalars = operator.itemgetter(*[Static._fields.index(f) for f in _SCALARS])


def _run(fn, st, w, args, H):
    """fn(Static, Work, *args, H) with the C structs of (st, w), cached by the workspace:
    a Static made by ``_replace`` (fused.py sets ``planned`` per pass) reuses the entry
    where its arrays are the same, its scalars refilled.  ctypes releases the GIL for the
    call: a lock per workspace keeps two threads off the same one (as the GIL did numba)."""
    arrays = _arrays(st)
    hit = _CACHE.get(id(w))
    if hit is None or hit[0] is not w or not all(map(operator.is_, arrays, hit[1])):
        cw = _Work(*[ctypes.cast(_check(f"Work.{f}", x, _WORK_DT[f], write=True), _CT[_WORK_DT[f]])
                     for f, x in zip(Work._fields, w)])
        cs = _Static()
        for f, x in zip(_STATIC_ARRAYS, arrays):
            setattr(cs, f, ctypes.cast(_check(f"Static.{f}", x, _STATIC_DT[f]), _CT[_STATIC_DT[f]]))
        for f in ("recv", "binom"):
            if getattr(st, f).ndim != 2:
                raise ValueError(f"Static.{f}: need a 2-d array, got shape {getattr(st, f).shape}")
        cs.n_ph, cs.n_dep_ev, cs.L = len(st.ph_e), len(st.dep_ev), len(st.link_loc)
        cs.recv_ld, cs.binom_ld = st.recv.shape[1], st.binom.shape[1]
        if len(_CACHE) >= 16:  # the entries hold their arrays: keep a few workspaces
            _CACHE.pop(next(iter(_CACHE)))
        hit = _CACHE[id(w)] = (w, arrays, cw, cs, threading.Lock())
    cw, cs, lock = hit[2:]
    with lock:
        for f, v in zip(_SCALARS, _scalars(st)):  # cheap to refill, and planned changes per pass
            setattr(cs, f, int(v))  # int(): ctypes refuses numpy bools
        fn(ctypes.byref(cs), ctypes.byref(cw), *args, H)


def forward_pass(st, w, alpha0, split, green, dep, alphas, means, departed, flows, zs):
    """The whole horizon, as fused_kernels.forward_pass: alphas [H+1, NS], means [H+1, M],
    departed [H+1, D], flows [H, E] and the normalisers zs [H, M], written in place."""
    H = split.shape[0] if isinstance(split, np.ndarray) and split.ndim == 2 else -1
    M, E, P, D, NS = st.M, st.E, st.P, st.D, st.NS
    args = [_check("alpha0", alpha0, _F8, shape=(NS,)), _check("split", split, _F8, shape=(H, E)),
            _check("green", green, _F8, shape=(H, P)), _check("dep", dep, _F8, shape=(H, D)),
            _check("alphas", alphas, _F8, True, (H + 1, NS)), _check("means", means, _F8, True, (H + 1, M)),
            _check("departed", departed, _F8, True, (H + 1, D)), _check("flows", flows, _F8, True, (H, E)),
            _check("zs", zs, _F8, True, (H, M))]
    _run(_LIB.dedp_forward_pass, st, w, args, H)


def adjoint_pass(st, w, alphas, means, departed, flows, zs, split, green, dep, g_means, g_departed, g_flows,
                 g_split, g_green, g_dep):
    """Reverse sweep, as fused_kernels.adjoint_pass: g_split [H, E], g_green [H, P],
    g_dep [H, D] (set) from g_means [H+1, M], g_departed [H+1, D], g_flows [H, E]."""
    H = split.shape[0] if isinstance(split, np.ndarray) and split.ndim == 2 else -1
    M, E, P, D, NS = st.M, st.E, st.P, st.D, st.NS
    args = [_check("alphas", alphas, _F8, shape=(H + 1, NS)), _check("means", means, _F8, shape=(H + 1, M)),
            _check("departed", departed, _F8, shape=(H + 1, D)), _check("flows", flows, _F8, shape=(H, E)),
            _check("zs", zs, _F8, shape=(H, M)), _check("split", split, _F8, shape=(H, E)),
            _check("green", green, _F8, shape=(H, P)), _check("dep", dep, _F8, shape=(H, D)),
            _check("g_means", g_means, _F8, shape=(H + 1, M)), _check("g_departed", g_departed, _F8, shape=(H + 1, D)),
            _check("g_flows", g_flows, _F8, shape=(H, E)), _check("g_split", g_split, _F8, True, (H, E)),
            _check("g_green", g_green, _F8, True, (H, P)), _check("g_dep", g_dep, _F8, True, (H, D))]
    _run(_LIB.dedp_adjoint_pass, st, w, args, H)
