"""The Mamdani fuzzy controller of Section 2.2 and the composite controller (56).

Table 1 as printed, its readings and the Macvicar-Whelan structure (`rules`); the
Mamdani inference with triangular terms, min/max and an exact centroid (`inference`);
the composite u = u_feedback (21) + u_fuzzy from t1 on, tabulated into the batch kernel
(`composite`); and the feedback-only against composite sweep over fuzzy scalings
(`sweep`).
"""
from analysis.fuzzy.composite import Measures, NormalisedMap, measures, tabulate
from analysis.fuzzy.inference import (FuzzyParams, RuleBase, default_rules, fuzzy_params,
                                      infer_normalised, u_fuzzy)
from analysis.fuzzy.rules import Structure, Table, macvicar_whelan, readings, structure
from analysis.fuzzy.sweep import SweepResult, SweepSpec, run_sweep

__all__ = ["FuzzyParams", "Measures", "NormalisedMap", "RuleBase", "Structure", "SweepResult",
           "SweepSpec", "Table", "default_rules", "fuzzy_params", "infer_normalised",
           "macvicar_whelan", "measures", "readings", "run_sweep", "structure", "tabulate",
           "u_fuzzy"]
