"""Compiled batch kernel: a fixed-step explicit Runge-Kutta method (tableau passed in:
classical RK4 by default, or DOP853's 8th-order weights) on the closed loop (61) + (21)
(+ optional additive lookup-table term for (56)).  Private; call it through
`analysis.simulation.core.simulate`, which validates shapes and wraps the outputs.

One trajectory per `prange` iteration, so a batch spreads over the cores. The
integrated state is augmented with z1' = e1^2 and z2' = theta^2, so the two
integrals of (49) are as accurate as the state (same order).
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
FAST = {"contract", "arcp", "nsz"}  # fused multiply-add, reciprocal; no nnan/ninf: exits test isfinite
RESYNC = 64  # steps between exact re-evaluations of rotated sines and cosines


@njit(cache=True, inline="always", fastmath=FAST)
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


@njit(cache=True, inline="always", fastmath=FAST)
def _sincos_shift(s, c, delta):
    """(sin(x + delta), cos(x + delta)) from s = sin x, c = cos x.

    For |delta| <= 0.05 Taylor series to delta^7 / delta^8 (truncation < 1e-17);
    otherwise libm. A stage's pitch differs from the step's by h x3 / 2 or h x3.
    """
    if abs(delta) <= 0.05:
        d2 = delta * delta
        sd = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)))
        cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)))
    else:
        sd, cd = math.sin(delta), math.cos(delta)
    return s * cd + c * sd, c * cd - s * sd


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


@njit(cache=True, inline="always", fastmath=FAST)
def _control(x1, x3, s2, c2, ys, yc, c, ia, ib, ck, g1, g2, g3, freq, fuzzy_on, grid_e,
             grid_de, table):
    """Eq. (21) for the vehicle (with (64b)-(64f)), plus the lookup-table term of (56).

    s2, c2 = sin x2, cos x2; ys, yc = y_t and y_t'/freq; ck = L_g L_f^2 h / cos x2;
    g_i = n_i / sigma^(4-i). Returns (u, e1, e2) with e2 = de1/dt.
    """
    w2 = freq * freq
    e1 = x1 - ys
    e2 = -c * s2 - freq * yc
    e3 = -c * x3 * c2 + w2 * ys
    lf3 = c * x3 * x3 * s2 - c * c2 * (x3 * ia + s2 * ib)
    v = -w2 * freq * yc - g1 * e1 - g2 * e2 - g3 * e3
    u = (v - lf3) / (ck * c2)
    if fuzzy_on:
        u += _bilinear(e1, e2, grid_e, grid_de, table)
    return u, e1, e2, e3


@njit(cache=True, parallel=True, fastmath=FAST)
def integrate(x0, model, ctrl, ref, sin_amp, sin_freq, sin_phase, pc_val, pc_width,
              grid_e, grid_de, table, switch_radius, env, tab_a, tab_b, tab_c, t0, h, nsteps,
              save_every, t_tail, cos_min, u_max, xs, us, ds, integ, reason, t_exit, x_exit,
              n_valid, mon, env_ratio):
    """Integrate every trajectory of the batch without practical options; outputs are
    written in place (`integrate_practice` with the options; this plain kernel stays
    as it was so that results without the options are unchanged bit for bit).

    One function on purpose: numba keeps the per-trajectory state, the RK stage values
    and the monitors in registers across the whole step loop only while they are locals
    of one loop body; the right-hand side and the interpolation are already separate
    `inline="always"` functions, and what remains is the bookkeeping of one step
    (exits, monitors, samples), which reads and writes those locals.

    Shapes (B trajectories, S = nsteps // save_every + 1 saved samples, J envelopes):
    x0 (B,3); model (B,4) = (c, a, b, k) of (61); ctrl (B,4) = (n1, n2, n3, sigma);
    ref (B,2) = (amplitude, frequency); sin_* (B,K); pc_val (B,M); pc_width (B,);
    grid_e (Ne,), grid_de (Nd,), table (Ne,Nd); switch_radius (B,) (< 0: never);
    env (B,J,4) = (a, b, c, f) of |e1(t)| <= a exp(-b t) + c sup_{s<=t} |theta(s)| + f;
    tab_a (S,S), tab_b (S,), tab_c (S,): an explicit Runge-Kutta tableau (c_0 = 0);
    t0: the start time (monitors, integrals and envelopes count from t0).
    Outputs: xs (B,S,3), us (B,S), ds (B,S), integ (B,2), reason (B,), t_exit (B,),
    x_exit (B,3), n_valid (B,), mon (B,N_MON), env_ratio (B,J).

    Time functions (y_t and the sinusoids) are evaluated exactly every RESYNC steps,
    rotated by precomputed angles c_s h for the stages and h between steps.
    """
    nb = x0.shape[0]
    nj = env.shape[1]
    nk = sin_amp.shape[1]
    nm = pc_val.shape[1]
    ns = tab_b.shape[0]
    for b in prange(nb):
        c, ia, ib, k = model[b, 0], 1.0 / model[b, 1], 1.0 / model[b, 2], model[b, 3]
        sig = ctrl[b, 3]
        g1, g2, g3 = ctrl[b, 0] / sig**3, ctrl[b, 1] / sig**2, ctrl[b, 2] / sig
        ck = -c * k
        amp, freq = ref[b, 0], ref[b, 1]
        rf_c, rf_s = math.cos(freq * h), math.sin(freq * h)
        st_c, st_s = np.empty(ns), np.empty(ns)      # reference rotated to stage times
        dt_c, dt_s = np.empty((ns, nk)), np.empty((ns, nk))   # sinusoids at stage times
        df_c, df_s = np.empty(nk), np.empty(nk)
        sk, cs = np.empty(nk), np.empty(nk)
        for s in range(ns):
            st_c[s], st_s[s] = math.cos(freq * tab_c[s] * h), math.sin(freq * tab_c[s] * h)
            for q in range(nk):
                dt_c[s, q] = math.cos(sin_freq[b, q] * tab_c[s] * h)
                dt_s[s, q] = math.sin(sin_freq[b, q] * tab_c[s] * h)
        for q in range(nk):
            df_c[q], df_s[q] = math.cos(sin_freq[b, q] * h), math.sin(sin_freq[b, q] * h)
        decay = np.empty(nj)
        cur = np.ones(nj)
        for j in range(nj):
            decay[j] = math.exp(-env[b, j, 1] * h)
            env_ratio[b, j] = 0.0
        y = np.empty(5)
        y[0], y[1], y[2], y[3], y[4] = x0[b, 0], x0[b, 1], x0[b, 2], 0.0, 0.0
        kk = np.empty((ns, 5))
        z = np.empty(5)
        fuzzy_on = False
        rad = switch_radius[b]
        sup_d = 0.0
        for m in range(N_MON):
            mon[b, m] = 0.0
        mon[b, MON_SWITCH] = -1.0
        tail_sq, tail_n, u_prev = 0.0, 0, 0.0
        pcw = pc_width[b]
        code = COMPLETED
        t = 0.0
        x2_prev = y[1]
        s2, c2, ys, yc = 0.0, 1.0, 0.0, amp
        isave = 0
        n = 0
        while True:
            t = t0 + n * h
            # time functions and pitch trigonometry at t_n: exact every RESYNC steps,
            # otherwise rotated from t_{n-1} (rounding drift < RESYNC * 1e-16)
            if n % RESYNC == 0:
                s2, c2 = math.sin(y[1]), math.cos(y[1])
                ys, yc = amp * math.sin(freq * t), amp * math.cos(freq * t)
                for q in range(nk):
                    sk[q] = math.sin(sin_freq[b, q] * t + sin_phase[b, q])
                    cs[q] = math.cos(sin_freq[b, q] * t + sin_phase[b, q])
            else:
                s2, c2 = _sincos_shift(s2, c2, y[1] - x2_prev)
                ys, yc = ys * rf_c + yc * rf_s, yc * rf_c - ys * rf_s
                for q in range(nk):
                    sk[q], cs[q] = (sk[q] * df_c[q] + cs[q] * df_s[q],
                                    cs[q] * df_c[q] - sk[q] * df_s[q])
            x2_prev = y[1]
            d_pc = 0.0
            if pcw > 0.0:
                d_pc = pc_val[b, min(int((t + 0.5 * h) / pcw), nm - 1)]
            d0 = d_pc
            for q in range(nk):
                d0 += sin_amp[b, q] * sk[q]
            sup_d = max(sup_d, abs(d0))
            # the state y at t_n is accepted: switch rule, control, monitors, samples
            e1 = y[0] - ys
            e2 = -c * s2 - freq * yc
            e3 = -c * y[2] * c2 + freq * freq * ys
            ebar = math.sqrt(e1 * e1 + (sig * e2) ** 2 + (sig * sig * e3) ** 2)
            if rad >= 0.0 and not fuzzy_on and ebar <= rad:
                fuzzy_on = True
                mon[b, MON_SWITCH] = t
            ok = abs(c2) >= cos_min
            u0 = 0.0
            if ok:
                u0, _, _, _ = _control(y[0], y[2], s2, c2, ys, yc, c, ia, ib, ck, g1, g2, g3,
                                       freq, fuzzy_on, grid_e, grid_de, table)
                if not math.isfinite(u0):
                    code = NONFINITE
                elif abs(u0) > u_max:
                    code = CONTROL_BOUND
            else:
                code = PITCH_SINGULAR
            ae1 = abs(e1)
            mon[b, MON_MAX_E1] = max(mon[b, MON_MAX_E1], ae1)
            mon[b, MON_MAX_X2] = max(mon[b, MON_MAX_X2], abs(y[1]))
            if code == COMPLETED:
                mon[b, MON_MAX_U] = max(mon[b, MON_MAX_U], abs(u0))
                if n > 0:
                    mon[b, MON_MAX_RATE] = max(mon[b, MON_MAX_RATE], abs(u0 - u_prev) / h)
                if t >= t_tail:
                    tail_sq += u0 * u0
                    tail_n += 1
                u_prev = u0
            if t >= t_tail and math.isfinite(ebar):
                mon[b, MON_TAIL_E1] = max(mon[b, MON_TAIL_E1], ae1)
                mon[b, MON_TAIL_EBAR] = max(mon[b, MON_TAIL_EBAR], ebar)
            for j in range(nj):
                den = env[b, j, 0] * cur[j] + env[b, j, 2] * sup_d + env[b, j, 3]
                cur[j] *= decay[j]
                if ae1 > 0.0:
                    env_ratio[b, j] = max(env_ratio[b, j], ae1 / max(den, 1e-300))
            if n % save_every == 0:
                xs[b, isave, 0], xs[b, isave, 1], xs[b, isave, 2] = y[0], y[1], y[2]
                us[b, isave] = u0 if code == COMPLETED else 0.0  # no control at an exit sample
                ds[b, isave] = d0
                isave += 1
            if n == nsteps or code != COMPLETED:
                break
            # one Runge-Kutta step from t_n to t_n + h; stage 0 reuses (u0, d0)
            for s in range(ns):
                if s == 0:
                    x1s, x2s, x3s = y[0], y[1], y[2]
                    ss, cc = s2, c2
                    u, d, yss = u0, d0, ys
                else:
                    x1s, x2s, x3s = y[0], y[1], y[2]
                    for j in range(s):
                        w = h * tab_a[s, j]
                        if w != 0.0:
                            x1s += w * kk[j, 0]
                            x2s += w * kk[j, 1]
                            x3s += w * kk[j, 2]
                    ss, cc = _sincos_shift(s2, c2, x2s - y[1])
                    if abs(cc) < cos_min or cc * c2 <= 0.0:  # near or across cos x2 = 0
                        code = PITCH_SINGULAR
                        break
                    yss = ys * st_c[s] + yc * st_s[s]
                    ycs = yc * st_c[s] - ys * st_s[s]
                    u, _, _, _ = _control(x1s, x3s, ss, cc, yss, ycs, c, ia, ib, ck, g1, g2,
                                          g3, freq, fuzzy_on, grid_e, grid_de, table)
                    if not math.isfinite(u):
                        code = NONFINITE
                        break
                    if abs(u) > u_max:
                        code = CONTROL_BOUND
                        break
                    d = d_pc
                    for q in range(nk):
                        d += sin_amp[b, q] * (sk[q] * dt_c[s, q] + cs[q] * dt_s[s, q])
                    sup_d = max(sup_d, abs(d))
                es1 = x1s - yss
                kk[s, 0] = -c * ss
                kk[s, 1] = x3s
                kk[s, 2] = x3s * ia + ss * ib + k * u + d
                kk[s, 3] = es1 * es1
                kk[s, 4] = d * d
            if code != COMPLETED:
                break
            finite = True
            for i in range(5):
                acc = 0.0
                for s in range(ns):
                    acc += tab_b[s] * kk[s, i]
                z[i] = y[i] + h * acc
                if not math.isfinite(z[i]):
                    finite = False
            if not finite:
                code = NONFINITE
                break
            _, cn = _sincos_shift(s2, c2, z[1] - y[1])
            if abs(cn) < cos_min or cn * c2 <= 0.0:  # the step ends near or across cos x2 = 0
                code = PITCH_SINGULAR
                break
            for i in range(5):
                y[i] = z[i]
            n += 1
        reason[b] = code
        t_exit[b] = t
        n_valid[b] = isave
        for i in range(3):
            x_exit[b, i] = y[i]
        integ[b, 0], integ[b, 1] = y[3], y[4]
        mon[b, MON_SUP_D] = sup_d
        mon[b, MON_MAX_UA] = mon[b, MON_MAX_U]
        mon[b, MON_RMS_UA] = math.sqrt(tail_sq / tail_n) if tail_n > 0 else 0.0
        # hold the last accepted sample so no slot is left uninitialised
        for s in range(isave, xs.shape[1]):
            for i in range(3):
                xs[b, s, i] = xs[b, isave - 1, i]
            us[b, s] = us[b, isave - 1]
            ds[b, s] = ds[b, isave - 1]


@njit(cache=True, parallel=True, fastmath=FAST)
def integrate_practice(x0, model, ctrl, ref, sin_amp, sin_freq, sin_phase, pc_val, pc_width,
              grid_e, grid_de, table, switch_radius, env, opts, tab_a, tab_b, tab_c, t0, h, nsteps, save_every, t_tail, cos_min,
              u_max, xs, us, uas, ds, integ, reason, t_exit, x_exit, n_valid, mon, env_ratio):
    """Integrate every trajectory of the batch; outputs are written in place.

    One function on purpose: numba keeps the per-trajectory state, the RK stage values
    and the monitors in registers across the whole step loop only while they are locals
    of one loop body; the right-hand side and the interpolation are already separate
    `inline="always"` functions, and what remains is the bookkeeping of one step
    (exits, monitors, samples), which reads and writes those locals.

    Shapes (B trajectories, S = nsteps // save_every + 1 saved samples, J envelopes):
    x0 (B,3); model (B,4) = (c, a, b, k) of (61) as the controller knows them; ctrl (B,4) = (n1, n2,
    n3, sigma); ref (B,2) = (amplitude, frequency); sin_* (B,K); pc_val (B,M); pc_width
    (B,); grid_e (Ne,), grid_de (Nd,), table (Ne,Nd); switch_radius (B,) (< 0: never);
    env (B,J,4) = (a, b, c, f) of |e1(t)| <= a exp(-b t) + c sup_{s<=t} |theta(s)| + f;
    opts: (plant (B,4) the coefficients of the plant that is integrated, act (B,3) = (limit,
    rate, initial) of the actuator (inf: none; initial NaN: the clipped initial
    command), sample_every (B,) steps per control sample (0: continuous), noise_std
    (B,3), noise_seed uint64); tab_a (S,S), tab_b (S,), tab_c (S,): an
    explicit Runge-Kutta tableau (c_0 = 0); t0: the start time (monitors, integrals,
    envelopes and control samples count from t0).
    Outputs: xs (B,S,3), us (B,S) command, uas (B,S) applied angle, ds (B,S), integ
    (B,2), reason (B,), t_exit (B,), x_exit (B,3), n_valid (B,), mon (B,N_MON),
    env_ratio (B,J).

    Time functions (y_t and the sinusoids) are evaluated exactly every RESYNC steps,
    rotated by precomputed angles c_s h for the stages and h between steps.

    Actuator: the applied angle is clip(command, +-limit); with a finite rate it is an
    extra state delta_n at the step ends, delta_n = delta_{n-1} + clip(target_n -
    delta_{n-1}, +-rate h), and at a stage of the step from t_n, delta_n + clip(target
    - delta_n, +-rate c_s h) (target: the clipped command there), so |d delta/dt| <=
    rate and a limiter that never binds changes nothing. Sampled data: the command is
    computed at the steps n = k sample_every from the measured state and held.
    """
    nb = x0.shape[0]
    nj = env.shape[1]
    nk = sin_amp.shape[1]
    nm = pc_val.shape[1]
    ns = tab_b.shape[0]
    for b in prange(nb):
        c, ia, ib, k = model[b, 0], 1.0 / model[b, 1], 1.0 / model[b, 2], model[b, 3]
        plant, act, sample_every, noise_std, noise_seed = opts
        cp, iap, ibp, kp = plant[b, 0], 1.0 / plant[b, 1], 1.0 / plant[b, 2], plant[b, 3]
        lim, rate, act0 = act[b, 0], act[b, 1], act[b, 2]
        msamp = sample_every[b]
        ns0, ns1, ns2 = noise_std[b, 0], noise_std[b, 1], noise_std[b, 2]
        rate_on = rate < math.inf
        noise_on = ns0 != 0.0 or ns1 != 0.0 or ns2 != 0.0
        sig = ctrl[b, 3]
        g1, g2, g3 = ctrl[b, 0] / sig**3, ctrl[b, 1] / sig**2, ctrl[b, 2] / sig
        ck = -c * k
        amp, freq = ref[b, 0], ref[b, 1]
        rf_c, rf_s = math.cos(freq * h), math.sin(freq * h)
        st_c, st_s = np.empty(ns), np.empty(ns)      # reference rotated to stage times
        dt_c, dt_s = np.empty((ns, nk)), np.empty((ns, nk))   # sinusoids at stage times
        df_c, df_s = np.empty(nk), np.empty(nk)
        sk, cs = np.empty(nk), np.empty(nk)
        for s in range(ns):
            st_c[s], st_s[s] = math.cos(freq * tab_c[s] * h), math.sin(freq * tab_c[s] * h)
            for q in range(nk):
                dt_c[s, q] = math.cos(sin_freq[b, q] * tab_c[s] * h)
                dt_s[s, q] = math.sin(sin_freq[b, q] * tab_c[s] * h)
        for q in range(nk):
            df_c[q], df_s[q] = math.cos(sin_freq[b, q] * h), math.sin(sin_freq[b, q] * h)
        decay = np.empty(nj)
        cur = np.ones(nj)
        for j in range(nj):
            decay[j] = math.exp(-env[b, j, 1] * h)
            env_ratio[b, j] = 0.0
        y = np.empty(5)
        y[0], y[1], y[2], y[3], y[4] = x0[b, 0], x0[b, 1], x0[b, 2], 0.0, 0.0
        kk = np.empty((ns, 5))
        z = np.empty(5)
        fuzzy_on = False
        rad = switch_radius[b]
        sup_d = 0.0
        for m in range(N_MON):
            mon[b, m] = 0.0
        mon[b, MON_SWITCH] = -1.0
        tail_sq, tail_n = 0.0, 0
        pcw = pc_width[b]
        code = COMPLETED
        t = 0.0
        x2_prev = y[1]
        s2, c2, ys, yc = 0.0, 1.0, 0.0, amp
        nz0, nz1, nz2 = 0.0, 0.0, 0.0     # measurement noise of the current sample
        u_hold = 0.0                      # the sampled-data command being held
        dlt = 0.0                         # the rate-limited applied angle at t_n
        ua_prev = 0.0
        isave = 0
        n = 0
        while True:
            t = t0 + n * h
            # time functions and pitch trigonometry at t_n: exact every RESYNC steps,
            # otherwise rotated from t_{n-1} (rounding drift < RESYNC * 1e-16)
            if n % RESYNC == 0:
                s2, c2 = math.sin(y[1]), math.cos(y[1])
                ys, yc = amp * math.sin(freq * t), amp * math.cos(freq * t)
                for q in range(nk):
                    sk[q] = math.sin(sin_freq[b, q] * t + sin_phase[b, q])
                    cs[q] = math.cos(sin_freq[b, q] * t + sin_phase[b, q])
            else:
                s2, c2 = _sincos_shift(s2, c2, y[1] - x2_prev)
                ys, yc = ys * rf_c + yc * rf_s, yc * rf_c - ys * rf_s
                for q in range(nk):
                    sk[q], cs[q] = (sk[q] * df_c[q] + cs[q] * df_s[q],
                                    cs[q] * df_c[q] - sk[q] * df_s[q])
            x2_prev = y[1]
            d_pc = 0.0
            if pcw > 0.0:
                d_pc = pc_val[b, min(int((t + 0.5 * h) / pcw), nm - 1)]
            d0 = d_pc
            for q in range(nk):
                d0 += sin_amp[b, q] * sk[q]
            sup_d = max(sup_d, abs(d0))
            # the state y at t_n is accepted: switch rule, control, monitors, samples
            e1 = y[0] - ys
            e2 = -c * s2 - freq * yc
            e3 = -c * y[2] * c2 + freq * freq * ys
            ebar = math.sqrt(e1 * e1 + (sig * e2) ** 2 + (sig * sig * e3) ** 2)
            sample = msamp == 0 or n % msamp == 0
            # what the controller sees: the measured state (the true one without noise)
            xm0, xm2, s2m, c2m, ebar_m = y[0], y[2], s2, c2, ebar
            if noise_on:
                if sample:
                    g0, g1n, g2n = gaussian3(noise_seed, b, n if msamp == 0 else n // msamp)
                    nz0, nz1, nz2 = ns0 * g0, ns1 * g1n, ns2 * g2n
                xm0, xm2 = y[0] + nz0, y[2] + nz2
                s2m, c2m = _sincos_shift(s2, c2, nz1)
                em1 = xm0 - ys
                em2 = -c * s2m - freq * yc
                em3 = -c * xm2 * c2m + freq * freq * ys
                ebar_m = math.sqrt(em1 * em1 + (sig * em2) ** 2 + (sig * sig * em3) ** 2)
            if rad >= 0.0 and not fuzzy_on and ebar_m <= rad:
                fuzzy_on = True
                mon[b, MON_SWITCH] = t
            ok = abs(c2) >= cos_min
            ok = ok and abs(c2m) >= cos_min
            u0 = u_hold
            if not ok:
                code = PITCH_SINGULAR
            elif sample:
                u0, _, _, _ = _control(xm0, xm2, s2m, c2m, ys, yc, c, ia, ib, ck, g1, g2, g3,
                                       freq, fuzzy_on, grid_e, grid_de, table)
                if not math.isfinite(u0):
                    code = NONFINITE
                elif abs(u0) > u_max:
                    code = CONTROL_BOUND
                u_hold = u0
            ua0 = min(max(u0, -lim), lim)
            if rate_on:
                if n == 0:
                    dlt = ua0 if math.isnan(act0) else act0
                else:
                    dlt += min(max(ua0 - dlt, -rate * h), rate * h)
                ua0 = dlt
            ae1 = abs(e1)
            mon[b, MON_MAX_E1] = max(mon[b, MON_MAX_E1], ae1)
            mon[b, MON_MAX_X2] = max(mon[b, MON_MAX_X2], abs(y[1]))
            if code == COMPLETED:
                mon[b, MON_MAX_U] = max(mon[b, MON_MAX_U], abs(u0))
                mon[b, MON_MAX_UA] = max(mon[b, MON_MAX_UA], abs(ua0))
                if n > 0:
                    mon[b, MON_MAX_RATE] = max(mon[b, MON_MAX_RATE], abs(ua0 - ua_prev) / h)
                if t >= t_tail:
                    tail_sq += ua0 * ua0
                    tail_n += 1
                ua_prev = ua0
            if t >= t_tail and math.isfinite(ebar):
                mon[b, MON_TAIL_E1] = max(mon[b, MON_TAIL_E1], ae1)
                mon[b, MON_TAIL_EBAR] = max(mon[b, MON_TAIL_EBAR], ebar)
            for j in range(nj):
                den = env[b, j, 0] * cur[j] + env[b, j, 2] * sup_d + env[b, j, 3]
                cur[j] *= decay[j]
                if ae1 > 0.0:
                    env_ratio[b, j] = max(env_ratio[b, j], ae1 / max(den, 1e-300))
            if n % save_every == 0:
                xs[b, isave, 0], xs[b, isave, 1], xs[b, isave, 2] = y[0], y[1], y[2]
                us[b, isave] = u0 if code == COMPLETED else 0.0  # no control at an exit sample
                uas[b, isave] = ua0 if code == COMPLETED else 0.0
                ds[b, isave] = d0
                isave += 1
            if n == nsteps or code != COMPLETED:
                break
            # one Runge-Kutta step from t_n to t_n + h; stage 0 reuses (u0, d0)
            for s in range(ns):
                if s == 0:
                    x1s, x2s, x3s = y[0], y[1], y[2]
                    ss, cc = s2, c2
                    u, d, yss = ua0, d0, ys
                else:
                    x1s, x2s, x3s = y[0], y[1], y[2]
                    for j in range(s):
                        w = h * tab_a[s, j]
                        if w != 0.0:
                            x1s += w * kk[j, 0]
                            x2s += w * kk[j, 1]
                            x3s += w * kk[j, 2]
                    ss, cc = _sincos_shift(s2, c2, x2s - y[1])
                    if abs(cc) < cos_min or cc * c2 <= 0.0:  # near or across cos x2 = 0
                        code = PITCH_SINGULAR
                        break
                    yss = ys * st_c[s] + yc * st_s[s]
                    ycs = yc * st_c[s] - ys * st_s[s]
                    u = u_hold
                    if msamp == 0:
                        if noise_on:
                            ssm, ccm = _sincos_shift(ss, cc, nz1)
                            if abs(ccm) < cos_min or ccm * c2m <= 0.0:
                                code = PITCH_SINGULAR
                                break
                            u, _, _, _ = _control(x1s + nz0, x3s + nz2, ssm, ccm, yss, ycs, c,
                                                  ia, ib, ck, g1, g2, g3, freq, fuzzy_on,
                                                  grid_e, grid_de, table)
                        else:
                            u, _, _, _ = _control(x1s, x3s, ss, cc, yss, ycs, c, ia, ib, ck,
                                                  g1, g2, g3, freq, fuzzy_on, grid_e, grid_de,
                                                  table)
                        if not math.isfinite(u):
                            code = NONFINITE
                            break
                        if abs(u) > u_max:
                            code = CONTROL_BOUND
                            break
                    u = min(max(u, -lim), lim)
                    if rate_on:
                        u = dlt + min(max(u - dlt, -rate * tab_c[s] * h), rate * tab_c[s] * h)
                    d = d_pc
                    for q in range(nk):
                        d += sin_amp[b, q] * (sk[q] * dt_c[s, q] + cs[q] * dt_s[s, q])
                    sup_d = max(sup_d, abs(d))
                es1 = x1s - yss
                kk[s, 0] = -cp * ss
                kk[s, 1] = x3s
                kk[s, 2] = x3s * iap + ss * ibp + kp * u + d
                kk[s, 3] = es1 * es1
                kk[s, 4] = d * d
            if code != COMPLETED:
                break
            finite = True
            for i in range(5):
                acc = 0.0
                for s in range(ns):
                    acc += tab_b[s] * kk[s, i]
                z[i] = y[i] + h * acc
                if not math.isfinite(z[i]):
                    finite = False
            if not finite:
                code = NONFINITE
                break
            _, cn = _sincos_shift(s2, c2, z[1] - y[1])
            if abs(cn) < cos_min or cn * c2 <= 0.0:  # the step ends near or across cos x2 = 0
                code = PITCH_SINGULAR
                break
            for i in range(5):
                y[i] = z[i]
            n += 1
        reason[b] = code
        t_exit[b] = t
        n_valid[b] = isave
        for i in range(3):
            x_exit[b, i] = y[i]
        integ[b, 0], integ[b, 1] = y[3], y[4]
        mon[b, MON_SUP_D] = sup_d
        mon[b, MON_RMS_UA] = math.sqrt(tail_sq / tail_n) if tail_n > 0 else 0.0
        # hold the last accepted sample so no slot is left uninitialised
        for s in range(isave, xs.shape[1]):
            for i in range(3):
                xs[b, s, i] = xs[b, isave - 1, i]
            us[b, s] = us[b, isave - 1]
            uas[b, s] = uas[b, isave - 1]
            ds[b, s] = ds[b, isave - 1]
