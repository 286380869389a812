"""Reading a pacer trajectory file for the comparison scripts (toppra_check.py, socp_cvxpy.py)."""

import json
import sys

import numpy as np


def read_with_accelerations(file_name):
    """The file's header, limits, and its samples' lambda, q, q' and q'' as arrays; exits with a
    message when the file has no acceleration limits (the ratio bound is then the answer)."""
    with open(file_name) as f:
        data = json.load(f)
    header, samples = data["header"], data["samples"]
    limits = header["limits"]
    if limits.get("amax") is None:
        sys.exit(f"{file_name}: no acceleration limits (the ratio bound is the answer)")
    arrays = {
        key: np.array(samples[key]) for key in ("lambda", "q", "dq_dlambda", "d2q_dlambda2")
    }
    return header, limits, arrays
