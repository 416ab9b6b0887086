"""The paper's vehicle model (60)-(64): its coefficients, Lie derivatives (64b)-(64f),
relative degree and normal form (3)-(8), the gains and Lyapunov matrix (62)-(63), and
Section 3's global and large-pitch claims."""
