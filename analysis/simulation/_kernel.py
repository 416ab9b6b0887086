"""Compiled batch kernel, vectorised across trajectories: a fixed-step explicit
Runge-Kutta method (tableau passed in: classical RK4 by default, or DOP853's 8th-order
weights) on the closed loop (61) + (21) (+ the lookup-table term of (56), the
practical-implementation options), with the monitors of (41), (46), (47), (55)
evaluated in the kernel. Private; call it through `analysis.simulation.core.simulate`.

Layout: structure of arrays. A chunk of LANES trajectories is one `prange` item (the
chunks spread over the cores); inside a chunk every quantity is an array over the
lanes and every arithmetic pass is an innermost loop over the lanes, without branches,
so LLVM turns it into SIMD instructions (one lane per trajectory per vector slot).
Domain exits are masks: a lane that leaves the domain is frozen and its outputs are
recorded once, in a scalar pass that runs only on steps where some lane exits.

Trigonometry: sin/cos of the pitch are rotated from the step's values by the stage
increment (Taylor series for |delta| <= 0.05, libm in a scalar pass for the rare lanes
beyond), and re-evaluated exactly every RESYNC steps; the reference and the
disturbance sinusoids are rotated by precomputed angles, likewise resynchronised.

`opts` (the practical options) and `table` (the lookup term) are None or arrays:
numba compiles one specialisation per combination and prunes every `is not None`
branch of the ones it does not need, so the plain Monte Carlo pays nothing for them.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

COMPLETED, PITCH_SINGULAR, CONTROL_BOUND, NONFINITE = 0, 1, 2, 3

# columns of the `mon` output
(MON_SUP_D, MON_MAX_E1, MON_TAIL_E1, MON_TAIL_EBAR, MON_MAX_U, MON_MAX_X2, MON_SWITCH,
 MON_MAX_UA, MON_RMS_UA, MON_MAX_RATE) = range(10)
N_MON = 10
# rows of one Lyapunov reading (lyap input, per trajectory and reading)
(LY_P00, LY_P01, LY_P02, LY_P11, LY_P12, LY_P22, LY_SD, LY_N2, LY_W2, LY_GROWTH55, LY_ALPHA,
 LY_R) = range(12)
N_LY = 12
# columns of the lyap_out output: max V/(46), max dV/dt - (41), max |dV/dt| + |(41)|,
# max ||e_bar||/(55) before the first entry into B_r
LO_46, LO_41, LO_41_SCALE, LO_55 = range(4)
N_LO = 4
FAST = {"contract", "arcp", "nsz"}  # fused multiply-add, reciprocal; no nnan/ninf: exits test isfinite
RESYNC = 64  # steps between exact re-evaluations of rotated sines and cosines
TAYLOR_MAX = 0.05  # |delta| up to which the rotation's Taylor series is exact to rounding
LANES = 64  # lanes per chunk: a compile-time constant, so every lane loop has a known trip count

# The per-lane quantities of a chunk live in one flat array W, quantity q in
# W[q : q + LANES] (q a multiple of LANES below): one base pointer and constant
# offsets, so LLVM proves the lane loops free of aliasing and vectorises them without
# runtime checks (with one numpy array per quantity it gives up past ~8 of them).
_NAMES = ("c ia ib ck cp iap ibp kp g1 g2 g3 sig freq rfc rfs rad pcw lim rate act0 msamp "
          "inve invde usc nstd0 nstd1 nstd2 y0 y1 y2 y3 y4 s2 c2 ys yc x2p dpc pcnext d0 u0 ua0 "
          "supd alive code fuzzy fail flag cnt ksamp nz0 nz1 nz2 nsc ncc uhold dlt uaprev "
          "issample tailsq tailn x1s x2s x3s ss cc dst acc0 acc1 acc2 acc3 acc4 lsup "
          "norm0 term").split()
(C_, IA, IB, CK, CP, IAP, IBP, KP, G1, G2, G3, SIG, FREQ, RFC, RFS, RAD, PCW, LIM, RATE, ACT0,
 MSAMP, INVE, INVDE, USC, NSTD0, NSTD1, NSTD2, Y0, Y1, Y2, Y3, Y4, S2, C2, YS, YC, X2P, DPC,
 PCNEXT, D0, U0, UA0, SUPD, ALIVE, CODE, FUZZY, FAIL, FLAG, CNT, KSAMP, NZ0, NZ1, NZ2, NSC, NCC,
 UHOLD, DLT, UAPREV, ISSAMPLE, TAILSQ, TAILN, X1S, X2S, X3S, SS, CC, DST, ACC0, ACC1, ACC2, ACC3,
 ACC4, LSUP, NORM0, TERM) = (LANES * i for i in range(len(_NAMES)))
MON0 = LANES * len(_NAMES)          # N_MON monitor rows
N_W = MON0 + LANES * N_MON


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def _taylor_sc(delta):
    """(sin delta, cos delta) by Taylor series to delta^7 / delta^8 (truncation < 1e-17
    for |delta| <= 0.05); no branch, so it vectorises."""
    d2 = delta * delta
    sd = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)))
    cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)))
    return sd, cd


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1, _M2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
_S30, _S27, _S31, _S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)


@njit(cache=True, inline="always")
def _splitmix(z):
    """splitmix64's finaliser: a bijective 64-bit mix (Steele, Lea & Flood 2014)."""
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


@njit(cache=True, inline="always")
def _uniform(h):
    """(0, 1) from the top 53 bits of h, never 0 (Box-Muller takes its log)."""
    return ((h >> _S11) + 0.5) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def start_keys(seed, bits):
    """(B,) uint64: each trajectory's noise key, splitmix64 chained over the seed and the
    bit patterns `bits` (B, 3) uint64 of its start x0 (core.noise_keys): a pure function of
    (seed, start), so the same start draws the same noise whatever batch, row or call it is
    in (a key of the row would tie a start's noise to its place in the batch)."""
    out = np.empty(bits.shape[0], dtype=np.uint64)
    base = _splitmix(np.uint64(seed) ^ _GOLDEN)
    for i in range(bits.shape[0]):
        key = base
        for j in range(bits.shape[1]):
            key = _splitmix(key + bits[i, j])
        out[i] = key
    return out


def noise_keys_of(seed, x0) -> np.ndarray:
    """start_keys of the starts x0 (B, 3), -0.0 read as 0.0 (the same start)."""
    bits = np.ascontiguousarray(np.asarray(x0, dtype=np.float64) + 0.0).view(np.uint64)
    return start_keys(np.uint64(seed), bits)


@njit(cache=True)
def gaussian3(key, sample):
    """Three standard normals, a pure function of (trajectory key, sample index):
    counter-based (splitmix64 of the counters, then Box-Muller), so a draw does not
    depend on the order in which trajectories or samples are computed."""
    key = _splitmix(np.uint64(key) + np.uint64(sample))
    u1 = _uniform(_splitmix(key + _GOLDEN))
    u2 = _uniform(_splitmix(key + np.uint64(2) * _GOLDEN))
    u3 = _uniform(_splitmix(key + np.uint64(3) * _GOLDEN))
    u4 = _uniform(_splitmix(key + np.uint64(4) * _GOLDEN))
    r1, r2 = math.sqrt(-2.0 * math.log(u1)), math.sqrt(-2.0 * math.log(u3))
    return (r1 * math.cos(2.0 * math.pi * u2), r1 * math.sin(2.0 * math.pi * u2),
            r2 * math.cos(2.0 * math.pi * u4))


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def _law(W, l, x1, x3, s2, c2, ys, yc):
    """Eq. (21) for the vehicle (with (64b)-(64f)) in lane l at the (measured) state
    (x1, x2, x3) with s2, c2 = sin x2, cos x2 and ys, yc = y_t, y_t'/w: v - L_f^3 h over
    L_g L_f^2 h, with the model's coefficients and the gains n_i / sigma^(4-i)."""
    c, w = W[C_ + l], W[FREQ + l]
    e1 = x1 - ys
    e2 = -c * s2 - w * yc
    e3 = -c * x3 * c2 + w * w * ys
    lf3 = c * x3 * x3 * s2 - c * c2 * (x3 * W[IA + l] + s2 * W[IB + l])
    v = -w * w * w * yc - W[G1 + l] * e1 - W[G2 + l] * e2 - W[G3 + l] * e3
    return (v - lf3) / (W[CK + l] * c2)


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def _rotated_pitch(W, out_s, out_c, new, old):
    """(sin, cos) of the pitches W[new] into W[out_s], W[out_c], rotated from (W[S2],
    W[C2]), the sine and cosine of W[old], by the increment's Taylor series; libm, in a
    scalar pass, for the lanes whose increment exceeds TAYLOR_MAX. Inlined, so the row
    offsets are constants and the lane loop vectorises."""
    nbig = 0
    for l in range(LANES):
        delta = W[new + l] - W[old + l]
        sd, cd = _taylor_sc(delta)
        a_s, a_c = W[S2 + l], W[C2 + l]
        W[out_s + l], W[out_c + l] = a_s * cd + a_c * sd, a_c * cd - a_s * sd
        big = abs(delta) > TAYLOR_MAX
        W[FLAG + l] = 1.0 if big else 0.0
        nbig += 1 if big else 0
    if nbig > 0:
        for l in range(LANES):
            if W[FLAG + l] != 0.0:
                W[out_s + l], W[out_c + l] = math.sin(W[new + l]), math.cos(W[new + l])


@njit(cache=True, inline="always")
def _top(n):
    """The largest power of 2 <= max(n - 2, 1): the first step of `_cell`'s search."""
    top = 1
    while 2 * top <= n - 2:
        top *= 2
    return top


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def _cell(x, grid, top):
    """The largest i <= len(grid) - 2 with grid[i] < x (0 if none), as searchsorted - 1
    clamped, by a branch-free binary search (so the lanes vectorise, with gathers)."""
    n = grid.shape[0]
    i = 0
    step = top
    while step > 0:
        ci = min(i + step, n - 2)
        i = ci if grid[ci] < x else i
        step >>= 1
    return i


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def _table_term(e, de, grid_e, grid_de, table, top_e, top_de):
    """Bilinear interpolation of table[i, j] on (grid_e[i], grid_de[j]) at (e, de),
    clamped at the edges (the kernel's lookup term of (56))."""
    ne, nd = grid_e.shape[0], grid_de.shape[0]
    e = min(max(e, grid_e[0]), grid_e[ne - 1])
    de = min(max(de, grid_de[0]), grid_de[nd - 1])
    i = _cell(e, grid_e, top_e)
    j = _cell(de, grid_de, top_de)
    se = (e - grid_e[i]) / (grid_e[i + 1] - grid_e[i])
    sd = (de - grid_de[j]) / (grid_de[j + 1] - grid_de[j])
    return ((1 - se) * (1 - sd) * table[i, j] + se * (1 - sd) * table[i + 1, j]
            + (1 - se) * sd * table[i, j + 1] + se * sd * table[i + 1, j + 1])


@njit(cache=True, parallel=True, error_model="numpy")
def integrate(x0, model, ctrl, ref, sin_amp, sin_freq, sin_phase, pc_val, pc_width, table,
              switch_radius, env, lyap, opts, tab_a, tab_b, tab_c, t0, h, nsteps,
              save_every, mon_every, t_tail, cos_min, u_max, tol, xs, us, uas, ds, integ,
              reason, t_exit, x_exit, n_valid, mon, env_ratio, lyap_out):
    """Integrate every trajectory of the batch, LANES at a time; outputs in place.

    Shapes (B trajectories, S = nsteps // save_every + 1 saved samples, J envelopes,
    R Lyapunov readings): x0 (B,3); model (B,4) = (c, a, b, k) of (61) as the controller
    knows them; ctrl (B,4) = (n1, n2, n3, sigma); ref (B,2) = (amplitude, frequency);
    sin_* (B,K); pc_val (B,M); pc_width (B,); table None or (grid_e (Ne,), grid_de (Nd,),
    values (Ne,Nd), scale (B,3) = (e, de, u) scales: u_table = u * bilinear(e1 / e, de1 /
    de)); switch_radius (B,) (< 0: never); env (B,J,4) = (a, b, c, f) of |e1(t)| <=
    a exp(-b t) + c sup_{s<=t} |theta(s)| + f; lyap (B,R,N_LY) the readings of (41), (46),
    (55) (rows LY_*), checked every mon_every steps; opts None or (plant (B,4), act (B,3)
    = (limit, rate, initial), sample_every (B,), noise_std (B,3), noise keys (B,) uint64) (see
    `core`); tab_a (S,S), tab_b (S,), tab_c (S,): an explicit Runge-Kutta tableau (c_0 =
    0, at most MAX_STAGES stages); t0: the start time (monitors, integrals, envelopes and
    control samples count from t0); tol: the state tolerance granted to (46) and (55).
    Outputs: xs (B,S,3), us (B,S) command, uas (B,S) applied angle, ds (B,S), integ
    (B,2), reason (B,), t_exit (B,), x_exit (B,3), n_valid (B,), mon (B,N_MON),
    env_ratio (B,J), lyap_out (B,R,N_LO).
    """
    nb = x0.shape[0]
    for ch in prange((nb + LANES - 1) // LANES):
        _chunk(ch * LANES, min(LANES, nb - ch * LANES), x0, model, ctrl, ref, sin_amp,
               sin_freq, sin_phase, pc_val, pc_width, table, switch_radius, env, lyap, opts,
               tab_a, tab_b, tab_c, t0, h, nsteps, save_every, mon_every, t_tail, cos_min,
               u_max, tol, xs, us, uas, ds, integ, reason, t_exit, x_exit, n_valid, mon,
               env_ratio, lyap_out)


@njit(cache=True, fastmath=FAST, error_model="numpy")
def _chunk(first, used, x0, model, ctrl, ref, sin_amp, sin_freq, sin_phase, pc_val,
           pc_width, table, switch_radius, env, lyap, opts, tab_a, tab_b, tab_c, t0, h,
           nsteps, save_every, mon_every, t_tail, cos_min, u_max, tol, xs, us, uas, ds,
           integ, reason, t_exit, x_exit, n_valid, mon, env_ratio, lyap_out):
    """Trajectories first .. first + used - 1 as the lanes 0 .. used - 1 of one chunk
    (lanes >= used repeat the first trajectory, dead from the start).

    One function on purpose: the per-lane state, the RK stages and the monitors must stay
    locals of one loop body for LLVM to keep them in vector registers across a step, and
    the kernel stays one module because numba's on-disk cache checks only the file that
    defines a function: a helper moved to another module could change without the
    compiled kernel noticing."""
    L = LANES
    nj = env.shape[1]
    nr = lyap.shape[1]
    nk = sin_amp.shape[1]
    nm = pc_val.shape[1]
    ns = tab_b.shape[0]
    W = np.zeros(N_W)
    row = np.empty(L, dtype=np.int64)
    for l in range(L):
        row[l] = first + (l if l < used else 0)
    # per-lane constants; the groups of variable size (sinusoids, envelopes, readings,
    # stage offsets) in their own arrays, read in their own small loops
    st_c, st_s = np.empty((ns, L)), np.empty((ns, L))          # reference at stage times
    s_amp = np.empty((nk, L))
    df_c, df_s = np.empty((nk, L)), np.empty((nk, L))          # sinusoids: one step
    dt_c, dt_s = np.empty((ns, nk, L)), np.empty((ns, nk, L))  # sinusoids: stage offsets
    sk, cs = np.empty((nk, L)), np.empty((nk, L))
    decay, env_a, env_c, env_f = (np.empty((nj, L)), np.empty((nj, L)), np.empty((nj, L)),
                                  np.empty((nj, L)))
    cur, eratio = np.ones((nj, L)), np.zeros((nj, L))
    env_den = np.empty(L)
    ly = np.empty((nr, N_LY, L))
    ly_decay46, ly_decay55 = np.empty((nr, L)), np.empty((nr, L))
    v0, cur46, cur55 = np.zeros((nr, L)), np.ones((nr, L)), np.ones((nr, L))
    outside = np.ones((nr, L))
    lo = np.zeros((nr, N_LO, L))
    kk = np.empty((ns, 5, L))   # the stage derivatives (x1, x2, x3, e1^2, theta^2)
    for l in range(L):
        b = row[l]
        W[C_ + l], W[IA + l], W[IB + l] = model[b, 0], 1.0 / model[b, 1], 1.0 / model[b, 2]
        W[CK + l] = -model[b, 0] * model[b, 3]
        W[CP + l], W[IAP + l], W[IBP + l], W[KP + l] = W[C_ + l], W[IA + l], W[IB + l], model[b, 3]
        sg = ctrl[b, 3]
        W[SIG + l] = sg
        W[G1 + l], W[G2 + l], W[G3 + l] = ctrl[b, 0] / sg**3, ctrl[b, 1] / sg**2, ctrl[b, 2] / sg
        w = ref[b, 1]
        W[FREQ + l] = w
        W[RFC + l], W[RFS + l] = math.cos(w * h), math.sin(w * h)
        W[RAD + l], W[PCW + l] = switch_radius[b], pc_width[b]
        W[LIM + l], W[RATE + l], W[ACT0 + l] = np.inf, np.inf, np.nan
        W[INVE + l], W[INVDE + l] = 1.0, 1.0
        W[Y0 + l], W[Y1 + l], W[Y2 + l] = x0[b, 0], x0[b, 1], x0[b, 2]
        W[ALIVE + l] = 1.0 if l < used else 0.0
        W[NCC + l] = 1.0
        W[ISSAMPLE + l] = 1.0
        W[PCNEXT + l] = np.inf
        W[MON0 + MON_SWITCH * L + l] = -1.0
        # rotations by the stage offsets and the step: libm once per distinct frequency
        # (a lane with its predecessor's frequency copies them; batches share frequencies)
        same = l > 0 and w == W[FREQ + l - 1]
        for si in range(ns):
            st_c[si, l] = st_c[si, l - 1] if same else math.cos(w * tab_c[si] * h)
            st_s[si, l] = st_s[si, l - 1] if same else math.sin(w * tab_c[si] * h)
        for q in range(nk):
            f = sin_freq[b, q]
            same = l > 0 and f == sin_freq[row[l - 1], q]
            for si in range(ns):
                dt_c[si, q, l] = dt_c[si, q, l - 1] if same else math.cos(f * tab_c[si] * h)
                dt_s[si, q, l] = dt_s[si, q, l - 1] if same else math.sin(f * tab_c[si] * h)
            s_amp[q, l] = sin_amp[b, q]
            df_c[q, l] = df_c[q, l - 1] if same else math.cos(f * h)
            df_s[q, l] = df_s[q, l - 1] if same else math.sin(f * h)
        for j in range(nj):
            decay[j, l] = math.exp(-env[b, j, 1] * h)
            env_a[j, l], env_c[j, l], env_f[j, l] = env[b, j, 0], env[b, j, 2], env[b, j, 3]
        for r in range(nr):
            for p in range(N_LY):
                ly[r, p, l] = lyap[b, r, p]
            ly_decay46[r, l] = math.exp(-lyap[b, r, LY_N2] / lyap[b, r, LY_W2] * mon_every * h)
            ly_decay55[r, l] = math.exp(-0.5 * lyap[b, r, LY_ALPHA] * mon_every * h)
    for r in range(nr):
        for l in range(L):
            lo[r, LO_41, l] = -np.inf
    amp = np.empty(L)
    for l in range(L):
        amp[l] = ref[row[l], 0]
    # practical options (pruned when opts is None)
    noise_keys = np.zeros(1, dtype=np.uint64)
    noise_on = False
    if opts is not None:
        plant, act, sample_every, noise_std, noise_keys = opts
        for l in range(L):
            b = row[l]
            W[CP + l], W[IAP + l] = plant[b, 0], 1.0 / plant[b, 1]
            W[IBP + l], W[KP + l] = 1.0 / plant[b, 2], plant[b, 3]
            W[LIM + l], W[RATE + l], W[ACT0 + l] = act[b, 0], act[b, 1], act[b, 2]
            W[MSAMP + l] = sample_every[b]
            W[NSTD0 + l], W[NSTD1 + l], W[NSTD2 + l] = noise_std[b, 0], noise_std[b, 1], noise_std[b, 2]
            noise_on = noise_on or noise_std[b, 0] != 0.0 or noise_std[b, 1] != 0.0 \
                or noise_std[b, 2] != 0.0
    # lookup table (pruned when table is None)
    top_e, top_de = 0, 0
    if table is not None:
        grid_e, grid_de, values, scale = table
        for l in range(L):
            b = row[l]
            W[INVE + l], W[INVDE + l], W[USC + l] = 1.0 / scale[b, 0], 1.0 / scale[b, 1], scale[b, 2]
        top_e, top_de = _top(grid_e.shape[0]), _top(grid_de.shape[0])
    b_0 = tab_b[0]
    # the nonzero h a_sj of each stage in groups of four (padded with weight 0 on a real
    # entry, whose k is finite while the lane lives: adding 0 w k changes nothing)
    nz_n = np.zeros(ns, np.int64)
    nz_j = np.zeros((ns, ns + 4), np.int64)
    nz_w = np.zeros((ns, ns + 4))
    for si in range(1, ns):
        for j in range(si):
            if tab_a[si, j] != 0.0:
                nz_j[si, nz_n[si]], nz_w[si, nz_n[si]] = j, h * tab_a[si, j]
                nz_n[si] += 1
        for m in range(nz_n[si], ns + 4):
            nz_j[si, m] = nz_j[si, 0]
    isave = 0
    n = 0
    n_alive = used
    while True:
        t = t0 + n * h
        # time functions and pitch trigonometry at t_n
        if n % RESYNC == 0:
            for l in range(L):
                W[S2 + l], W[C2 + l] = math.sin(W[Y1 + l]), math.cos(W[Y1 + l])
                W[YS + l], W[YC + l] = amp[l] * math.sin(W[FREQ + l] * t), amp[l] * math.cos(W[FREQ + l] * t)
                for q in range(nk):
                    ph = sin_freq[row[l], q] * t + sin_phase[row[l], q]
                    sk[q, l], cs[q, l] = math.sin(ph), math.cos(ph)
        else:
            _rotated_pitch(W, S2, C2, Y1, X2P)
            for l in range(L):
                a_y, a_yc = W[YS + l], W[YC + l]
                W[YS + l] = a_y * W[RFC + l] + a_yc * W[RFS + l]
                W[YC + l] = a_yc * W[RFC + l] - a_y * W[RFS + l]
            for q in range(nk):
                for l in range(L):
                    a_s, a_c = sk[q, l], cs[q, l]
                    sk[q, l] = a_s * df_c[q, l] + a_c * df_s[q, l]
                    cs[q, l] = a_c * df_c[q, l] - a_s * df_s[q, l]
        for l in range(L):
            W[X2P + l] = W[Y1 + l]
        if nm > 0:  # the piecewise-constant part: re-read only where its index moves
            tm = t + 0.5 * h
            moved = 0
            for l in range(L):
                moved += 1 if tm >= W[PCNEXT + l] else 0
            if moved > 0 or n == 0:
                for l in range(L):
                    pw = W[PCW + l]
                    if pw > 0.0 and (n == 0 or tm >= W[PCNEXT + l]):
                        k_pc = min(int(tm / pw), nm - 1)
                        W[DPC + l] = pc_val[row[l], k_pc]
                        W[PCNEXT + l] = (k_pc + 1) * pw if k_pc < nm - 1 else np.inf
        for l in range(L):
            W[D0 + l] = W[DPC + l]
        for q in range(nk):
            for l in range(L):
                W[D0 + l] += s_amp[q, l] * sk[q, l]
        # measurement noise of this control sample (options only)
        if opts is not None:
            for l in range(L):
                W[ISSAMPLE + l] = 1.0 if W[MSAMP + l] == 0.0 or W[CNT + l] == 0.0 else 0.0
            if noise_on:
                for l in range(L):
                    if W[ISSAMPLE + l] != 0.0 and W[ALIVE + l] != 0.0:
                        k_n = n if W[MSAMP + l] == 0.0 else int(W[KSAMP + l])
                        g_a, g_b, g_c = gaussian3(noise_keys[row[l]], k_n)
                        W[NZ0 + l] = W[NSTD0 + l] * g_a
                        W[NZ1 + l] = W[NSTD1 + l] * g_b
                        W[NZ2 + l] = W[NSTD2 + l] * g_c
                        W[NSC + l], W[NCC + l] = math.sin(W[NZ1 + l]), math.cos(W[NZ1 + l])
        if table is not None:  # the lookup term at the measured state, in its own pass
            for l in range(L):
                sm, xm0 = W[S2 + l], W[Y0 + l]
                if opts is not None:
                    xm0 = xm0 + W[NZ0 + l]
                    sm = W[S2 + l] * W[NCC + l] + W[C2 + l] * W[NSC + l]
                f1 = xm0 - W[YS + l]
                f2 = -W[C_ + l] * sm - W[FREQ + l] * W[YC + l]
                W[TERM + l] = W[USC + l] * _table_term(f1 * W[INVE + l], f2 * W[INVDE + l],
                                                       grid_e, grid_de, values, top_e, top_de)
        # the state at t_n is accepted: switch rule, control, exits, monitors
        n_exit = 0
        for l in range(L):
            al = W[ALIVE + l] != 0.0
            c, fr, sg = W[C_ + l], W[FREQ + l], W[SIG + l]
            y0, y1, y2, s2, c2, ys, yc = (W[Y0 + l], W[Y1 + l], W[Y2 + l], W[S2 + l], W[C2 + l],
                                          W[YS + l], W[YC + l])
            d0 = W[D0 + l]
            W[SUPD + l] = max(W[SUPD + l], abs(d0)) if al else W[SUPD + l]
            e1 = y0 - ys
            e2 = -c * s2 - fr * yc
            e3 = -c * y2 * c2 + fr * fr * ys
            ebar2 = e1 * e1 + (sg * e2) ** 2 + (sg * sg * e3) ** 2   # ||e_bar||^2: no sqrt per step
            xm0, xm2, sm, cm, ebar_m2 = y0, y2, s2, c2, ebar2
            if opts is not None:
                xm0, xm2 = y0 + W[NZ0 + l], y2 + W[NZ2 + l]
                sm = s2 * W[NCC + l] + c2 * W[NSC + l]
                cm = c2 * W[NCC + l] - s2 * W[NSC + l]
                m1 = xm0 - ys
                m2 = -c * sm - fr * yc
                m3 = -c * xm2 * cm + fr * fr * ys
                ebar_m2 = m1 * m1 + (sg * m2) ** 2 + (sg * sg * m3) ** 2
            fz = W[FUZZY + l] != 0.0
            rd = W[RAD + l]
            switch = al and rd >= 0.0 and not fz and ebar_m2 <= rd * rd
            fz = fz or switch
            W[FUZZY + l] = 1.0 if fz else 0.0
            W[MON0 + MON_SWITCH * L + l] = t if switch else W[MON0 + MON_SWITCH * L + l]
            # (21) at the measured state; the lookup term of (56) once switched on
            u = _law(W, l, xm0, xm2, sm, cm, ys, yc)
            if table is not None:
                u = u + W[TERM + l] if fz else u
            ok = abs(c2) >= cos_min and abs(cm) >= cos_min
            if opts is not None:
                u = u if W[ISSAMPLE + l] != 0.0 else W[UHOLD + l]
            cd0 = (PITCH_SINGULAR if not ok else NONFINITE if not math.isfinite(u) else
                   CONTROL_BOUND if abs(u) > u_max else COMPLETED)
            W[U0 + l] = u
            ua = u
            if opts is not None:
                W[UHOLD + l] = u
                ua = min(max(u, -W[LIM + l]), W[LIM + l])
                rt = W[RATE + l]
                if rt < np.inf:
                    first_dlt = W[ACT0 + l] if not math.isnan(W[ACT0 + l]) else ua
                    nxt = W[DLT + l] + min(max(ua - W[DLT + l], -rt * h), rt * h)
                    ua = first_dlt if n == 0 else nxt
                    W[DLT + l] = ua
            W[UA0 + l] = ua
            W[CODE + l] = cd0 if al else W[CODE + l]
            n_exit += 1 if al and cd0 != COMPLETED else 0
            # monitors at t_n
            ae1 = abs(e1)
            mx = MON0 + MON_MAX_E1 * L + l
            W[mx] = max(W[mx], ae1) if al else W[mx]
            mx = MON0 + MON_MAX_X2 * L + l
            W[mx] = max(W[mx], abs(y1)) if al else W[mx]
            good = al and cd0 == COMPLETED
            mx = MON0 + MON_MAX_U * L + l
            W[mx] = max(W[mx], abs(u)) if good else W[mx]
            mx = MON0 + MON_MAX_UA * L + l
            W[mx] = max(W[mx], abs(ua)) if good else W[mx]
            mx = MON0 + MON_MAX_RATE * L + l
            W[mx] = max(W[mx], abs(ua - W[UAPREV + l]) / h) if good and n > 0 else W[mx]
            W[UAPREV + l] = ua if good else W[UAPREV + l]
            in_tail = good and t >= t_tail
            W[TAILSQ + l] += ua * ua if in_tail else 0.0
            W[TAILN + l] += 1.0 if in_tail else 0.0
            tl = al and t >= t_tail and math.isfinite(ebar2)
            mx = MON0 + MON_TAIL_E1 * L + l
            W[mx] = max(W[mx], ae1) if tl else W[mx]
            mx = MON0 + MON_TAIL_EBAR * L + l   # the square until the end
            W[mx] = max(W[mx], ebar2) if tl else W[mx]
            k0, k1 = -W[CP + l] * s2, y2
            k2 = y2 * W[IAP + l] + s2 * W[IBP + l] + W[KP + l] * ua + d0
            k3, k4 = e1 * e1, d0 * d0
            kk[0, 0, l], kk[0, 1, l], kk[0, 2, l], kk[0, 3, l], kk[0, 4, l] = k0, k1, k2, k3, k4
            W[ACC0 + l], W[ACC1 + l], W[ACC2 + l] = 0.0 + b_0 * k0, 0.0 + b_0 * k1, 0.0 + b_0 * k2
            W[ACC3 + l], W[ACC4 + l] = 0.0 + b_0 * k3, 0.0 + b_0 * k4
            W[FAIL + l] = COMPLETED
        for j in range(nj):  # (47): divide only on steps where some lane's ratio may grow
            grow = 0
            for l in range(L):
                den = max(env_a[j, l] * cur[j, l] + env_c[j, l] * W[SUPD + l] + env_f[j, l], 1e-300)
                cur[j, l] *= decay[j, l]
                ae1 = abs(W[Y0 + l] - W[YS + l])
                upd = W[ALIVE + l] != 0.0 and ae1 > 0.0 and ae1 >= eratio[j, l] * den
                env_den[l] = den
                W[FLAG + l] = 1.0 if upd else 0.0
                grow += 1 if upd else 0
            if grow > 0:
                for l in range(L):
                    r_new = abs(W[Y0 + l] - W[YS + l]) / env_den[l]
                    eratio[j, l] = max(eratio[j, l], r_new) if W[FLAG + l] != 0.0 else eratio[j, l]
        if nr > 0 and n % mon_every == 0:
            _lyapunov_sample(W, nr, t - t0, n == 0, ly, ly_decay46, ly_decay55, tol, v0, cur46,
                             cur55, outside, lo)
        if n % save_every == 0:
            for l in range(used):
                if W[ALIVE + l] != 0.0:
                    b = row[l]
                    xs[b, isave, 0], xs[b, isave, 1], xs[b, isave, 2] = W[Y0 + l], W[Y1 + l], W[Y2 + l]
                    ok_l = W[CODE + l] == COMPLETED
                    us[b, isave] = W[U0 + l] if ok_l else 0.0  # no control at an exit sample
                    uas[b, isave] = W[UA0 + l] if ok_l else 0.0
                    ds[b, isave] = W[D0 + l]
            isave += 1
        if n_exit > 0:
            n_alive -= _exits(W, used, row, t, isave, reason, t_exit, x_exit, n_valid, integ)
        if n == nsteps or n_alive == 0:
            break
        # one Runge-Kutta step from t_n to t_n + h; stage 0 is kk[0]
        for si in range(1, ns):
            for l in range(L):
                W[X1S + l], W[X2S + l], W[X3S + l] = W[Y0 + l], W[Y1 + l], W[Y2 + l]
            for g in range(0, nz_n[si], 4):  # four tableau entries per pass, in j order
                j0, j1, j2, j3 = nz_j[si, g], nz_j[si, g + 1], nz_j[si, g + 2], nz_j[si, g + 3]
                w0, w1, w2, w3 = nz_w[si, g], nz_w[si, g + 1], nz_w[si, g + 2], nz_w[si, g + 3]
                for l in range(L):
                    x1, x2, x3 = W[X1S + l], W[X2S + l], W[X3S + l]
                    x1 += w0 * kk[j0, 0, l]
                    x2 += w0 * kk[j0, 1, l]
                    x3 += w0 * kk[j0, 2, l]
                    x1 += w1 * kk[j1, 0, l]
                    x2 += w1 * kk[j1, 1, l]
                    x3 += w1 * kk[j1, 2, l]
                    x1 += w2 * kk[j2, 0, l]
                    x2 += w2 * kk[j2, 1, l]
                    x3 += w2 * kk[j2, 2, l]
                    x1 += w3 * kk[j3, 0, l]
                    x2 += w3 * kk[j3, 1, l]
                    x3 += w3 * kk[j3, 2, l]
                    W[X1S + l], W[X2S + l], W[X3S + l] = x1, x2, x3
            _rotated_pitch(W, SS, CC, X2S, Y1)
            for l in range(L):
                W[DST + l] = W[DPC + l]
            for q in range(nk):
                for l in range(L):
                    W[DST + l] += s_amp[q, l] * (sk[q, l] * dt_c[si, q, l] + cs[q, l] * dt_s[si, q, l])
            if table is not None:  # the lookup term at the stage's measured state
                for l in range(L):
                    yss = W[YS + l] * st_c[si, l] + W[YC + l] * st_s[si, l]
                    ycs = W[YC + l] * st_c[si, l] - W[YS + l] * st_s[si, l]
                    x1, sn = W[X1S + l], W[SS + l]
                    if opts is not None:
                        x1 = x1 + W[NZ0 + l]
                        sn = W[SS + l] * W[NCC + l] + W[CC + l] * W[NSC + l]
                    f1 = x1 - yss
                    f2 = -W[C_ + l] * sn - W[FREQ + l] * ycs
                    W[TERM + l] = W[USC + l] * _table_term(f1 * W[INVE + l], f2 * W[INVDE + l],
                                                           grid_e, grid_de, values, top_e,
                                                           top_de)
            ch_s = tab_c[si] * h
            b_s = tab_b[si]
            for l in range(L):  # stage si: the control at the stage state, exit tests
                ys, yc = W[YS + l], W[YC + l]
                yss = ys * st_c[si, l] + yc * st_s[si, l]
                ycs = yc * st_c[si, l] - ys * st_s[si, l]
                x1, x3, sn, cn = W[X1S + l], W[X3S + l], W[SS + l], W[CC + l]
                pitch_bad = abs(cn) < cos_min or cn * W[C2 + l] <= 0.0  # near or across cos x2 = 0
                if opts is not None:
                    x1, x3 = x1 + W[NZ0 + l], x3 + W[NZ2 + l]
                    sn = W[SS + l] * W[NCC + l] + W[CC + l] * W[NSC + l]
                    cn = W[CC + l] * W[NCC + l] - W[SS + l] * W[NSC + l]
                    pitch_bad = pitch_bad or abs(cn) < cos_min
                u = _law(W, l, x1, x3, sn, cn, yss, ycs)
                if table is not None:
                    u = u + W[TERM + l] if W[FUZZY + l] != 0.0 else u
                if opts is not None:  # sampled data: the command held from its sample
                    u = W[UHOLD + l] if W[MSAMP + l] > 0.0 else u
                cd = (PITCH_SINGULAR if pitch_bad else NONFINITE if not math.isfinite(u) else
                      CONTROL_BOUND if abs(u) > u_max else COMPLETED)
                if opts is not None:
                    u = min(max(u, -W[LIM + l]), W[LIM + l])
                    rt = W[RATE + l]
                    if rt < np.inf:
                        u = W[DLT + l] + min(max(u - W[DLT + l], -rt * ch_s), rt * ch_s)
                d = W[DST + l]
                before = W[FAIL + l] == COMPLETED
                W[FAIL + l] = cd if before else W[FAIL + l]
                fresh = before and cd == COMPLETED and W[ALIVE + l] != 0.0
                W[SUPD + l] = max(W[SUPD + l], abs(d)) if fresh else W[SUPD + l]
                x3t, st = W[X3S + l], W[SS + l]
                es1 = W[X1S + l] - yss
                k0, k1 = -W[CP + l] * st, x3t
                k2 = x3t * W[IAP + l] + st * W[IBP + l] + W[KP + l] * u + d
                k3, k4 = es1 * es1, d * d
                kk[si, 0, l], kk[si, 1, l], kk[si, 2, l] = k0, k1, k2
                kk[si, 3, l], kk[si, 4, l] = k3, k4
                W[ACC0 + l] += b_s * k0
                W[ACC1 + l] += b_s * k1
                W[ACC2 + l] += b_s * k2
                W[ACC3 + l] += b_s * k3
                W[ACC4 + l] += b_s * k4
        for l in range(L):  # the pitch at the step's end, for its exit test
            W[X2S + l] = W[Y1 + l] + h * W[ACC1 + l]
        _rotated_pitch(W, SS, CC, X2S, Y1)
        n_fail = 0
        for l in range(L):
            z0, z1, z2 = W[Y0 + l] + h * W[ACC0 + l], W[Y1 + l] + h * W[ACC1 + l], W[Y2 + l] + h * W[ACC2 + l]
            z3, z4 = W[Y3 + l] + h * W[ACC3 + l], W[Y4 + l] + h * W[ACC4 + l]
            finite = (math.isfinite(z0) and math.isfinite(z1) and math.isfinite(z2)
                      and math.isfinite(z3) and math.isfinite(z4))
            cn = W[CC + l]
            f = W[FAIL + l]
            f = f if f != COMPLETED else NONFINITE if not finite else \
                PITCH_SINGULAR if abs(cn) < cos_min or cn * W[C2 + l] <= 0.0 else COMPLETED
            al = W[ALIVE + l] != 0.0
            go = al and f == COMPLETED
            W[CODE + l] = f if al else W[CODE + l]
            n_fail += 1 if al and f != COMPLETED else 0
            W[Y0 + l] = z0 if go else W[Y0 + l]
            W[Y1 + l] = z1 if go else W[Y1 + l]
            W[Y2 + l] = z2 if go else W[Y2 + l]
            W[Y3 + l] = z3 if go else W[Y3 + l]
            W[Y4 + l] = z4 if go else W[Y4 + l]
        if n_fail > 0:
            n_alive -= _exits(W, used, row, t, isave, reason, t_exit, x_exit, n_valid, integ)
        if opts is not None:
            for l in range(L):
                cnt = W[CNT + l] + 1.0
                roll = cnt == W[MSAMP + l]
                W[KSAMP + l] += 1.0 if roll else 0.0
                W[CNT + l] = 0.0 if roll else cnt
        n += 1
    t_end = t0 + n * h
    for l in range(used):
        b = row[l]
        if W[ALIVE + l] != 0.0:  # completed
            reason[b] = COMPLETED
            t_exit[b] = t_end
            n_valid[b] = isave
            x_exit[b, 0], x_exit[b, 1], x_exit[b, 2] = W[Y0 + l], W[Y1 + l], W[Y2 + l]
            integ[b, 0], integ[b, 1] = W[Y3 + l], W[Y4 + l]
        for m in range(N_MON):
            mon[b, m] = W[MON0 + m * L + l]
        mon[b, MON_SUP_D] = W[SUPD + l]
        mon[b, MON_TAIL_EBAR] = math.sqrt(W[MON0 + MON_TAIL_EBAR * L + l])
        tn = W[TAILN + l]
        mon[b, MON_RMS_UA] = math.sqrt(W[TAILSQ + l] / tn) if tn > 0 else 0.0
        for j in range(nj):
            env_ratio[b, j] = eratio[j, l]
        for r in range(nr):
            for p in range(N_LO):
                lyap_out[b, r, p] = lo[r, p, l]
        # hold the last accepted sample so no slot is left uninitialised
        last = n_valid[b] - 1
        for s in range(n_valid[b], xs.shape[1]):
            for i in range(3):
                xs[b, s, i] = xs[b, last, i]
            us[b, s], uas[b, s], ds[b, s] = us[b, last], uas[b, last], ds[b, last]


@njit(cache=True, fastmath=FAST, error_model="numpy")
def _exits(W, used, row, t, isave, reason, t_exit, x_exit, n_valid, integ):
    """Record the lanes that leave the domain at t (state y at t); returns how many."""
    gone = 0
    for l in range(used):
        if W[ALIVE + l] != 0.0 and W[CODE + l] != COMPLETED:
            b = row[l]
            reason[b] = int(W[CODE + l])
            t_exit[b] = t
            n_valid[b] = isave
            x_exit[b, 0], x_exit[b, 1], x_exit[b, 2] = W[Y0 + l], W[Y1 + l], W[Y2 + l]
            integ[b, 0], integ[b, 1] = W[Y3 + l], W[Y4 + l]
            W[ALIVE + l] = 0.0
            gone += 1
    return gone


@njit(cache=True, fastmath=FAST, error_model="numpy")
def _lyapunov_sample(W, nr, t, first, ly, ly_decay46, ly_decay55, tol, v0, cur46, cur55,
                     outside, lo):
    """(41), (46), (55) at one monitor sample t (from t0), for every reading r:
    V = sd e_bar^T P e_bar (37), dV/dt = 2 sd de_bar/dt^T P e_bar with de_bar/dt from the
    plant's (61) at the applied angle and theta(t_n)."""
    L = LANES
    for l in range(L):
        W[LSUP + l] = max(W[LSUP + l], abs(W[D0 + l])) if W[ALIVE + l] != 0.0 else W[LSUP + l]
    for r in range(nr):
        for l in range(L):
            w, sg, c = W[FREQ + l], W[SIG + l], W[C_ + l]
            y0, y2, s2, c2, ys, yc = (W[Y0 + l], W[Y2 + l], W[S2 + l], W[C2 + l], W[YS + l],
                                      W[YC + l])
            d0 = W[D0 + l]
            e1 = y0 - ys
            e2 = -c * s2 - w * yc
            e3 = -c * y2 * c2 + w * w * ys
            b1, b2, b3 = e1, sg * e2, sg * sg * e3
            x3dot = y2 * W[IAP + l] + s2 * W[IBP + l] + W[KP + l] * W[UA0 + l] + d0
            q1 = -W[CP + l] * s2 - w * yc
            q2 = -c * c2 * y2 + w * w * ys
            q3 = -c * c2 * x3dot + c * y2 * y2 * s2 + w * w * w * yc
            db1, db2, db3 = q1, sg * q2, sg * sg * q3
            p00, p01, p02 = ly[r, LY_P00, l], ly[r, LY_P01, l], ly[r, LY_P02, l]
            p11, p12, p22 = ly[r, LY_P11, l], ly[r, LY_P12, l], ly[r, LY_P22, l]
            pe1 = p00 * b1 + p01 * b2 + p02 * b3
            pe2 = p01 * b1 + p11 * b2 + p12 * b3
            pe3 = p02 * b1 + p12 * b2 + p22 * b3
            sd = ly[r, LY_SD, l]
            vv = sd * (b1 * pe1 + b2 * pe2 + b3 * pe3)
            vdot = 2.0 * sd * (db1 * pe1 + db2 * pe2 + db3 * pe3)
            nsq = b1 * b1 + b2 * b2 + b3 * b3
            rhs41 = -ly[r, LY_N2, l] * nsq + 0.5 * d0 * d0
            al = W[ALIVE + l] != 0.0
            v0[r, l] = vv if first else v0[r, l]
            nrm = math.sqrt(nsq)
            if r == 0:
                W[NORM0 + l] = nrm if first else W[NORM0 + l]
            w2 = ly[r, LY_W2, l]
            lsup = W[LSUP + l]
            rhs46 = v0[r, l] * cur46[r, l] + w2 / (2.0 * ly[r, LY_N2, l]) * lsup * lsup
            slack = 2.0 * math.sqrt(w2 * vv) * tol + w2 * tol * tol
            cur46[r, l] *= ly_decay46[r, l]
            lo[r, LO_46, l] = max(lo[r, LO_46, l], vv / (rhs46 + slack)) if al else lo[r, LO_46, l]
            lo[r, LO_41, l] = max(lo[r, LO_41, l], vdot - rhs41) if al else lo[r, LO_41, l]
            lo[r, LO_41_SCALE, l] = (max(lo[r, LO_41_SCALE, l], abs(vdot) + abs(rhs41)) if al
                                     else lo[r, LO_41_SCALE, l])
            out = outside[r, l] != 0.0 and nrm > ly[r, LY_R, l]
            outside[r, l] = (1.0 if out else 0.0) if al else outside[r, l]
            bound = ly[r, LY_GROWTH55, l] * W[NORM0 + l] * cur55[r, l]
            cur55[r, l] *= ly_decay55[r, l]
            lo[r, LO_55, l] = (max(lo[r, LO_55, l], nrm / (bound + tol)) if al and out
                               else lo[r, LO_55, l])
