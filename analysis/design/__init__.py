"""Design under the vehicle's limits: a spec (the stern-plane limit and rate, the sample
period, sensor noise, the range of the true input gain, the disturbance, the reference,
the starts that must work, the free parameters), each candidate of (21) or of the LQR
baseline judged by the suite's own machinery (Theorem 4's hypotheses, exact Routh-Hurwitz
in the input-gain ratio, the critical ZOH period, the noise-to-command gain, the
saturated-region certificates of analysis.certify.saturated ((21)) and
analysis.certify.saturated_linear (the LQR on (61)), a Monte Carlo of the
saturated, rate-limited, sampled, noisy loop), and the search: a Sobol design refined by
coordinate steps, with the Pareto set over tracking error, certified region, actuator use
and robustness margin. Eqs. (14), (21), (22a), (34b), (61).
"""
from analysis.design.judge import feasibility, judge, linear_gain, mc_batch
from analysis.design.search import (Candidate, SearchResult, candidate_params, initial, pareto,
                                    search, steps)
from analysis.design.spec import (OBJECTIVES, DesignSpec, DesignSpecError, default_spec,
                                  from_mapping, load_spec)
from analysis.design.local import evaluate_candidate, local_evaluator, simulated_saturated_starts

__all__ = ["Candidate", "DesignSpec", "DesignSpecError", "OBJECTIVES", "SearchResult",
           "candidate_params", "default_spec", "evaluate_candidate", "feasibility",
           "from_mapping", "initial", "judge", "linear_gain", "load_spec", "local_evaluator",
           "mc_batch", "pareto", "search", "simulated_saturated_starts", "steps"]
