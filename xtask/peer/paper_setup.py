"""The paper scenario's constants, shared by the numpy and numba peers: the X-Cell 50 model
(docs/model.md), the team, graph, gains and RBF network of docs/paper-scenario.md. Plain
Python and numpy, so `from paper_setup import ...` works in both (numba reads module globals
as compile-time constants).
"""
import argparse
import math

import numpy as np

# --- X-Cell 50 constants (docs/model.md) -------------------------------------------------
A0, A1, A2, A3, A4 = -17.67, -0.1, -0.1, 5.31e-4, 1.5364e-2
A5, A6, A7, A8, A9, A10 = 2.82e-7, 1.632e-5, -13.92, -0.7, -0.0028, -0.0028
A11, A12, A13, A14, K1 = 434.88, -800.0, -0.1, -65.0, 0.8
Z3_TRIM, Z4_TRIM = 95.3567, 0.22
A_TH = -(A7 + A8 * Z3_TRIM + (A9 * math.sin(Z4_TRIM) + A10) * Z3_TRIM**2)

# --- scenario (paper-scenario.md) --------------------------------------------------------
EDGES = [(0, 1), (1, 2), (0, 3), (2, 3), (3, 4), (4, 5), (5, 6), (1, 6)]
N = 6
ZETA0 = np.array([
    [4.3, 0, 95.3567, 0.222, 0], [4.8, 0, 95.3567, 0.3, 0], [5.9, 0, 95.4, 0.22, 0],
    [6.2, 0, 95.3567, 0.3, 0], [6.8, 0, 95.3567, 0.22, 0], [7.4, 0, 95.4, 0.21, 0]])
T = 1e-3
LAM = np.array([64.0, 48.0, 12.0])
K, G1, S1, G2, S2, UMAX, SIGN_G = 3.0, 1.0, 0.05, 100.0, 0.01, 400.0, -1.0
L_NODES, WIDTH, N_IN = 40, 2.0, 10
OFFSET = np.array([5.5, 0, 0, 0, 95.3567, 0, 0, 0, 0, 0])
SCALE = np.array([1, 1, 10, 100, 1, 0.2, 1, 10, 100, 1000.0])
PRIMES = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29]


def radical_inverse(k, p):
    r, f = 0.0, 1.0 / p
    while k > 0:
        r += f * (k % p)
        k //= p
        f /= p
    return r


CENTRES = np.array([[2 * radical_inverse(k, p) - 1 for p in PRIMES] for k in range(1, L_NODES + 1)])

ADJ = np.zeros((N + 1, N + 1))
for j, i in EDGES:
    ADJ[i, j] = 1.0
ADJ[1:] /= ADJ[1:].sum(axis=1, keepdims=True)


def parse_args(doc):
    """The peers' command line: `--horizon SECONDS` (default 40) and `--trace FILE`."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--horizon", type=float, default=40.0)
    ap.add_argument("--trace")
    return ap.parse_args()


def write_trace(rows, path):
    """Write `rows` (each t, y_d, then per follower y, u, s, ‖θ̂‖, φ̂, η) with the columns of
    `synctrack run`'s trace.csv, floats in round-trip form, for compare_traces.py."""
    cols = ["t", "y_d"]
    for i in range(1, N + 1):
        cols += [f"y_{i}", f"u_{i}", f"s_{i}", f"theta_norm_{i}", f"phi_hat_{i}", f"eta_{i}"]
    with open(path, "w") as fh:
        fh.write(",".join(cols) + "\n")
        for r in rows:
            fh.write(",".join(repr(float(v)) for v in r) + "\n")
