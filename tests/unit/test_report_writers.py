"""The report's reading order, its evidence rendering and its figures' registry."""
import pytest

from analysis.params import paper
from claims import Context, Kind, Record, Status, all_claims
from reproduce import evidence as E
from reproduce import outline, page
from reproduce.build import figure_bytes
from reproduce.figures import all_figures


def _record(id, equations, kind=Kind.PAPER, status=Status.HOLDS, **evidence):
    return Record(id=id, equations=tuple(equations), statement="s", printed=None, recomputed=None,
                  status=status, evidence={"finding": "f", **evidence}, kind=kind)


@pytest.mark.parametrize("equations, kind, section", [
    (["22a", "47"], Kind.PAPER, "section-2-1"),
    (["Table 1"], Kind.PAPER, "section-2-2"),
    (["56", "51"], Kind.PAPER, "section-2-2"),
    (["3", "5", "62"], Kind.PAPER, "section-3"),
    (["61c", "64a"], Kind.FINDING, "section-3"),
    (["47", "49"], Kind.SYSTEM, "systems"),
])
def test_a_claim_belongs_to_the_latest_section_it_cites(equations, kind, section):
    assert outline.section_of(_record("x", equations, kind)) == section


def test_sections_follow_the_paper_and_first_equations():
    records = [_record("c", ["64b"]), _record("z", ["47"], Kind.SYSTEM), _record("b", ["47"]),
               _record("a", ["3"]), _record("t", ["Table 1"]), _record("f", ["56"])]
    assert [[r.id for r in s.records] for s in outline.sections(records)] == \
        [["a", "b"], ["t", "f"], ["c"], ["z"]]


def test_counts_are_kept_apart_by_kind():
    records = [_record("a", ["3"]), _record("b", ["3"], Kind.SYSTEM, Status.REFUTED)]
    counts = outline.counts(records)
    assert (counts[Kind.PAPER]["holds"], counts[Kind.PAPER]["refuted"],
            counts[Kind.SYSTEM]["refuted"]) == (1, 0, 1)


@pytest.mark.parametrize("value, expected", [
    (0.46645008405258, E.Text("0.46645")),
    (True, E.Text("yes")),
    ([1, 2.5], E.Text("[1, 2.5]")),
    ([["1/4", "7/8"], ["7/8", "3/2"]], E.Matrix((("1/4", "7/8"), ("7/8", "3/2")))),
    (list(range(30)), E.Summary("30 values, from 0 to 29 (in full in claims.json)")),
    ([[0.5] * 3] * 12, E.Summary("12 × 3 values, from 0.5 to 0.5 (in full in claims.json)")),
])
def test_values_are_rounded_shaped_and_summarised(value, expected):
    assert E.tree(value) == expected


def test_a_list_of_records_is_a_table_with_the_rest_left_to_claims_json():
    node = E.tree([{"reading": f"r{k}", "violations": k} for k in range(E.MAX_ROWS + 3)])
    assert (node.columns, len(node.rows), node.more) == (("reading", "violations"), E.MAX_ROWS, 3)


def test_table_1_is_a_grid_with_its_lost_cell_marked():
    table = [["ZE"] * 7 for _ in range(7)]
    r = _record("t", ["Table 1"], repaired_table=table, missing_cells=[["ZE", "PB", "missing", "NB"]])
    grid = E.rule_grid(r)
    assert (len(grid.cells), grid.lost) == (7, (3, 6))


def test_the_page_carries_the_design_summary_of_its_parameters():
    bad = paper().replace({"controller": {"gains": [2.0, 0.5, 1.0]}})
    assert ("guarantee applies" in page._design_summary_section([], paper()),
            "does NOT apply" in page._design_summary_section([], bad)) == (True, True)


FIGURES = all_figures()


@pytest.mark.parametrize("fig", FIGURES, ids=[f.name for f in FIGURES])
def test_every_figure_says_what_it_shows_and_names_real_claims(fig):
    ids = {c.id for c in all_claims()}
    assert (bool(fig.alt), [c for c in fig.claims if c not in ids]) == (True, [])


def test_figures_are_byte_identical_across_builds():
    """Both renderings: the row and the narrow column (its text wrapped by measuring it)."""
    from reproduce.images import drawings
    fig = next(f for f in FIGURES if f.name == "fuzzy_fig2")
    first = drawings(fig, Context(paper()))
    assert (first[1] is not None, first) == (True, drawings(fig, Context(paper())))
