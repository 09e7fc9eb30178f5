#!/usr/bin/env python3
"""The paper scenario in numba: the numba peer of `cargo xtask bench`.

The same algorithm as paper_numpy.py (docs/paper-scenario.md, the X-Cell 50 of
docs/model.md), written as explicit loops over agents, centres and inputs and compiled with
`numba.njit` (no fastmath, so IEEE order is kept as written). No code is shared with the Rust
crates. The JIT is excluded from the timing: the simulation is compiled and run once on a
10-sample horizon first, then timed on the requested horizon.

* `--trace FILE` writes the same trace.csv columns as `synctrack run` (every 10th sample),
  for `compare_traces.py`;
* the timing line `wall_s=...` goes to stderr (what `cargo xtask bench` reads).

Usage: paper_numba.py [--horizon SECONDS] [--trace trace.csv]
"""
import math
import sys
import time

import numpy as np
from numba import njit

# the constants of docs/paper-scenario.md, shared with the other peer
from paper_setup import *  # noqa: F401,F403



@njit(cache=False)
def plant_rhs(z, u, d):
    z2, z3, z4, z5 = z[1], z[2], z[3], z[4]
    c = A3 + A4 * z4 - math.sqrt(A5 + A6 * z4)
    sin4 = math.sin(z4)
    z3sq = z3 * z3
    d[0] = z2
    d[1] = A0 + A1 * z2 + A2 * z2 * z2 + c * z3sq
    d[2] = A7 + A8 * z3 + (A9 * sin4 + A10) * z3sq + A_TH
    d[3] = z5
    d[4] = A11 + A12 * z4 + A13 * z3sq * sin4 + A14 * z5 - K1 * u


@njit(cache=False)
def measure(z, u_prev, row):
    """row = (y, y', y'', y''', b + g u_prev) by the hand-derived normal form."""
    z2, z3, z4, z5 = z[1], z[2], z[3], z[4]
    r = A5 + A6 * z4
    sr = math.sqrt(r)
    c = A3 + A4 * z4 - sr
    c1 = A4 - A6 / (2 * sr)
    c2 = A6 * A6 / (4 * r * sr)
    sin4 = math.sin(z4)
    s4 = A9 * sin4 + A10
    z3sq = z3 * z3
    f2 = A0 + A1 * z2 + A2 * z2 * z2 + c * z3sq
    f3 = A7 + A8 * z3 + s4 * z3sq + A_TH
    f5 = A11 + A12 * z4 + A13 * z3sq * sin4 + A14 * z5
    m = A1 + 2 * A2 * z2
    y3 = m * f2 + 2 * c * z3 * f3 + c1 * z3sq * z5
    df3 = (A8 + 2 * s4 * z3) * f3 + A9 * math.cos(z4) * z5 * z3sq
    b = (2 * A2 * f2 * f2 + m * y3 + 4 * c1 * z5 * z3 * f3 + 2 * c * f3 * f3
         + 2 * c * z3 * df3 + c2 * z5 * z5 * z3sq + c1 * z3sq * f5)
    g = -K1 * c1 * z3sq
    row[0] = z[0]
    row[1] = z2
    row[2] = f2
    row[3] = y3
    row[4] = b + g * u_prev


@njit(cache=False)
def leader_rhs(xd, t, d):
    h = 5.5 - 0.5 * math.sin(t)
    d[0] = xd[1]
    d[1] = xd[2]
    d[2] = xd[3]
    d[3] = 150.056 * (h - xd[0]) - 154.35 * xd[1] - 64.19 * xd[2] - 12.6 * xd[3]


@njit(cache=False)
def simulate(horizon, z0, adj, centres, offset, scale, lam, out):
    """Run to `horizon`; every 10th sample into `out` (rows of t, y_d, then per agent
    y, u, s, ‖θ̂‖, φ̂, η). Returns the number of rows written."""
    steps = int(round(horizon / T))
    n = z0.shape[0]
    z = z0.copy()
    xd = np.array([5.5, 0.0, 0.0, 0.0])
    theta = np.zeros((n, L_NODES))
    phi = np.zeros(n)
    u = np.zeros(n)
    s = np.zeros(n)
    bc = np.zeros((n + 1, 5))
    psi = np.zeros(L_NODES)
    zin = np.zeros(N_IN)
    k1 = np.zeros(5)
    k2 = np.zeros(5)
    k3 = np.zeros(5)
    k4 = np.zeros(5)
    tmp = np.zeros(5)
    l1 = np.zeros(4)
    l2 = np.zeros(4)
    l3 = np.zeros(4)
    l4 = np.zeros(4)
    ltmp = np.zeros(4)
    ref = np.zeros(5)
    inv_w2 = 1.0 / (WIDTH * WIDTH)
    for i in range(n):
        measure(z[i], 0.0, bc[i + 1])
    rows = 0
    for k in range(steps + 1):
        t = k * T
        for m in range(4):
            bc[0, m] = xd[m]
        leader_rhs(xd, t, l1)
        bc[0, 4] = l1[3]
        rec = k % 10 == 0
        if rec:
            out[rows, 0] = t
            out[rows, 1] = xd[0]
        for i in range(n):
            for m in range(5):
                acc = 0.0
                for j in range(n + 1):
                    acc += adj[i + 1, j] * bc[j, m]
                ref[m] = acc
            x = bc[i + 1]
            si = lam[0] * (x[0] - ref[0]) + lam[1] * (x[1] - ref[1]) \
                + lam[2] * (x[2] - ref[2]) + (x[3] - ref[3])
            for m in range(4):
                zin[m] = x[m]
                zin[5 + m] = x[m] - ref[m]
            zin[4] = z[i, 2]
            zin[9] = ref[4]
            for q in range(N_IN):
                zin[q] = (zin[q] - offset[q]) / scale[q]
            dot = 0.0
            nrm = 0.0
            for c in range(L_NODES):
                d2 = 0.0
                for q in range(N_IN):
                    e = zin[q] - centres[c, q]
                    d2 += e * e
                psi[c] = math.exp(-d2 * inv_w2)
                dot += theta[i, c] * psi[c]
                nrm += theta[i, c] * theta[i, c]
            v = -SIGN_G * (dot + K * si + phi[i] * si / 2)
            u[i] = min(max(v, -UMAX), UMAX)
            s[i] = si
            if rec:
                base = 2 + 6 * i
                out[rows, base] = z[i, 0]
                out[rows, base + 1] = u[i]
                out[rows, base + 2] = si
                out[rows, base + 3] = math.sqrt(nrm)
                out[rows, base + 4] = phi[i]
                out[rows, base + 5] = z[i, 2]
            if k < steps:
                for c in range(L_NODES):
                    theta[i, c] += T * G2 * (psi[c] * si - S2 * theta[i, c])
                phi[i] += T * G1 * (si * si / 2 - S1 * phi[i])
        if rec:
            rows += 1
        if k == steps:
            break
        # plants (RK4, input held) and then the new broadcasts
        for i in range(n):
            zi = z[i]
            plant_rhs(zi, u[i], k1)
            for m in range(5):
                tmp[m] = zi[m] + 0.5 * T * k1[m]
            plant_rhs(tmp, u[i], k2)
            for m in range(5):
                tmp[m] = zi[m] + 0.5 * T * k2[m]
            plant_rhs(tmp, u[i], k3)
            for m in range(5):
                tmp[m] = zi[m] + T * k3[m]
            plant_rhs(tmp, u[i], k4)
            for m in range(5):
                zi[m] += T / 6 * (k1[m] + 2 * k2[m] + 2 * k3[m] + k4[m])
        leader_rhs(xd, t, l1)
        for m in range(4):
            ltmp[m] = xd[m] + 0.5 * T * l1[m]
        leader_rhs(ltmp, t + 0.5 * T, l2)
        for m in range(4):
            ltmp[m] = xd[m] + 0.5 * T * l2[m]
        leader_rhs(ltmp, t + 0.5 * T, l3)
        for m in range(4):
            ltmp[m] = xd[m] + T * l3[m]
        leader_rhs(ltmp, t + T, l4)
        for m in range(4):
            xd[m] += T / 6 * (l1[m] + 2 * l2[m] + 2 * l3[m] + l4[m])
        for i in range(n):
            measure(z[i], u[i], bc[i + 1])
    return rows


def run(horizon):
    steps = int(round(horizon / T))
    out = np.zeros((steps // 10 + 1, 2 + 6 * N))
    rows = simulate(horizon, ZETA0, ADJ, CENTRES, OFFSET, SCALE, LAM, out)
    return out[:rows]


def main():
    args = parse_args(__doc__)
    jit_start = time.perf_counter()
    run(0.01)  # compile (excluded from the timing)
    jit = time.perf_counter() - jit_start
    start = time.perf_counter()
    out = run(args.horizon)
    wall = time.perf_counter() - start
    if args.trace:
        write_trace(out, args.trace)
    after = out[:, 0] >= 5.0
    errs = np.abs(out[after][:, 2::6] - out[after][:, 1:2])
    print(f"wall_s={wall:.3f} jit_s={jit:.2f} realtime_factor={args.horizon / wall:.2f} "
          f"max_abs_error_after_5s={errs.max() if errs.size else float('nan'):.3e}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
