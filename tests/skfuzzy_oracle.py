"""scikit-fuzzy as an independent oracle for the Mamdani inference (tests and benchmarks only).

The same seven triangular terms and Table 1 (with its lost cell repaired) as
analysis.fuzzy.inference, on a sampled universe of `points` values in [-1, 1].
"""
import numpy as np
import skfuzzy
from skfuzzy import control as ctrl

from analysis.fuzzy import inference as F
from analysis.fuzzy import rules as R


def simulation(points: int):
    """A ControlSystemSimulation with inputs 'e', 'edot' and output 'u'."""
    u = np.linspace(-1.0, 1.0, points)
    e, d = ctrl.Antecedent(u, "e"), ctrl.Antecedent(u, "edot")
    out = ctrl.Consequent(u, "u", defuzzify_method="centroid")
    for var in (e, d, out):
        for k, name in enumerate(R.TERMS):
            c = F.PEAKS[k]
            var[name] = skfuzzy.trimf(u, [c - F.WIDTH, c, c + F.WIDTH])
    table = F.default_rules().table
    rules = [ctrl.Rule(d[R.TERMS[i]] & e[R.TERMS[j]], out[R.term(table[i][j])])
             for i in range(len(R.TERMS)) for j in range(len(R.TERMS))]
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))
