"""Whether the controller can be built: the questions an engineer asks before using (21).

The small-angle linearisation of the closed loop (61) + (21) in exact arithmetic: its
poles, damping ratio and bandwidth, the instantaneous gain from sensor errors to the stern plane and the
peak of the depth-noise-to-command transfer (`noise`),
and the exact set of input-gain ratios k = true/model that keep it stable (Routh-Hurwitz
in k), also for the plant (60)'s physical values imply (`linear`); the critical period of
a zero-order-hold implementation (`sampled`); an LQR baseline on the same linearisation
with its Riccati certificate re-checked (`lqr`); (61c)'s pitch plane against a published
vehicle (REMUS 100) and against the assumptions (57)-(59) (`plausibility`); and
structural questions about the paper's statements: strict-feedback form, the form of
(47), (49) against Definition 3, (56)'s fuzzy term as Theorem 4's theta_u (`structure`).
"""
from analysis.practice.linear import (Character, Coefficients, GainMargin, NoiseGain, character,
                                      charpoly, closed_loop, gain_21, gain_margin, hurwitz,
                                      is_hurwitz, model_coefficients, noise_gain,
                                      physics_coefficients, plant, vehicle_like)
from analysis.practice.lqr import RICCATI_TOL, LqrDesign, lqr
from analysis.practice.noise import NoiseTransfer, noise_transfer
from analysis.practice.plausibility import (GravityTerms, PitchPlane, compare, gravity_terms,
                                            of_model, remus, remus_values)
from analysis.practice.sampled import (CHECK_MARGIN, REL_TOL, CriticalPeriod, critical_period,
                                       spectral_radius)
from analysis.practice.structure import (FuzzyAsUncertainty, StrictFeedback, ZeroStateResponse,
                                         fuzzy_as_uncertainty, strict_feedback,
                                         zero_state_response)

__all__ = ["CHECK_MARGIN", "Character", "Coefficients", "CriticalPeriod", "FuzzyAsUncertainty",
           "GainMargin", "GravityTerms", "LqrDesign", "NoiseGain", "NoiseTransfer", "PitchPlane", "REL_TOL",
           "RICCATI_TOL", "StrictFeedback", "ZeroStateResponse", "character", "charpoly",
           "closed_loop", "compare", "critical_period", "fuzzy_as_uncertainty", "gain_21",
           "gain_margin", "gravity_terms", "hurwitz", "is_hurwitz", "lqr", "model_coefficients",
           "noise_gain", "noise_transfer", "of_model", "physics_coefficients", "plant", "remus", "remus_values",
           "spectral_radius", "strict_feedback", "vehicle_like", "zero_state_response"]
