"""Whether the controller can be built: closed-loop character, model error, sensor noise,
sampling, physical plausibility of (61), a linear baseline, and the paper's statements about
linear control, model errors, backstepping, Definitions 2-3 and the fuzzy term of (56)."""
