"""Theorem 4's zero-dynamics hypotheses (17), (23a)-(23c) on the vehicle (vacuous) and on
the suite-added systems of analysis/systems/*.toml."""
