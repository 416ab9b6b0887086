"""Every registered claim has a human title (claims._titles), and the table names no claim
that no longer exists."""
import pytest

from claims import all_claims
from claims._titles import SYSTEM_TITLES, TITLES, title

IDS = [c.id for c in all_claims()]


@pytest.mark.parametrize("claim_id", IDS)
def test_every_claim_has_a_title(claim_id):
    assert title(claim_id)


def test_no_stale_titles():
    assert sorted(set(TITLES) - set(IDS)) == []


def test_every_system_topic_is_used():
    assert sorted(t for t in SYSTEM_TITLES if not any(i.endswith("-" + t) and i.startswith("zd-")
                                                       for i in IDS)) == []
