"""What `simulate` returns: the saved trajectories of a `Batch`, their exits and monitors.

`Trajectories` holds times, states, the control u (= the stern-plane command delta_q,
rad), the disturbance theta, running monitors and an `exit` outcome per trajectory
(`Exit`: reason in REASONS, time, state), and computes the tracking errors e (9) and
e_bar (11), their derivative, and V of (37) with dV/dt for any P. Samples after an exit
hold the last accepted state and are masked by `valid`: no NaN or inf is ever returned.

Domain exits are outcomes: a trajectory stops at the last accepted step t_n when,
within the step to t_n + dt, |cos x2| < cos_min or cos x2 changes sign (the
controller's singular set cos x2 = 0 of (64b)), |u| > u_max, or u or the state
stops being finite (reasons in REASONS).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np

# `Batch` in the annotations is analysis.simulation.core.Batch, not imported: core imports
# this module (it re-exports its names), so importing core back would be a cycle.

REASONS = ("completed", "pitch_singular", "control_bound", "nonfinite")
MONITORS = ("sup_theta", "max_abs_e1", "tail_max_abs_e1", "tail_max_ebar", "max_abs_u",
            "max_abs_x2", "switch_time", "max_abs_u_applied", "rms_u", "max_abs_rate")


@dataclass(frozen=True)
class Exit:
    """How one trajectory ended: reason in REASONS, at time t with (finite) state x."""
    reason: str
    time: float
    state: tuple[float, float, float]


@dataclass(frozen=True)
class Trajectories:
    """Outputs of `simulate`; S = nsteps // save_every + 1 samples.

    times : (S,); x : (B, S, 3); u : (B, S) control (rad; 0 at a sample where the state
        is already outside the domain); theta : (B, S)
    valid : (B, S) True up to the exit time; reason : (B,) index into REASONS
    t_exit : (B,); x_exit : (B, 3); integrals : (B, 2) = (int e1^2, int theta^2) to t_exit
    monitors : (B, len(MONITORS)) evaluated at every step; envelope_ratio : (B, J)
    u_applied : (B, S) the applied stern-plane angle (= u without actuator options)
    lyapunov_monitors : (B, R, 4) per reading of batch.lyapunov, over the monitor samples
        (every monitor_every steps): max V / rhs(46), max dV/dt - rhs(41), max |dV/dt| +
        |rhs(41)|, max ||e_bar|| / rhs(55) before the first entry into B_r
    """
    batch: Batch  # noqa: F821
    times: np.ndarray
    x: np.ndarray
    u: np.ndarray
    theta: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    t_exit: np.ndarray
    x_exit: np.ndarray
    integrals: np.ndarray
    monitors: np.ndarray
    envelope_ratio: np.ndarray
    u_applied: np.ndarray
    lyapunov_monitors: np.ndarray

    @property
    def completed(self) -> np.ndarray:
        return self.reason == 0

    def take(self, index, batch) -> "Trajectories":
        """The trajectories at `index` (ints), as the runs of `batch` (whose rows they are)."""
        index = np.asarray(index, dtype=int)
        rows = {f.name: getattr(self, f.name)[index] for f in dataclasses.fields(self)
                if f.name not in ("batch", "times")}   # every other field has a row per trajectory
        return dataclasses.replace(self, batch=batch, **rows)

    def exit(self, i: int) -> Exit:
        return Exit(REASONS[int(self.reason[i])], float(self.t_exit[i]),
                    tuple(float(v) for v in self.x_exit[i]))

    def monitor(self, name: str) -> np.ndarray:
        """A running monitor by name (see MONITORS), shape (B,)."""
        return self.monitors[:, MONITORS.index(name)]

    def completed_monitor(self, name: str) -> np.ndarray:
        """monitor(name) where the run completed, nan elsewhere: a run that stops early has no
        tail, and the kernel's tail monitors (tail_*, rms_u) read 0 or a partial value there."""
        return np.where(self.completed, self.monitor(name), np.nan)

    def completed_value(self, name: str, k: int = 0) -> float | None:
        """completed_monitor(name)[k] as a float, None (JSON's null) where run k stopped early."""
        return float(self.monitor(name)[k]) if self.completed[k] else None

    def _reference(self):
        amp, w = self.batch.ref[:, :1], self.batch.ref[:, 1:]
        s, c = amp * np.sin(w * self.times), amp * np.cos(w * self.times)
        return s, w * c, -w**2 * s, -w**3 * c

    def errors(self) -> np.ndarray:
        """e of (9)-(10): xi - (y_t, y_t', y_t''), shape (B, S, 3) (computed once)."""
        return self._errors

    @cached_property
    def _errors(self) -> np.ndarray:
        c = self.batch.model[:, :1]
        x1, x2, x3 = np.moveaxis(self.x, -1, 0)
        y0, y1, y2, _ = self._reference()
        return np.stack([x1 - y0, -c * np.sin(x2) - y1, -c * x3 * np.cos(x2) - y2], axis=-1)

    def ebar(self) -> np.ndarray:
        """e_bar of (11): e_i sigma^(i-1), shape (B, S, 3) (computed once)."""
        return self._ebar

    @cached_property
    def _ebar(self) -> np.ndarray:
        s = self.batch.sigma[:, None, None]
        return self.errors() * np.concatenate([np.ones_like(s), s, s**2], axis=-1)

    def ebar_dot(self) -> np.ndarray:
        """d e_bar / dt from the plant's state derivative (61) with the saved applied angle and
        theta, (B, S, 3); e_bar's coordinates (9) are the controller's (model coefficients)."""
        return self._ebar_dot

    @cached_property
    def _ebar_dot(self) -> np.ndarray:
        c = self.batch.model[:, :1]
        cp, a, b, k = (self.batch.true_plant[:, i:i + 1] for i in range(4))
        x1, x2, x3 = np.moveaxis(self.x, -1, 0)
        _, y1, y2, y3 = self._reference()
        x3dot = x3 / a + np.sin(x2) / b + k * self.u_applied + self.theta
        e = np.stack([-cp * np.sin(x2) - y1, -c * np.cos(x2) * x3 - y2,
                      -c * np.cos(x2) * x3dot + c * x3**2 * np.sin(x2) - y3], axis=-1)
        s = self.batch.sigma[:, None, None]
        return e * np.concatenate([np.ones_like(s), s, s**2], axis=-1)

    def lyapunov(self, P, delta) -> tuple[np.ndarray, np.ndarray]:
        """V = sigma delta e_bar^T P e_bar (37) and dV/dt along the trajectory, each (B, S).

        P : (3, 3) or (B, 3, 3); delta : scalar or (B,).
        """
        P = np.broadcast_to(np.asarray(P, float), (self.batch.size, 3, 3))
        sd = (self.batch.sigma * np.broadcast_to(delta, (self.batch.size,)))[:, None]
        eb = self.ebar()
        pe = np.einsum("bij,bsj->bsi", P, eb)
        return sd * np.sum(eb * pe, axis=-1), 2 * sd * np.sum(self.ebar_dot() * pe, axis=-1)
