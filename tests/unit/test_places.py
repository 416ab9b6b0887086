"""claims._places: one map from what a claim cites to the paper's section, for the records'
`where` and the report's sections alike."""
import pytest

from claims import all_claims
from claims._places import place, where_in_paper
from reproduce.outline import section_of


@pytest.mark.parametrize("equation, anchor", [("14", "section-2-1"), ("20b", "section-2-1"),
                                              ("Definition 3", "section-2-1"), ("22a", "section-2-1"),
                                              ("55", "section-2-1"), ("Table 1", "section-2-2"),
                                              ("56", "section-2-2"), ("61c", "section-3"),
                                              ("Introduction", "section-1"), ("Conclusion", "section-4")])
def test_each_place_has_its_section(equation, anchor):
    assert place(equation)[0] == anchor


def test_named_places_are_named_and_numbers_parenthesised():
    assert where_in_paper(["61", "Introduction", "Definition 2"]) == \
        "Section 3, (61); Section 1, Introduction; Section 2.1, Definition 2"


def test_a_claims_report_section_is_one_of_the_places_its_record_names():
    labels = {"section-1": "Section 1", "section-2-1": "Section 2.1", "section-2-2": "Section 2.2",
              "section-3": "Section 3", "section-4": "Section 4"}
    mismatched = [c.id for c in all_claims() if c.where and section_of(c) in labels
                  and labels[section_of(c)] not in c.where]
    assert mismatched == []
