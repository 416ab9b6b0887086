"""General systems (1a)-(1b) and the certificates of Theorem 4's hypotheses.

System files in TOML, read safely (`files`; examples shipped beside this module as
*.toml); the normal form, zero dynamics and whether Phi is a diffeomorphism on the
domain (`zero_dynamics`); V0 of (23a)-(23c) by SOS programs re-verified in exact
rational arithmetic (`sos`), L_k of (17) by interval arithmetic and N2 with delta and mu
maximising it (`constants`); and the conclusions (41), (47), (49) checked on the closed
loop (`check`).
"""
from analysis.systems.constants import GeneralConstants, V0Certificate, general_constants
from analysis.systems.files import (SystemFileError, SystemSpec, from_toml, load, shipped,
                                    shipped_system)
from analysis.systems.sos import GramCheck, recheck
from analysis.systems.zero_dynamics import NormalForm, ZeroDynamicsError, normal_form

__all__ = ["GeneralConstants", "GramCheck", "NormalForm", "SystemFileError", "SystemSpec",
           "V0Certificate", "ZeroDynamicsError", "from_toml", "general_constants", "load",
           "normal_form", "recheck", "shipped", "shipped_system"]
