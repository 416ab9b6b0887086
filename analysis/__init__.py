"""How to compute: pure functions and frozen value objects, by subject.

`params` (top level) reads and validates the parameter sets. `symbolic` holds the model
and the proof algebra; `simulation` the batch closed loop and its measures; `fuzzy` the
Mamdani controller and (56); `systems` general systems and their certificates. Nothing
here imports `claims` or `reproduce`.
"""
