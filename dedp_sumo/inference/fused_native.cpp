// The fused engine's kernels in C++17: a line-for-line port of fused_kernels.py.
//
// Same loops in the same order, the same arithmetic order and the same branches as
// the numba kernels, so that both agree to rounding (bitwise where the compiler keeps
// to IEEE: setup.py builds without FMA contraction and without fast-math).  Python's
// min(a, b) / max(a, b) keep their tie rule (the first argument unless the second is
// strictly smaller / larger), which decides signed zeros and NaNs as numba does.
//
// The module is an empty CPython extension (so that setup.py builds and installs it
// as one); inference/native.py opens its file with ctypes and calls the two
// exported passes with the Static and Work structs below, which mirror the
// namedtuples of fused_layout.py field for field, in the same order, with the lengths
// the loops need appended to Static.

#include <Python.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(_WIN32)
#define DEDP_EXPORT extern "C" __declspec(dllexport)
#else
#define DEDP_EXPORT extern "C" __attribute__((visibility("default")))
#endif

namespace {

// fused_layout.py
constexpr double EPS = 1e-30;
constexpr double PRESENT_EPS = 1e-9;
constexpr double TINY = 1e-300;
constexpr double FLUSH = 1e-30;
constexpr double CUT = 1e-32;

}  // namespace

extern "C" {

struct Static {
    int64_t M, E, P, D, NS, SL;
    uint8_t has_g, planned;
    // per location (flat order)
    const int64_t *loc_off, *loc_S, *loc_K, *loc_fam, *loc_G, *loc_goff;
    const uint8_t* is_link;
    const double *p_ff, *capc;
    const int64_t *linkrow, *dep_of_loc;
    // per event
    const int64_t *ev_src, *ev_dst;
    const uint8_t* ev_sig;
    const double* ev_cap;
    const int64_t *ev_doff, *ev_roff, *ev_nc;
    // signal incidence
    const int64_t *ph_e, *ph_p;
    // links' acceptance
    const int64_t* link_loc;
    const double *recv, *link_cap, *link_stor;
    // departures
    const int64_t *dep_pos, *dep_ev, *dep_ctrl;
    // binomial coefficients, grids
    const double* binom;
    const int64_t *grid_k, *grid_c0, *grid_c1;
    const double *grid_w0, *grid_w1;
    const int64_t* grid_soff;
    // the moment form
    const uint8_t *ev_fast, *loc_fast;
    int64_t GM;
    // lengths: ph_e, dep_ev, link_loc; the rows of recv and binom
    int64_t n_ph, n_dep_ev, L, recv_ld, binom_ld;
};

struct Work {
    double *pdep, *pdep_raw, *gE, *gE_raw, *d, *dem, *Dm, *F, *T, *dv, *rho, *rhof, *leave, *inm;
    double *pw1, *pw2, *surv, *dprob_raw, *present;
    // adjoint
    double *g_d, *g_dem, *g_D, *g_F, *g_T, *g_rhof, *g_leave, *g_inm, *g_pdep, *g_gE, *g_flows;
    double *g_surv, *g_nxt, *g_rho;
    // the moment form
    double *m1, *racc, *l1, *aacc, *bacc, *g_kd, *mean_src;
    // the counts the loops cover
    int64_t *lo, *hi, *glo, *ghi;
};

}  // extern "C"

namespace {

// Python's (and numba's) max(a, b) and min(a, b): b only when strictly beyond a
inline double pymax(double a, double b) { return b > a ? b : a; }
inline double pymin(double a, double b) { return b < a ? b : a; }
inline int64_t pymin(int64_t a, int64_t b) { return b < a ? b : a; }

// d min(a, b) / da as torch's minimum backward (simulate/fast_kernels.py)
inline double tie(double a, double b) {
    if (a < b) return 1.0;
    if (a == b) return 0.5;
    return 0.0;
}

// out[0..n] = x^0..x^n, zero once below TINY
inline void powers(double* out, double x, int64_t n) {
    double v = 1.0;
    for (int64_t i = 0; i < n + 1; ++i) {
        out[i] = v;
        v = v * x;
        if (v < TINY) v = 0.0;
    }
}

void loc_means(const Static& st, const double* a, double* out) {
    for (int64_t i = 0; i < st.M; ++i) {
        int64_t o = st.loc_off[i];
        double s = 0.0;
        for (int64_t k = 0; k < st.loc_S[i]; ++k) s += k * a[o + k];
        out[i] = s;
    }
}

// per location, the range of counts with mass (see fused_kernels._active)
void active(const Static& st, const double* a, int64_t* lo, int64_t* hi, int64_t* glo, int64_t* ghi) {
    for (int64_t i = 0; i < st.M; ++i) {
        int64_t o = st.loc_off[i], S = st.loc_S[i];
        int64_t l = 0;
        while (l < S && a[o + l] == 0.0) ++l;
        int64_t h = S - 1;
        while (h > l && a[o + h] == 0.0) --h;
        if (l == S) { l = 0; h = -1; }
        if (st.loc_G[i] > 0) {
            if (h < l) { l = 0; h = 0; }
            int64_t so = st.grid_soff[i], go = st.loc_goff[i];
            int64_t gl = st.grid_c0[so + l], gh = st.grid_c1[so + h];
            glo[i] = gl;
            ghi[i] = gh;
            l = st.grid_k[go + gl];
            h = st.grid_k[go + gh];
        }
        lo[i] = l;
        hi[i] = h;
    }
}

inline double sending(bool link, double p_ff, double capc, int64_t k, double pdep) {
    if (link) {
        double x = k * p_ff;
        return x < capc ? x : capc;
    }
    return k * pdep;
}

// column of the acceptance tables for demand xp
inline int64_t ystar_index(double cap, double stor, int64_t SL, double xp, int64_t lo, int64_t hi) {
    double y;
    if (cap >= xp) y = std::floor(stor - xp);
    else y = -1.0;
    if (y < -1.0) y = -1.0;
    if (y > SL - 1) y = SL - 1.0;
    int64_t c = static_cast<int64_t>(y) + 1;
    return c < lo ? lo : (c > hi + 1 ? hi + 1 : c);
}

// adjoint of one acceptance lookup rho = F[idx] + T[idx] / xp at demand x (row r,
// receiver j, event e): adds gr into g_F, g_T and returns d rho / d x times gr, which
// the callers add to g_D[j], less g_dem[e], and to their own demand
inline double accept_backward(const Static& st, Work& w, int64_t r, int64_t S1, int64_t SL, int64_t j, double x,
                              double gr) {
    if (!(x > 0)) {
        w.g_F[r * S1 + w.hi[j] + 1] += gr;
        return 0.0;
    }
    double xp = x > EPS ? x : EPS;
    int64_t idx = ystar_index(st.link_cap[r], st.link_stor[r], SL, xp, w.lo[j], w.hi[j]);
    w.g_F[r * S1 + idx] += gr;
    w.g_T[r * S1 + idx] += gr / xp;
    return x >= EPS ? -gr * w.T[r * S1 + idx] / (xp * xp) : 0.0;
}

// event_flows in mean field: fills w (d, dem, D, tables, rho, leave) and flows [E]
void flows_forward(const Static& st, Work& w, const double* a, const double* split, const double* green, const double* dep,
                   const double* departed, const double* mean_t, double* flows) {
    const int64_t M = st.M, E = st.E, SL = st.SL;
    active(st, a, w.lo, w.hi, w.glo, w.ghi);
    const int64_t D = st.D;
    for (int64_t c = 0; c < D; ++c) {
        if (st.planned) {
            double pres = mean_t[st.dep_pos[c]];
            w.present[c] = pres;
            double due = dep[c] - departed[c];
            double raw = pres > PRESENT_EPS ? due / (pres > PRESENT_EPS ? pres : PRESENT_EPS) : 0.0;
            w.dprob_raw[c] = raw;
        } else {
            w.dprob_raw[c] = dep[c];
        }
    }
    for (int64_t i = 0; i < M; ++i) {
        int64_t c = st.dep_of_loc[i];
        if (c >= 0) {
            double raw = w.dprob_raw[c];
            if (st.planned) raw = pymin(pymax(raw, 0.0), 1.0);
            w.pdep_raw[i] = raw;
            w.pdep[i] = pymin(pymax(raw, 0.0), 1.0);
        } else {
            w.pdep_raw[i] = 0.0;
            w.pdep[i] = 0.0;
        }
    }
    if (st.has_g) {
        for (int64_t e = 0; e < E; ++e) w.gE_raw[e] = 0.0;
        for (int64_t q = 0; q < st.n_ph; ++q) w.gE_raw[st.ph_e[q]] += green[st.ph_p[q]];
        for (int64_t e = 0; e < E; ++e) w.gE[e] = pymin(w.gE_raw[e], 1.0);
    }
    // demand given the own count, and the expected demand
    const int64_t GM = st.GM;
    for (int64_t i = 0; i < M; ++i) {
        if (st.loc_fast[i]) {
            w.mean_src[i] = mean_t[i];
            int64_t o = st.loc_off[i], so = st.grid_soff[i], gb = i * GM;
            for (int64_t g = 0; g < GM; ++g) {
                w.m1[gb + g] = 0.0;
                w.racc[gb + g] = 0.0;
            }
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double v = k * a[o + k];
                w.m1[gb + st.grid_c0[so + k]] += st.grid_w0[so + k] * v;
                w.m1[gb + st.grid_c1[so + k]] += st.grid_w1[so + k] * v;
            }
        }
    }
    for (int64_t e = 0; e < E; ++e) {
        int64_t i = st.ev_src[e];
        if (st.ev_fast[e]) {
            w.dem[e] = split[e] * w.pdep[i] * mean_t[i];
            continue;
        }
        int64_t o = st.loc_off[i], doff = st.ev_doff[e];
        bool sig_ev = st.has_g && st.ev_sig[e];
        double gv = sig_ev ? w.gE[e] : 0.0;
        double capv = gv * st.ev_cap[e];
        double s = 0.0;
        for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
            double x = split[e] * sending(st.is_link[i], st.p_ff[i], st.capc[i], k, w.pdep[i]);
            if (sig_ev) x = pymin(pymin(x, gv * split[e] * k * st.p_ff[i]), capv);
            w.d[doff + k] = x;
            s += a[o + k] * x;
        }
        w.dem[e] = s;
    }
    for (int64_t i = 0; i < M; ++i) w.Dm[i] = 0.0;
    for (int64_t e = 0; e < E; ++e) w.Dm[st.ev_dst[e]] += w.dem[e];
    // acceptance tables over the receiver's counts with mass: columns lo..hi+1
    const int64_t S1 = SL + 1;
    for (int64_t r = 0; r < st.L; ++r) {
        int64_t i = st.link_loc[r];
        int64_t o = st.loc_off[i], l = w.lo[i], h = w.hi[i];
        double cum = 0.0;
        w.F[r * S1 + l] = 0.0;
        for (int64_t y = l; y < h + 1; ++y) {
            cum += a[o + y];
            w.F[r * S1 + y + 1] = cum;
        }
        double tail = 0.0;
        w.T[r * S1 + h + 1] = 0.0;
        for (int64_t y = h; y > l - 1; --y) {
            tail += a[o + y] * st.recv[r * st.recv_ld + y];
            w.T[r * S1 + y] = tail;
        }
    }
    for (int64_t i = 0; i < M; ++i) {
        int64_t o = st.loc_off[i];
        for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) w.leave[o + k] = 0.0;
    }
    for (int64_t e = 0; e < E; ++e) {
        int64_t i = st.ev_src[e], j = st.ev_dst[e];
        int64_t o = st.loc_off[i], doff = st.ev_doff[e];
        int64_t nc = st.ev_nc[e];
        double s = 0.0;
        if (st.ev_fast[e]) {  // the moment form
            int64_t r = st.linkrow[j];
            int64_t roff = st.ev_roff[e];
            double base = w.Dm[j] - w.dem[e];
            int64_t goff = st.loc_goff[i], gb = i * GM;
            double sp = split[e], pd = w.pdep[i];
            double cc = sp * pd;
            for (int64_t c = w.glo[i]; c < w.ghi[i] + 1; ++c) {
                double x = base + sp * (st.grid_k[goff + c] * pd);
                w.dv[roff + c] = x;
                double rh;
                if (x > 0) {
                    double xp = x > EPS ? x : EPS;
                    int64_t idx = ystar_index(st.link_cap[r], st.link_stor[r], SL, xp, w.lo[j], w.hi[j]);
                    rh = w.F[r * S1 + idx] + w.T[r * S1 + idx] / xp;
                } else {
                    rh = w.F[r * S1 + w.hi[j] + 1];
                }
                w.rho[roff + c] = rh;
                s += rh * w.m1[gb + c];
                w.racc[gb + c] += cc * rh;
            }
            flows[e] = cc * s;
            continue;
        }
        if (nc > 0) {
            int64_t r = st.linkrow[j];
            int64_t roff = st.ev_roff[e];
            double base = w.Dm[j] - w.dem[e];
            int64_t G = st.loc_G[i];
            int64_t c0 = G > 0 ? w.glo[i] : w.lo[i], c1 = G > 0 ? w.ghi[i] + 1 : w.hi[i] + 1;
            for (int64_t c = c0; c < c1; ++c) {
                int64_t kk = G > 0 ? st.grid_k[st.loc_goff[i] + c] : c;
                double x = base + w.d[doff + kk];
                w.dv[roff + c] = x;
                if (x > 0) {
                    double xp = x > EPS ? x : EPS;
                    int64_t idx = ystar_index(st.link_cap[r], st.link_stor[r], SL, xp, w.lo[j], w.hi[j]);
                    w.rho[roff + c] = w.F[r * S1 + idx] + w.T[r * S1 + idx] / xp;
                } else {
                    w.rho[roff + c] = w.F[r * S1 + w.hi[j] + 1];
                }
            }
            int64_t so = st.grid_soff[i];
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double rk;
                if (G > 0)
                    rk = (w.rho[roff + st.grid_c0[so + k]] * st.grid_w0[so + k]
                          + w.rho[roff + st.grid_c1[so + k]] * st.grid_w1[so + k]);
                else
                    rk = w.rho[roff + k];
                w.rhof[doff + k] = rk;
                double acc = w.d[doff + k] * rk;
                w.leave[o + k] += acc;
                s += a[o + k] * acc;
            }
        } else {
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double acc = w.d[doff + k];
                w.leave[o + k] += acc;
                s += a[o + k] * acc;
            }
        }
        flows[e] = s;
    }
    for (int64_t i = 0; i < M; ++i) {
        if (st.loc_fast[i]) {
            int64_t o = st.loc_off[i], so = st.grid_soff[i], gb = i * GM;
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k)
                w.leave[o + k] += k * (w.racc[gb + st.grid_c0[so + k]] * st.grid_w0[so + k]
                                       + w.racc[gb + st.grid_c1[so + k]] * st.grid_w1[so + k]);
        }
    }
}

inline double pin_of(double free, double inflow) {
    double mx = free > inflow ? free : inflow;
    double den = mx > EPS ? mx : EPS;
    return inflow / den;
}

void inflows(const Static& st, const double* flows, double* inm) {
    for (int64_t i = 0; i < st.M; ++i) inm[i] = 0.0;
    for (int64_t e = 0; e < st.E; ++e) inm[st.ev_dst[e]] += flows[e];
}

// a full-kernel location's survivors after thinning into surv [S]; returns the free slots
double survivors(const double* a, const double* leave, int64_t o, int64_t S, int64_t K, int64_t lo, int64_t hi,
                 const double* B, int64_t bld, double* pw1, double* pw2, double* surv) {
    for (int64_t s = 0; s < S; ++s) surv[s] = 0.0;
    for (int64_t k = lo; k < hi + 1; ++k) {
        double ak = a[o + k];
        if (ak == 0.0) continue;
        double p = leave[o + k] / (k > 1 ? k : 1);
        p = pymin(pymax(p, 0.0), 1.0);
        double q = 1.0 - p;
        powers(pw1, p > EPS ? p : EPS, k);
        powers(pw2, q > EPS ? q : EPS, k);
        for (int64_t s = 0; s < k + 1; ++s) surv[s] += ak * B[k * bld + s] * pw2[s] * pw1[k - s];
    }
    double free = 0.0;
    for (int64_t s = 0; s < S; ++s) {
        int64_t f = K - s;
        free += (f > 0 ? f : 0) * surv[s];
    }
    return free;
}

// propagate: every location's projected kernel, normalised, into out [NS]; the mass
// before the normalisation into zs [M]
void propagate_forward(const Static& st, Work& w, const double* a, const double* flows, double* out, double* zs) {
    inflows(st, flows, w.inm);
    double *pw1 = w.pw1, *pw2 = w.pw2, *surv = w.surv;
    const double* B = st.binom;
    const int64_t bld = st.binom_ld;
    for (int64_t i = 0; i < st.M; ++i) {
        int64_t o = st.loc_off[i], S = st.loc_S[i], K = st.loc_K[i];
        double inflow = w.inm[i];
        int64_t nK = K < S - 1 ? K : S - 1;
        for (int64_t k = 0; k < S; ++k) out[o + k] = 0.0;
        if (st.loc_fam[i] == 1) {  // binomial bucket: mean, then Binomial(K, m / K)
            double sv = 0.0;
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double kept = k - w.leave[o + k];
                sv += a[o + k] * (kept > 0.0 ? kept : 0.0);
            }
            double free = K - sv;
            free = free > 0.0 ? free : 0.0;
            double mean = sv + free * pin_of(free, inflow);
            double th = mean / (K > 1 ? K : 1);
            th = pymin(pymax(th, 0.0), 1.0);
            powers(pw1, th > EPS ? th : EPS, nK);
            double u = 1.0 - th;
            powers(pw2, u > EPS ? u : EPS, K);
            for (int64_t k = 0; k < nK + 1; ++k) out[o + k] = B[K * bld + k] * pw1[k] * pw2[K - k];
        } else {
            double free = survivors(a, w.leave, o, S, K, w.lo[i], w.hi[i], B, bld, pw1, pw2, surv);
            double pin = pin_of(free, inflow);
            powers(pw1, pin > EPS ? pin : EPS, nK);
            double u = 1.0 - pin;
            powers(pw2, u > EPS ? u : EPS, nK);
            for (int64_t s = 0; s < pymin(nK, w.hi[i]) + 1; ++s) {
                double sv = surv[s];
                if (sv < CUT) continue;
                int64_t F = K - s;
                double mode = F * pin;
                for (int64_t jj = 0; jj < F + 1; ++jj) {
                    double tj = B[F * bld + jj] * pw1[jj] * pw2[F - jj];
                    out[o + s + jj] += sv * tj;
                    if (tj < CUT && jj > mode) break;
                }
            }
        }
        double z = 0.0;
        for (int64_t k = 0; k < S; ++k) z += out[o + k];
        zs[i] = z;
        double zc = z > EPS ? z : EPS;
        for (int64_t k = 0; k < S; ++k) {
            double v = out[o + k] / zc;
            out[o + k] = v >= FLUSH ? v : 0.0;
        }
    }
}

// (g_free, g_inflow) of pin = inflow / max(max(free, inflow), EPS)
inline std::pair<double, double> pin_backward(double free, double inflow, double g_pin) {
    double mx = free > inflow ? free : inflow;
    double den = mx > EPS ? mx : EPS;
    double g_in = g_pin / den;
    double g_mx = mx >= EPS ? -g_pin * inflow / (den * den) : 0.0;
    if (free > inflow) return {g_mx, g_in};
    if (inflow > free) return {0.0, g_in + g_mx};
    return {0.5 * g_mx, g_in + 0.5 * g_mx};
}

// adjoint of propagate_forward: g_new into g_a (added) and w.g_leave, w.g_inm (set)
void propagate_backward(const Static& st, Work& w, const double* a, const double* anew, const double* zs,
                        const double* g_new, double* g_a) {
    double *pw1 = w.pw1, *pw2 = w.pw2, *surv = w.surv;
    const double* B = st.binom;
    const int64_t bld = st.binom_ld;
    double *gs = w.g_surv, *gn = w.g_nxt;
    for (int64_t i = 0; i < st.M; ++i) {
        int64_t o = st.loc_off[i], S = st.loc_S[i], K = st.loc_K[i];
        double inflow = w.inm[i];
        int64_t nK = K < S - 1 ? K : S - 1;
        double z = zs[i];
        double zc = z > EPS ? z : EPS;
        // normalisation: new = nxt / zc
        double dot = 0.0;
        for (int64_t k = 0; k < S; ++k) dot += g_new[o + k] * anew[o + k];
        double corr = z >= EPS ? dot / zc : 0.0;
        for (int64_t k = 0; k < S; ++k) {  // a flushed entry passes no gradient
            gn[k] = (anew[o + k] != 0.0 ? g_new[o + k] : 0.0) / zc - corr;
            w.g_leave[o + k] = 0.0;
        }
        if (st.loc_fam[i] == 1) {
            double sv = 0.0;
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double kept = k - w.leave[o + k];
                sv += a[o + k] * (kept > 0.0 ? kept : 0.0);
            }
            double free_raw = K - sv;
            double free = free_raw > 0.0 ? free_raw : 0.0;
            double pin = pin_of(free, inflow);
            double mean = sv + free * pin;
            int64_t Kc = K > 1 ? K : 1;
            double th_raw = mean / Kc;
            double th = pymin(pymax(th_raw, 0.0), 1.0);
            double tc = th > EPS ? th : EPS;
            double u = 1.0 - th;
            double uc = u > EPS ? u : EPS;
            powers(pw1, tc, nK);
            powers(pw2, uc, K);
            double gk = 0.0, gm = 0.0;
            for (int64_t k = 0; k < nK + 1; ++k) {
                double v = gn[k] * B[K * bld + k] * pw1[k] * pw2[K - k];
                gk += v * k;
                gm += v * (K - k);
            }
            double g_th = (th >= EPS ? gk / tc : 0.0) - (u >= EPS ? gm / uc : 0.0);
            double g_mean = (th_raw >= 0.0 && th_raw <= 1.0) ? g_th / Kc : 0.0;
            double g_sv = g_mean;
            double g_free = g_mean * pin;
            std::pair<double, double> gp = pin_backward(free, inflow, g_mean * free);
            g_free += gp.first;
            if (free_raw >= 0.0) g_sv -= g_free;
            w.g_inm[i] = gp.second;
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double kept = k - w.leave[o + k];
                g_a[o + k] += g_sv * (kept > 0.0 ? kept : 0.0);
                if (kept >= 0.0) w.g_leave[o + k] = -g_sv * a[o + k];
            }
        } else {
            double free = survivors(a, w.leave, o, S, K, w.lo[i], w.hi[i], B, bld, pw1, pw2, surv);
            double pin = pin_of(free, inflow);
            double pc = pin > EPS ? pin : EPS;
            double u = 1.0 - pin;
            double uc = u > EPS ? u : EPS;
            powers(pw1, pc, nK);
            powers(pw2, uc, nK);
            double g_pc = 0.0, g_uc = 0.0;
            for (int64_t s = 0; s < S; ++s) gs[s] = 0.0;
            for (int64_t s = 0; s < pymin(nK, w.hi[i]) + 1; ++s) {
                if (surv[s] < CUT) continue;  // skipped by the forward: no gradient
                int64_t F = K - s;
                double mode = F * pin;
                double U = 0.0, Vj = 0.0, Wj = 0.0;
                for (int64_t jj = 0; jj < F + 1; ++jj) {
                    double tj = B[F * bld + jj] * pw1[jj] * pw2[F - jj];
                    double v = gn[s + jj] * tj;
                    U += v;
                    Vj += v * jj;
                    Wj += v * (F - jj);
                    if (tj < CUT && jj > mode) break;
                }
                gs[s] = U;
                g_pc += surv[s] * Vj;
                g_uc += surv[s] * Wj;
            }
            double g_pin = (pin >= EPS ? g_pc / pc : 0.0) - (u >= EPS ? g_uc / uc : 0.0);
            std::pair<double, double> gp = pin_backward(free, inflow, g_pin);
            double g_free = gp.first;
            w.g_inm[i] = gp.second;
            for (int64_t s = 0; s < S; ++s) {
                int64_t f = K - s;
                gs[s] += g_free * (f > 0 ? f : 0);
            }
            // thinning: B[k, s] = C(k, s) q^s p^(k - s)
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double ak = a[o + k];
                double lv = w.leave[o + k];
                int64_t kc = k > 1 ? k : 1;
                double p_raw = lv / kc;
                double p = pymin(pymax(p_raw, 0.0), 1.0);
                double q = 1.0 - p;
                double pp = p > EPS ? p : EPS;
                double qq = q > EPS ? q : EPS;
                powers(pw1, pp, k);
                powers(pw2, qq, k);
                double U = 0.0, Vs = 0.0, Wk = 0.0;
                for (int64_t s = 0; s < k + 1; ++s) {
                    double v = gs[s] * B[k * bld + s] * pw2[s] * pw1[k - s];
                    U += v;
                    Vs += v * s;
                    Wk += v * (k - s);
                }
                g_a[o + k] += U;
                if (ak == 0.0) continue;
                double g_p = (p >= EPS ? ak * Wk / pp : 0.0) - (q >= EPS ? ak * Vs / qq : 0.0);
                if (p_raw >= 0.0 && p_raw <= 1.0) w.g_leave[o + k] = g_p / kc;
            }
        }
    }
}

// adjoint of flows_forward given w.g_leave, w.g_flows
void flows_backward(const Static& st, Work& w, const double* a, const double* split, const double* green, const double* dep,
                    const double* departed, double* g_a, double* g_split, double* g_green, double* g_dep,
                    double* g_departed) {
    (void)green;
    const int64_t M = st.M, E = st.E, SL = st.SL;
    const int64_t S1 = SL + 1;
    for (int64_t r = 0; r < st.L; ++r) {  // the columns flows_forward filled
        int64_t i = st.link_loc[r];
        for (int64_t y = w.lo[i]; y < w.hi[i] + 2; ++y) {
            w.g_F[r * S1 + y] = 0.0;
            w.g_T[r * S1 + y] = 0.0;
        }
    }
    for (int64_t i = 0; i < M; ++i) {
        w.g_D[i] = 0.0;
        w.g_pdep[i] = 0.0;
    }
    for (int64_t e = 0; e < E; ++e) {
        w.g_dem[e] = 0.0;
        w.g_gE[e] = 0.0;
    }
    const int64_t GM = st.GM;
    for (int64_t i = 0; i < M; ++i) {
        if (st.loc_fast[i]) {
            int64_t o = st.loc_off[i], so = st.grid_soff[i], gb = i * GM;
            for (int64_t g = 0; g < GM; ++g) {
                w.l1[gb + g] = 0.0;
                w.aacc[gb + g] = 0.0;
            }
            w.bacc[i] = 0.0;
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                double v = k * w.g_leave[o + k];
                w.l1[gb + st.grid_c0[so + k]] += st.grid_w0[so + k] * v;
                w.l1[gb + st.grid_c1[so + k]] += st.grid_w1[so + k] * v;
            }
        }
    }
    // flows[e] = sum_k q acc; leave[k] += acc; acc = d rhof (into links) or d
    for (int64_t e = 0; e < E; ++e) {
        int64_t i = st.ev_src[e], j = st.ev_dst[e];
        int64_t o = st.loc_off[i], doff = st.ev_doff[e];
        double gf = w.g_flows[e];
        int64_t nc = st.ev_nc[e];
        if (st.ev_fast[e]) {
            int64_t r = st.linkrow[j];
            int64_t roff = st.ev_roff[e];
            int64_t goff = st.loc_goff[i], gb = i * GM;
            double sp = split[e], pd = w.pdep[i];
            double cc = sp * pd;
            double kd = 0.0;
            for (int64_t c = w.glo[i]; c < w.ghi[i] + 1; ++c) {
                double rh = w.rho[roff + c];
                double lm = w.l1[gb + c] + gf * w.m1[gb + c];
                kd += rh * lm;
                w.aacc[gb + c] += gf * cc * rh;
                double gr = cc * lm;
                double x = w.dv[roff + c];
                double gx = accept_backward(st, w, r, S1, SL, j, x, gr);
                if (x > 0) {
                    w.g_D[j] += gx;
                    w.g_dem[e] -= gx;
                    kd += st.grid_k[goff + c] * gx;
                }
            }
            w.g_kd[e] = kd;
            continue;
        }
        for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
            double gacc = w.g_leave[o + k] + gf * a[o + k];
            if (nc > 0) {
                double rk = w.rhof[doff + k];
                g_a[o + k] += gf * w.d[doff + k] * rk;
                w.g_d[doff + k] = gacc * rk;
                w.g_rhof[doff + k] = gacc * w.d[doff + k];
            } else {
                g_a[o + k] += gf * w.d[doff + k];
                w.g_d[doff + k] = gacc;
            }
        }
        if (nc > 0) {
            int64_t r = st.linkrow[j];
            int64_t roff = st.ev_roff[e];
            int64_t G = st.loc_G[i];
            double* grho = w.g_rho;
            if (G > 0) {  // the hat interpolation, transposed
                int64_t so = st.grid_soff[i];
                for (int64_t c = 0; c < nc; ++c) grho[c] = 0.0;
                for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
                    double g = w.g_rhof[doff + k];
                    grho[st.grid_c0[so + k]] += g * st.grid_w0[so + k];
                    grho[st.grid_c1[so + k]] += g * st.grid_w1[so + k];
                }
            }
            int64_t c0 = G > 0 ? w.glo[i] : w.lo[i], c1 = G > 0 ? w.ghi[i] + 1 : w.hi[i] + 1;
            for (int64_t c = c0; c < c1; ++c) {
                double gr;
                int64_t kk;
                if (G > 0) {
                    gr = grho[c];
                    kk = st.grid_k[st.loc_goff[i] + c];
                } else {
                    gr = w.g_rhof[doff + c];
                    kk = c;
                }
                double x = w.dv[roff + c];
                double gx = accept_backward(st, w, r, S1, SL, j, x, gr);
                if (x > 0) {
                    w.g_D[j] += gx;
                    w.g_dem[e] -= gx;
                    w.g_d[doff + kk] += gx;
                }
            }
        }
    }
    // the tables' cumulative sums, back to the receivers' marginals
    for (int64_t r = 0; r < st.L; ++r) {
        int64_t i = st.link_loc[r];
        int64_t o = st.loc_off[i], l = w.lo[i], h = w.hi[i];
        double acc = 0.0;
        for (int64_t y = h; y > l - 1; --y) {
            acc += w.g_F[r * S1 + y + 1];
            g_a[o + y] += acc;
        }
        acc = 0.0;
        for (int64_t y = l; y < h + 1; ++y) {
            acc += w.g_T[r * S1 + y];
            g_a[o + y] += acc * st.recv[r * st.recv_ld + y];
        }
    }
    // D[j] = sum dem; dem[e] = sum_k q d
    for (int64_t e = 0; e < E; ++e) {
        double gdm = w.g_dem[e] + w.g_D[st.ev_dst[e]];
        int64_t i = st.ev_src[e];
        if (st.ev_fast[e]) {
            double kd = w.g_kd[e] + gdm * w.mean_src[i];
            g_split[e] += kd * w.pdep[i];
            w.g_pdep[i] += kd * split[e];
            w.bacc[i] += gdm * split[e] * w.pdep[i];
            continue;
        }
        int64_t o = st.loc_off[i], doff = st.ev_doff[e];
        for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
            w.g_d[doff + k] += gdm * a[o + k];
            g_a[o + k] += gdm * w.d[doff + k];
        }
    }
    // d = min(split sigma, g cap) (signalised) or split sigma
    for (int64_t i = 0; i < M; ++i) {
        if (st.loc_fast[i]) {
            int64_t o = st.loc_off[i], so = st.grid_soff[i], gb = i * GM;
            double bb = w.bacc[i];
            for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k)
                g_a[o + k] += k * (w.aacc[gb + st.grid_c0[so + k]] * st.grid_w0[so + k]
                                   + w.aacc[gb + st.grid_c1[so + k]] * st.grid_w1[so + k] + bb);
        }
    }
    for (int64_t e = 0; e < E; ++e) {
        if (st.ev_fast[e]) continue;
        int64_t i = st.ev_src[e];
        int64_t doff = st.ev_doff[e];
        bool sig_ev = st.has_g && st.ev_sig[e];
        double gv = sig_ev ? w.gE[e] : 0.0;
        double capv = gv * st.ev_cap[e];
        double gsp = 0.0, ggv = 0.0;
        bool link = st.is_link[i];
        for (int64_t k = w.lo[i]; k < w.hi[i] + 1; ++k) {
            double gd = w.g_d[doff + k];
            double sg = sending(st.is_link[i], st.p_ff[i], st.capc[i], k, w.pdep[i]);
            double x = split[e] * sg;
            double graw;
            if (sig_ev) {  // d = min(min(x, at), capv), ties split as torch's minimum
                double free = k * st.p_ff[i];
                double at = gv * split[e] * free;
                double t1 = tie(x, at);
                double t2 = tie(pymin(x, at), capv);
                graw = gd * t2 * t1;
                double g_at = gd * t2 * (1.0 - t1);
                gsp += g_at * gv * free;
                ggv += g_at * split[e] * free + gd * (1.0 - t2) * st.ev_cap[e];
            } else {
                graw = gd;
            }
            gsp += graw * sg;
            if (!link) w.g_pdep[i] += graw * split[e] * k;
        }
        g_split[e] += gsp;
        if (sig_ev) w.g_gE[e] += ggv;
    }
    if (st.has_g) {
        for (int64_t q = 0; q < st.n_ph; ++q) {
            int64_t e = st.ph_e[q];
            if (w.gE_raw[e] <= 1.0) g_green[st.ph_p[q]] += w.g_gE[e];
        }
    }
    // departure probabilities
    for (int64_t i = 0; i < M; ++i) {
        int64_t c = st.dep_of_loc[i];
        if (c < 0) continue;
        double raw = w.pdep_raw[i];
        if (!(raw >= 0.0 && raw <= 1.0)) continue;
        double g = w.g_pdep[i];
        if (st.planned) {
            double br = w.dprob_raw[c];
            if (!(br >= 0.0 && br <= 1.0)) continue;
            double pres = w.present[c];
            if (pres > PRESENT_EPS) {
                double g_due = g / pres;
                g_dep[c] += g_due;
                g_departed[c] -= g_due;
                double g_pres = -g * (dep[c] - departed[c]) / (pres * pres);
                int64_t io = st.loc_off[st.dep_pos[c]];
                for (int64_t k = 0; k < st.loc_S[st.dep_pos[c]]; ++k) g_a[io + k] += g_pres * k;
            }
        } else {
            g_dep[c] += g;
        }
    }
}

}  // namespace

// The whole horizon: alphas [H+1, NS], means [H+1, M], departed [H+1, D], flows [H, E],
// zs [H, M] from alpha0 [NS] and split [H, E], green [H, P], dep [H, D].
DEDP_EXPORT void dedp_forward_pass(const Static* stp, Work* wp, const double* alpha0, const double* split,
                                   const double* green, const double* dep, double* alphas, double* means,
                                   double* departed, double* flows, double* zs, int64_t H) {
    const Static& st = *stp;
    Work& w = *wp;
    const int64_t NS = st.NS, M = st.M, D = st.D, E = st.E, P = st.P;
    for (int64_t x = 0; x < NS; ++x) alphas[x] = alpha0[x];
    loc_means(st, alphas, means);
    for (int64_t c = 0; c < D; ++c) departed[c] = 0.0;
    for (int64_t t = 0; t < H; ++t) {
        flows_forward(st, w, alphas + t * NS, split + t * E, green + t * P, dep + t * D, departed + t * D,
                      means + t * M, flows + t * E);
        propagate_forward(st, w, alphas + t * NS, flows + t * E, alphas + (t + 1) * NS, zs + t * M);
        loc_means(st, alphas + (t + 1) * NS, means + (t + 1) * M);
        for (int64_t c = 0; c < D; ++c) departed[(t + 1) * D + c] = departed[t * D + c];
        for (int64_t q = 0; q < st.n_dep_ev; ++q) departed[(t + 1) * D + st.dep_ctrl[q]] += flows[t * E + st.dep_ev[q]];
    }
}

// Reverse sweep: g_split [H, E], g_green [H, P], g_dep [H, D] (set) from g_means
// [H+1, M], g_departed [H+1, D], g_flows [H, E].
DEDP_EXPORT void dedp_adjoint_pass(const Static* stp, Work* wp, const double* alphas, const double* means,
                                   const double* departed, const double* flows, const double* zs, const double* split,
                                   const double* green, const double* dep, const double* g_means,
                                   const double* g_departed, const double* g_flows, double* g_split, double* g_green,
                                   double* g_dep, int64_t H) {
    const Static& st = *stp;
    Work& w = *wp;
    const int64_t NS = st.NS, M = st.M, D = st.D, E = st.E, P = st.P;
    std::vector<double> bufA(NS, 0.0), bufA_t(NS, 0.0);
    double* gA = bufA.data();  // w.r.t. alpha_{t+1}
    double* gA_t = bufA_t.data();
    std::vector<double> gdep(D, 0.0);  // w.r.t. departed_{t+1}
    for (int64_t c = 0; c < D; ++c) gdep[c] = g_departed[H * D + c];
    std::vector<double> flows_t(E, 0.0);
    for (int64_t t = H - 1; t > -1; --t) {
        // the means of alpha_{t+1}
        for (int64_t i = 0; i < M; ++i) {
            int64_t o = st.loc_off[i];
            double gm = g_means[(t + 1) * M + i];
            for (int64_t k = 0; k < st.loc_S[i]; ++k) gA[o + k] += gm * k;
        }
        flows_forward(st, w, alphas + t * NS, split + t * E, green + t * P, dep + t * D, departed + t * D,
                      means + t * M, flows_t.data());
        inflows(st, flows + t * E, w.inm);
        for (int64_t x = 0; x < NS; ++x) gA_t[x] = 0.0;
        propagate_backward(st, w, alphas + t * NS, alphas + (t + 1) * NS, zs + t * M, gA, gA_t);
        for (int64_t e = 0; e < E; ++e) w.g_flows[e] = g_flows[t * E + e] + w.g_inm[st.ev_dst[e]];
        for (int64_t q = 0; q < st.n_dep_ev; ++q) w.g_flows[st.dep_ev[q]] += gdep[st.dep_ctrl[q]];
        for (int64_t x = 0; x < E; ++x) g_split[t * E + x] = 0.0;
        for (int64_t x = 0; x < P; ++x) g_green[t * P + x] = 0.0;
        for (int64_t x = 0; x < D; ++x) g_dep[t * D + x] = 0.0;
        flows_backward(st, w, alphas + t * NS, split + t * E, green + t * P, dep + t * D, departed + t * D, gA_t,
                       g_split + t * E, g_green + t * P, g_dep + t * D, gdep.data());
        for (int64_t c = 0; c < D; ++c) gdep[c] += g_departed[t * D + c];
        std::swap(gA, gA_t);
    }
}

// the extension module itself: empty (the kernels are reached through ctypes)
static struct PyModuleDef fused_native_module = {
    PyModuleDef_HEAD_INIT, "_fused_native",
    "The fused engine's C++ kernels (no Python methods: inference/native.py calls them through ctypes).", -1,
    nullptr, nullptr, nullptr, nullptr, nullptr};

PyMODINIT_FUNC PyInit__fused_native(void) { return PyModule_Create(&fused_native_module); }
