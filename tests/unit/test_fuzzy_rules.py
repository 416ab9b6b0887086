"""analysis.fuzzy.rules: Table 1 as printed, its readings, the Macvicar-Whelan structure."""
import pytest

from analysis.fuzzy import rules as R

N = len(R.TERMS)


def test_printed_table_has_seven_rows():
    assert len(R.printed()) == N


def test_only_row_ze_is_short():
    assert R.short_rows() == (R.TERMS.index("ZE"),)


def test_macvicar_whelan_has_the_structure():
    assert R.structure(R.macvicar_whelan()).macvicar_whelan


def _perturbed(i, j, value):
    t = [list(r) for r in R.macvicar_whelan()]
    t[i][j] = value
    return tuple(tuple(r) for r in t)


PERTURBATIONS = [  # (cell, new value, property that must fail)
    ((0, 0), 2, "antisymmetric"),
    ((1, 1), 1, "rows_monotone"),
    ((1, 1), 1, "columns_monotone"),
    ((0, 6), 1, "zero_diagonal"),
    ((2, 2), 0, "zero_diagonal"),
    ((3, 3), None, "complete"),
]


@pytest.mark.parametrize("cell, value, prop", PERTURBATIONS, ids=str)
def test_each_structural_defect_is_detected(cell, value, prop):
    assert getattr(R.structure(_perturbed(*cell, value)), prop) is False


def test_there_are_56_readings_of_the_lost_cell():
    assert len(set(R.readings())) == N * (N + 1)


def test_only_the_pattern_reading_gives_the_structure():
    fitting = [r for r in R.readings() if R.structure(R.complete(r)).macvicar_whelan]
    assert fitting == [R.pattern_reading()]


def test_printed_cells_agree_with_macvicar_whelan_except_the_lost_one():
    assert [m[2] for m in R.printed_mismatches()] == ["missing"]


BAD = [  # every bad input of the rule helpers, one table
    (lambda: R.code("ZZ"), "term must be one of"),
    (lambda: R.Reading(gap=7, fill=0), "gap must be a column"),
    (lambda: R.Reading(gap=0, fill=4), "fill must be a code"),
    (lambda: R.structure(R.macvicar_whelan()[:6]), "table must be 7x7"),
    (lambda: R.complete(R.Reading(0, 0), R.macvicar_whelan()), "exactly one row"),
]


@pytest.mark.parametrize("call, message", BAD)
def test_bad_inputs_raise(call, message):
    with pytest.raises(ValueError, match=message):
        call()
