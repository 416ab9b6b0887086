"""The pieces of the compiled kernel (`_kernel`): the layout of a chunk's per-lane array
W and the output columns, the counter-based noise generator, and the inline helpers of
the stages ((21), the pitch rotation, the lookup table's bilinear interpolation), plus
the two scalar passes (domain exits, Lyapunov monitor samples). Private.

numba inlines the `inline="always"` helpers into `_kernel._chunk` at its IR level, so
they cost nothing across the module boundary. Caching: numba keys a cached function on
its own file only, so after editing this module touch `_kernel.py` (or delete its
`__pycache__`) for `_chunk` and `integrate` to be recompiled with the change.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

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
def gaussian3(seed, traj, sample):
    """Three standard normals, a pure function of (seed, trajectory, sample index):
    counter-based (splitmix64 of the counters, then Box-Muller), so a draw does not
    depend on the order in which trajectories or samples are computed."""
    key = _splitmix(_splitmix(_splitmix(np.uint64(seed) ^ _GOLDEN) + np.uint64(traj))
                    + np.uint64(sample))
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
