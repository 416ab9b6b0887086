"""Does the batch kernel vectorise? Compiles the kernel's chunk function afresh (numba's
cached code cannot be inspected) and counts the floating-point arithmetic instructions
of its machine code: packed (ymm/zmm: one lane per trajectory per vector slot) against
scalar (sd), and the packed divisions of (21)'s control law, which only a vectorised
lane loop has. Run: python benchmarks/kernel_vectorisation.py
"""
from __future__ import annotations

import re
from collections import Counter

import numba
import numpy as np

from analysis.simulation import _kernel as K
from analysis.simulation import core as S
from analysis.params import paper

ARITH = ("fmadd", "fmsub", "fnmadd", "fnmsub", "mul", "add", "sub", "div", "sqrt")


def main() -> Counter:
    K._chunk = numba.njit(fastmath=K.FAST, error_model="numpy")(K._chunk.py_func)
    K.integrate = numba.njit(parallel=True, error_model="numpy")(K.integrate.py_func)
    S.simulate(S.batch(paper(), x0=np.zeros((K.LANES, 3)), t_final=0.1))
    asm = K._chunk.inspect_asm(K._chunk.signatures[0])
    count = Counter()
    for op, args in re.findall(r"^\s+(v\w+)\s+(.*)$", asm, flags=re.M):
        if not any(a in op for a in ARITH):
            continue
        if op.endswith("pd"):
            count["packed zmm" if "zmm" in args else "packed ymm" if "ymm" in args
                  else "packed xmm"] += 1
            count["packed divisions"] += op.startswith("vdivpd")
        elif op.endswith("sd"):
            count["scalar"] += 1
    print(f"plain specialisation of the kernel's chunk: {dict(count)}")
    print("(scalar arithmetic is the per-chunk set-up, the libm resynchronisation every "
          f"{K.RESYNC} steps, exits and saved samples)")
    return count


if __name__ == "__main__":
    main()
