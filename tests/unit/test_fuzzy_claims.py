"""The fuzzy claims change verdict on a wrong printed table or other fuzzy choices."""
import pytest

from analysis.fuzzy.sweep import SweepSpec
from analysis.fuzzy.inference import FuzzyParams
from analysis.params import paper
from claims import Context, Status, shared_context
from claims.fuzzy import fuzzy_composite as fc
from claims.fuzzy import fuzzy_table1 as ft

CTX = shared_context(None)   # the paper's records, computed once per session (claims items, report)


def _table(edit):
    rows = [list(r) for r in ft.PRINTED]
    edit(rows)
    return rows


TABLES = [  # (edit of the printed table, status)
    (lambda rows: None, Status.CORRECTED),
    (lambda rows: rows[3].append("NB"), Status.HOLDS),
    (lambda rows: rows[3].insert(0, "NB"), Status.REFUTED),
    (lambda rows: (rows[3].append("NB"), rows[0].__setitem__(1, "PM")), Status.REFUTED),
    (lambda rows: rows[1].__setitem__(2, "NB"), Status.REFUTED),
    (lambda rows: rows[5].pop(), Status.REFUTED),
]


@pytest.mark.parametrize("edit, status", TABLES, ids=["printed", "completed", "shifted",
                                                      "wrong_cell", "wrong_cell_short_row",
                                                      "two_short_rows"])
def test_table_claim_follows_the_table(edit, status):
    assert ft.macvicar_whelan(CTX, printed=_table(edit)).status == status


ONE = dict(u_ranges=(1.0,), e_factors=(1.0,), edot_factors=(1.0,))
SPECS = [  # (claim, spec, base FuzzyParams, status)
    (fc.ball, SweepSpec(signs=(1,), **ONE), None, Status.HOLDS),
    (fc.ball, SweepSpec(signs=(1,), u_ranges=(1.0, 30.0), e_factors=(1.0,),
                        edot_factors=(1.0, 4.0)), None, Status.CONDITIONAL),
    (fc.ball, SweepSpec(signs=(1,), u_ranges=(30.0,), e_factors=(1.0,), edot_factors=(1.0,)),
     FuzzyParams(edot_range=10.0, u_range=30.0), Status.REFUTED),
    (fc.ball, SweepSpec(signs=(1,), **ONE), FuzzyParams(u_range=0.5), Status.HOLDS),
    (fc.convergence, SweepSpec(signs=(1,), **ONE), None, Status.REFUTED),
    (fc.convergence, SweepSpec(signs=(-1,), u_ranges=(3.0,), e_factors=(1.0,),
                               edot_factors=(0.5,)), None, Status.CONDITIONAL),
]


@pytest.mark.parametrize("check, spec, base, status", SPECS,
                         ids=["ball_default", "ball_sweep", "ball_bad_default", "ball_base_off_grid",
                              "convergence_default_only", "convergence_flipped"])
def test_composite_claims_follow_the_fuzzy_choices(check, spec, base, status):
    assert check(CTX, spec=spec, base=base).status == status
