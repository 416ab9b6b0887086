"""Table 1 and the composite fuzzy controller (56)."""
