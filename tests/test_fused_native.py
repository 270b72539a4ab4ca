"""The fused engine's C++ kernels (inference/native.py) against its numba kernels.

A line-for-line port, built without FMA contraction or fast-math: on every case of
tests/test_fused_engine.py and on SynthTown, both forward passes' outputs (marginals,
means, departures, flows, normalisers) and both adjoints' gradients, from the same
inputs and random upstream gradients, agree to 1e-12 relative (each array against
its largest entry); measured, they are bitwise equal.  The loader refuses an array
of the wrong dtype or order, naming it.  Skipped where the extension is not built
(``python setup.py build_ext --inplace``).
"""
from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")
pytest.importorskip("dedp_sumo.inference._fused_native")

from test_fused_engine import CASES, MODELS, _id, _on, _setup  # noqa: E402

from dedp_sumo.inference import fused, fused_kernels, native  # noqa: E402
from dedp_sumo.inference.ep import begin_pass  # noqa: E402
from dedp_sumo.inference.fused_layout import Work  # noqa: E402

TOL = 1e-12


def _rel(a, b):
    """max |a - b| relative to b's largest entry (0 for empty arrays)."""
    if not b.size:
        return 0.0
    return float(np.abs(a - b).max() / max(float(np.abs(b).max()), 1e-300))


def _inputs(eng, pol):
    """(Static, Work, alpha0, split, green, dep) of a fused pass, as _FusedPass.forward builds them."""
    begin_pass(pol)
    p = fused.plan(_on(eng, "fused"), pol, None)
    assert isinstance(p, tuple), p
    fe, (planned, split, green, dep) = p
    return fe.static._replace(planned=bool(planned)), fe.work, fe.alpha0, fused._np(split), fused._np(green), fused._np(dep)


def _forward(kern, st, w, alpha0, sp, gr, dp):
    H, nan = sp.shape[0], lambda *shape: np.full(shape, np.nan)  # what the pass leaves unwritten shows
    out = dict(alphas=nan(H + 1, st.NS), means=nan(H + 1, st.M), departed=nan(H + 1, st.D), flows=nan(H, st.E),
               zs=nan(H, st.M))
    kern.forward_pass(st, w, alpha0, sp, gr, dp, *out.values())
    return out


def _adjoint(kern, st, w, fw, sp, gr, dp, up):
    g = dict(g_split=np.zeros_like(sp), g_green=np.zeros_like(gr), g_dep=np.zeros_like(dp))
    kern.adjoint_pass(st, w, *fw.values(), sp, gr, dp, *up, *g.values())
    return g


def _compare(eng, pol, seed=0):
    """{output: relative difference} of both forward passes and both adjoints (fed
    the same forward outputs, numba's), each on its own copy of the workspace."""
    st, w, alpha0, sp, gr, dp = _inputs(eng, pol)
    w_nb, w_cc = Work(*[x.copy() for x in w]), Work(*[x.copy() for x in w])
    f_nb = _forward(fused_kernels, st, w_nb, alpha0, sp, gr, dp)
    # first with the other release rule: the cached structs take the second call's flag
    _forward(native, st._replace(planned=not st.planned), w_cc, alpha0, sp, gr, dp)
    f_cc = _forward(native, st, w_cc, alpha0, sp, gr, dp)
    err = {k: _rel(f_cc[k], f_nb[k]) for k in f_nb}
    rng = np.random.default_rng(seed)
    up = [rng.standard_normal(f_nb[k].shape) for k in ("means", "departed", "flows")]
    g_nb = _adjoint(fused_kernels, st, w_nb, f_nb, sp, gr, dp, up)
    g_cc = _adjoint(native, st, w_cc, f_nb, sp, gr, dp, up)
    err.update({k: _rel(g_cc[k], g_nb[k]) for k in g_nb})
    bitwise = all(np.array_equal(f_cc[k], f_nb[k]) for k in f_nb) and all(np.array_equal(g_cc[k], g_nb[k]) for k in g_nb)
    assert float(np.abs(f_nb["flows"]).max()) > 0 and max(float(np.abs(g).max(initial=0.0)) for g in g_nb.values()) > 0
    return err, bitwise


@pytest.mark.parametrize("case", CASES, ids=_id)
def test_native_passes_agree_with_numba(case):
    name, cycle, dep_prob = case
    _, eng, pol = _setup(MODELS[name](), cycle=cycle, dep_prob=dep_prob)
    err, bitwise = _compare(eng, pol)
    print(f"\n{_id(case)}: {'bitwise' if bitwise else ''} " + ", ".join(f"{k} {v:.1e}" for k, v in err.items()))
    assert all(v <= TOL for v in err.values()), err


@pytest.fixture(scope="module")
def synthtown():
    from pathlib import Path

    from dedp_sumo.importers.matsim import import_matsim

    st = Path(__file__).resolve().parents[1] / "networks" / "synthtown"
    model = import_matsim(st / "network.xml", st / "plans.xml", sample_factor=0.2, step_s=120.0)
    _, eng, pol = _setup(model)
    return eng, pol


def test_native_passes_agree_with_numba_on_synthtown(synthtown):
    err, bitwise = _compare(*synthtown)
    print(f"\nsynthtown: {'bitwise' if bitwise else ''} " + ", ".join(f"{k} {v:.1e}" for k, v in err.items()))
    assert all(v <= TOL for v in err.values()), err


def test_a_wrongly_typed_array_is_refused_by_name():
    _, eng, pol = _setup(MODELS["signal"]())
    st, w, alpha0, sp, gr, dp = _inputs(eng, pol)
    H = sp.shape[0]
    good = dict(alphas=np.empty((H + 1, st.NS)), means=np.empty((H + 1, st.M)), departed=np.empty((H + 1, st.D)),
                flows=np.empty((H, st.E)), zs=np.empty((H, st.M)))
    bad = [("alphas", np.empty((H + 1, st.NS), np.int32)), ("alphas", np.empty((st.NS, H + 1)).T),
           ("means", np.empty((H + 1, st.M), np.float32))]
    for name, x in bad:
        with pytest.raises(TypeError, match=name):
            native.forward_pass(st, w, alpha0, sp, gr, dp, **{**good, name: x})
    ro = np.empty((H, st.E))
    ro.flags.writeable = False
    with pytest.raises(TypeError, match="flows"):
        native.forward_pass(st, w, alpha0, sp, gr, dp, **{**good, "flows": ro})
    with pytest.raises(TypeError, match="split"):
        native.forward_pass(st, w, alpha0, sp[:, ::-1], gr, dp, **good)
    with pytest.raises(ValueError, match="zs"):
        native.forward_pass(st, w, alpha0, sp, gr, dp, **{**good, "zs": np.empty((H + 1, st.M))})
    with pytest.raises(TypeError, match="Work.leave"):  # the workspace's arrays too
        native.forward_pass(st, w._replace(leave=w.leave.astype(np.float32)), alpha0, sp, gr, dp, **good)
    native.forward_pass(st, w, alpha0, sp, gr, dp, **good)  # and the right ones pass
    assert np.isfinite(good["means"]).all()
