"""Theorem 4's proof chain: the constants (22a)-(23e), the ISS bound (41) and the
inequality steps (38)-(55)."""
