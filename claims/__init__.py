"""The paper's claims, one small module per topic.

Each module defines claims with the `@claim` decorator; `all_claims()` finds
them. pytest collects every claim as an item (see `claims/conftest.py`), and the
report writers in `reproduce/` read the same registry.
"""
from claims._registry import (Claim, ClaimError, Context, Inapplicable, Kind, Record, Status, Verdict,
                              all_claims, by_equation, claim, get, run, shared_context, some_claims)

__all__ = ["Claim", "ClaimError", "Context", "Inapplicable", "Kind", "Record", "Status", "Verdict",
           "all_claims", "by_equation", "claim", "get", "run", "shared_context",
           "some_claims"]
