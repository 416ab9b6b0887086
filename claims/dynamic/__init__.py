"""Theorem 4's conclusions on simulated trajectories of the vehicle: (41), (46), (47),
(49), (51), (55), Figure 5, the region of attraction and the actuator demand."""
