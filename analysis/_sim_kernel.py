"""Compiled batch kernel: classical RK4 on the closed loop (61) + (21) (+ optional
additive lookup-table term for (56)).  Private; call it through
`analysis.simulation.simulate`, which validates shapes and wraps the outputs.

One trajectory per `prange` iteration, so a batch spreads over the cores. The
integrated state is augmented with z1' = e1^2 and z2' = theta^2, so the two
integrals of (49) are as accurate as the state (RK4, order 4).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

COMPLETED, PITCH_SINGULAR, CONTROL_BOUND, NONFINITE = 0, 1, 2, 3

# columns of the `mon` output
MON_SUP_D, MON_MAX_E1, MON_TAIL_E1, MON_TAIL_EBAR, MON_MAX_U, MON_MAX_X2, MON_SWITCH = range(7)
N_MON = 7


@njit(cache=True, inline="always")
def _disturbance(b, t, t_mid, sin_amp, sin_freq, sin_phase, pc_val, pc_width):
    """theta(t): a sum of sinusoids at t plus a piecewise-constant table read at the
    step's midpoint t_mid (so a jump on the step grid is integrated exactly)."""
    d = 0.0
    for k in range(sin_amp.shape[1]):
        d += sin_amp[b, k] * math.sin(sin_freq[b, k] * t + sin_phase[b, k])
    w = pc_width[b]
    if w > 0.0:
        i = int(t_mid / w)
        m = pc_val.shape[1]
        if i >= m:
            i = m - 1
        d += pc_val[b, i]
    return d


@njit(cache=True, inline="always")
def _bilinear(e, de, grid_e, grid_de, table):
    """Bilinear interpolation of table[i, j] on (grid_e[i], grid_de[j]), clamped at the edges."""
    ne, nd = grid_e.shape[0], grid_de.shape[0]
    e = min(max(e, grid_e[0]), grid_e[ne - 1])
    de = min(max(de, grid_de[0]), grid_de[nd - 1])
    i = np.searchsorted(grid_e, e) - 1
    j = np.searchsorted(grid_de, de) - 1
    i = min(max(i, 0), ne - 2)
    j = min(max(j, 0), nd - 2)
    se = (e - grid_e[i]) / (grid_e[i + 1] - grid_e[i])
    sd = (de - grid_de[j]) / (grid_de[j + 1] - grid_de[j])
    return ((1 - se) * (1 - sd) * table[i, j] + se * (1 - sd) * table[i + 1, j]
            + (1 - se) * sd * table[i, j + 1] + se * sd * table[i + 1, j + 1])


@njit(cache=True, inline="always")
def _errors(x1, x2, x3, t, c, amp, freq):
    """e = xi - (y, y', y'') with xi = (h, L_f h, L_f^2 h) of (64e)-(64f)."""
    ys, yc = amp * math.sin(freq * t), amp * math.cos(freq * t)
    return (x1 - ys, -c * math.sin(x2) - freq * yc, -c * x3 * math.cos(x2) + freq * freq * ys)


@njit(cache=True, inline="always")
def _control(x1, x2, x3, t, c, a, bb, k, n1, n2, n3, sig, amp, freq, cos_min,
             fuzzy_on, grid_e, grid_de, table):
    """Eq. (21) for the vehicle, plus the lookup-table term of (56) when fuzzy_on.

    Returns (u, ok): ok is False where |cos x2| < cos_min (u is then 0).
    """
    s2, c2 = math.sin(x2), math.cos(x2)
    if abs(c2) < cos_min:
        return 0.0, False
    ys, yc = amp * math.sin(freq * t), amp * math.cos(freq * t)
    w2 = freq * freq
    e1 = x1 - ys
    e2 = -c * s2 - freq * yc
    e3 = -c * x3 * c2 + w2 * ys
    lf3 = c * x3 * x3 * s2 - c * c2 * (x3 / a + s2 / bb)
    v = -w2 * freq * yc - n1 / sig**3 * e1 - n2 / sig**2 * e2 - n3 / sig * e3
    u = (-lf3 + v) / (-c * k * c2)
    if fuzzy_on:
        u += _bilinear(e1, e2, grid_e, grid_de, table)
    return u, True


@njit(cache=True, parallel=True)
def integrate(x0, model, ctrl, ref, sin_amp, sin_freq, sin_phase, pc_val, pc_width,
              grid_e, grid_de, table, switch_radius, env, h, nsteps, save_every, t_tail,
              cos_min, u_max, xs, us, ds, integ, reason, t_exit, x_exit, n_valid, mon,
              env_ratio):
    """Integrate every trajectory of the batch; outputs are written in place.

    Shapes (B trajectories, S = nsteps // save_every + 1 saved samples, J envelopes):
    x0 (B,3); model (B,4) = (c, a, b, k) of (61); ctrl (B,4) = (n1, n2, n3, sigma);
    ref (B,2) = (amplitude, frequency); sin_* (B,K); pc_val (B,M); pc_width (B,);
    grid_e (Ne,), grid_de (Nd,), table (Ne,Nd); switch_radius (B,) (< 0: never);
    env (B,J,3) = (a, b, c) of |e1(t)| <= a exp(-b t) + c sup_{s<=t} |theta(s)|.
    Outputs: xs (B,S,3), us (B,S), ds (B,S), integ (B,2), reason (B,), t_exit (B,),
    x_exit (B,3), n_valid (B,), mon (B,N_MON), env_ratio (B,J).
    """
    nb = x0.shape[0]
    nj = env.shape[1]
    for b in prange(nb):
        c, a, bb, k = model[b, 0], model[b, 1], model[b, 2], model[b, 3]
        n1, n2, n3, sig = ctrl[b, 0], ctrl[b, 1], ctrl[b, 2], ctrl[b, 3]
        amp, freq = ref[b, 0], ref[b, 1]
        y = np.empty(5)
        y[0], y[1], y[2], y[3], y[4] = x0[b, 0], x0[b, 1], x0[b, 2], 0.0, 0.0
        kk = np.empty((4, 5))
        stage = np.empty(5)
        fuzzy_on = False
        rad = switch_radius[b]
        sup_d = 0.0
        for m in range(N_MON):
            mon[b, m] = 0.0
        mon[b, MON_SWITCH] = -1.0
        for j in range(nj):
            env_ratio[b, j] = 0.0
        code = COMPLETED
        t = 0.0
        isave = 0
        n = 0
        while True:
            t = n * h
            t_mid = t + 0.5 * h
            # the state y at t_n is accepted: switch rule, monitors, samples
            e1, e2, e3 = _errors(y[0], y[1], y[2], t, c, amp, freq)
            ebar = math.sqrt(e1 * e1 + (sig * e2) ** 2 + (sig * sig * e3) ** 2)
            if rad >= 0.0 and not fuzzy_on and ebar <= rad:
                fuzzy_on = True
                mon[b, MON_SWITCH] = t
            u0, ok = _control(y[0], y[1], y[2], t, c, a, bb, k, n1, n2, n3, sig, amp, freq,
                              cos_min, fuzzy_on, grid_e, grid_de, table)
            d0 = _disturbance(b, t, t_mid, sin_amp, sin_freq, sin_phase, pc_val, pc_width)
            sup_d = max(sup_d, abs(d0))
            if not ok:
                code = PITCH_SINGULAR
            elif not (abs(u0) <= u_max):
                code = CONTROL_BOUND
            ae1 = abs(e1)
            mon[b, MON_MAX_E1] = max(mon[b, MON_MAX_E1], ae1)
            mon[b, MON_MAX_X2] = max(mon[b, MON_MAX_X2], abs(y[1]))
            if code == COMPLETED:
                mon[b, MON_MAX_U] = max(mon[b, MON_MAX_U], abs(u0))
            if t >= t_tail:
                mon[b, MON_TAIL_E1] = max(mon[b, MON_TAIL_E1], ae1)
                mon[b, MON_TAIL_EBAR] = max(mon[b, MON_TAIL_EBAR], ebar)
            for j in range(nj):
                den = env[b, j, 0] * math.exp(-env[b, j, 1] * t) + env[b, j, 2] * sup_d
                if ae1 > 0.0:
                    env_ratio[b, j] = max(env_ratio[b, j], ae1 / max(den, 1e-300))
            if n % save_every == 0:
                xs[b, isave, 0], xs[b, isave, 1], xs[b, isave, 2] = y[0], y[1], y[2]
                us[b, isave] = u0 if ok else 0.0
                ds[b, isave] = d0
                isave += 1
            if n == nsteps or code != COMPLETED:
                break
            # one RK4 step from t_n to t_n + h; stage 0 reuses (u0, d0)
            for s in range(4):
                if s == 0:
                    for i in range(5):
                        stage[i] = y[i]
                    u, d, ts = u0, d0, t
                else:
                    fac = 1.0 if s == 3 else 0.5
                    ts = t + fac * h
                    for i in range(5):
                        stage[i] = y[i] + fac * h * kk[s - 1, i]
                    u, ok = _control(stage[0], stage[1], stage[2], ts, c, a, bb, k, n1, n2,
                                     n3, sig, amp, freq, cos_min, fuzzy_on, grid_e, grid_de,
                                     table)
                    if not ok:
                        code = PITCH_SINGULAR
                        break
                    if not (abs(u) <= u_max):
                        code = CONTROL_BOUND
                        break
                    d = _disturbance(b, ts, t_mid, sin_amp, sin_freq, sin_phase, pc_val,
                                     pc_width)
                    sup_d = max(sup_d, abs(d))
                es1 = stage[0] - amp * math.sin(freq * ts)
                kk[s, 0] = -c * math.sin(stage[1])
                kk[s, 1] = stage[2]
                kk[s, 2] = stage[2] / a + math.sin(stage[1]) / bb + k * u + d
                kk[s, 3] = es1 * es1
                kk[s, 4] = d * d
            if code != COMPLETED:
                break
            finite = True
            for i in range(5):
                stage[i] = y[i] + h / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
                if not math.isfinite(stage[i]):
                    finite = False
            if not finite:
                code = NONFINITE
                break
            for i in range(5):
                y[i] = stage[i]
            n += 1
        reason[b] = code
        t_exit[b] = t
        n_valid[b] = isave
        for i in range(3):
            x_exit[b, i] = y[i]
        integ[b, 0], integ[b, 1] = y[3], y[4]
        mon[b, MON_SUP_D] = sup_d
        # hold the last accepted sample so no slot is left uninitialised
        for s in range(isave, xs.shape[1]):
            for i in range(3):
                xs[b, s, i] = xs[b, isave - 1, i]
            us[b, s] = us[b, isave - 1]
            ds[b, s] = ds[b, isave - 1]
