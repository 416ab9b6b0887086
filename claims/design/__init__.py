"""Design under the vehicle's limits (`reproduce design`): the best certified design of (21)
for the default spec, what its saturated-region certificate guarantees, and how the paper's
design and the LQR baseline compare. Stored inputs (claims/design/*.json, refreshed by
`python -m reproduce.design.store`) are re-verified on every run, never trusted."""
