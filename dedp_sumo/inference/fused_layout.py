"""The fused engine's tables and constants, shared by its numba kernels
(:mod:`~dedp_sumo.inference.fused_kernels`) and its compiled C++ twin
(:mod:`~dedp_sumo.inference.native`): importing them needs neither.

Static tables travel in a namedtuple (:class:`Static`, built by ``fused.py``); the
workspace of one step in another (:class:`Work`).  The C++ structs mirror both,
field for field (``fused_native.cpp``).
"""
from __future__ import annotations

from collections import namedtuple

#: the kernel's clamps (kernel.py: ``_log``, the normalisation, pin)
EPS = 1e-30
#: backlog_fraction's clamp on the people present
PRESENT_EPS = 1e-9
#: a power table ends (zeros) below this: the terms it would hold carry no
#: probability, and denormal arithmetic is two orders of magnitude slower
TINY = 1e-300
#: a marginal's entry below this after the normalisation is set to zero, with zero
#: derivative, so that each location's loops cover only the counts with mass
FLUSH = 1e-30
#: an arrival term below this, past the binomial's mode, ends its loop: the rest are
#: smaller and together stay far below FLUSH
CUT = 1e-32

Static = namedtuple("Static", [
    "M", "E", "P", "D", "NS", "SL", "has_g", "planned",
    # per location (flat order)
    "loc_off", "loc_S", "loc_K", "loc_fam", "loc_G", "loc_goff", "is_link", "p_ff", "capc", "linkrow", "dep_of_loc",
    # per event
    "ev_src", "ev_dst", "ev_sig", "ev_cap", "ev_doff", "ev_roff", "ev_nc",
    # signal incidence
    "ph_e", "ph_p",
    # links' acceptance: location, receiving R(y) [L, SL], capacity, storage
    "link_loc", "recv", "link_cap", "link_stor",
    # departures: facility of each control, events that are departures and their control
    "dep_pos", "dep_ev", "dep_ctrl",
    # binomial coefficients C(n, k) [Smax, Smax]; grids: the counts, and per own count
    # its two hat functions (grid points c0, c1 with weights w0, w1; from grid_soff)
    "binom", "grid_k", "grid_c0", "grid_c1", "grid_w0", "grid_w1", "grid_soff",
    # the moment form (see flows_forward): events whose demand is linear in the own count
    # and whose acceptance is a hat interpolation; locations that send such events; the
    # grid's width GM (per-location moment rows)
    "ev_fast", "loc_fast", "GM",
])

Work = namedtuple("Work", [
    "pdep", "pdep_raw", "gE", "gE_raw", "d", "dem", "Dm", "F", "T", "dv", "rho", "rhof", "leave", "inm",
    "pw1", "pw2", "surv", "dprob_raw", "present",
    # adjoint
    "g_d", "g_dem", "g_D", "g_F", "g_T", "g_rhof", "g_leave", "g_inm", "g_pdep", "g_gE", "g_flows",
    "g_surv", "g_nxt", "g_rho",
    # the moment form, per location and grid point [M * GM]: sum_k W[g, k] k a_k; sum over
    # events of c rho_g; sum_k W[g, k] k g_leave_k; sum over events of g_flow c rho_g; per
    # location [M] the demand's gradient; per event [E] its sum_k k g_d[k] (less the demand's)
    "m1", "racc", "l1", "aacc", "bacc", "g_kd", "mean_src",
    # per location [M]: the first and last count the loops cover (those with mass; on a
    # grid, out to the grid points around them, glo..ghi)
    "lo", "hi", "glo", "ghi",
])
