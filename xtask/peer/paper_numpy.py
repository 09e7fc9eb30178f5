#!/usr/bin/env python3
"""An independent, plain-numpy implementation of the paper scenario.

It follows docs/paper-scenario.md and the X-Cell 50 model in docs/model.md line by
line, vectorised over the agents, with no code shared with the Rust crates. It serves two
purposes:

* a cross-check of `synctrack run scenarios/paper.json`, sample for sample (`--trace FILE`
  writes the same trace.csv columns), and
* the numpy peer timing of `cargo xtask bench` (it prints `wall_s=...` on stderr).

Usage: paper_numpy.py [--horizon SECONDS] [--trace trace.csv]
"""
import math
import sys
import time

import numpy as np

# the constants of docs/paper-scenario.md, shared with the other peer
from paper_setup import *  # noqa: F401,F403



def plant_rhs(z, u):
    z2, z3, z4, z5 = z[:, 1], z[:, 2], z[:, 3], z[:, 4]
    c = A3 + A4 * z4 - np.sqrt(A5 + A6 * z4)
    d = np.empty_like(z)
    d[:, 0] = z2
    d[:, 1] = A0 + A1 * z2 + A2 * z2**2 + c * z3**2
    d[:, 2] = A7 + A8 * z3 + (A9 * np.sin(z4) + A10) * z3**2 + A_TH
    d[:, 3] = z5
    d[:, 4] = A11 + A12 * z4 + A13 * z3**2 * np.sin(z4) + A14 * z5 - K1 * u
    return d


def normal_form(z):
    """(x = (y, y', y'', y'''), b, g) for every agent, by the hand-derived formulas."""
    z2, z3, z4, z5 = z[:, 1], z[:, 2], z[:, 3], z[:, 4]
    r = A5 + A6 * z4
    c = A3 + A4 * z4 - np.sqrt(r)
    c1 = A4 - A6 / (2 * np.sqrt(r))
    c2 = A6**2 / (4 * r**1.5)
    s4 = A9 * np.sin(z4) + A10
    f2 = A0 + A1 * z2 + A2 * z2**2 + c * z3**2
    f3 = A7 + A8 * z3 + s4 * z3**2 + A_TH
    f5 = A11 + A12 * z4 + A13 * z3**2 * np.sin(z4) + A14 * z5
    m = A1 + 2 * A2 * z2
    y3 = m * f2 + 2 * c * z3 * f3 + c1 * z3**2 * z5
    df2 = m * f2 + c1 * z5 * z3**2 + 2 * c * z3 * f3
    df3 = (A8 + 2 * s4 * z3) * f3 + A9 * np.cos(z4) * z5 * z3**2
    b = (2 * A2 * f2**2 + m * df2 + 2 * c1 * z5 * z3 * f3 + 2 * c * f3**2 + 2 * c * z3 * df3
         + c2 * z5**2 * z3**2 + 2 * c1 * z3 * f3 * z5 + c1 * z3**2 * f5)
    g = -K1 * c1 * z3**2
    x = np.stack([z[:, 0], z2, f2, y3], axis=1)
    return x, b, g


def h_ref(t):
    return 5.5 - 0.5 * math.sin(t)


def leader_rhs(xd, t):
    return np.array([xd[1], xd[2], xd[3],
                     150.056 * (h_ref(t) - xd[0]) - 154.35 * xd[1] - 64.19 * xd[2] - 12.6 * xd[3]])


def rk4(f, y, h):
    k1 = f(y, 0.0)
    k2 = f(y + 0.5 * h * k1, 0.5 * h)
    k3 = f(y + 0.5 * h * k2, 0.5 * h)
    k4 = f(y + h * k3, h)
    return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def simulate(horizon, record_every=10):
    steps = int(round(horizon / T))
    z = ZETA0.copy()
    xd = np.array([5.5, 0, 0, 0.0])
    theta = np.zeros((N, L_NODES))
    phi = np.zeros(N)
    u_prev = np.zeros(N)
    rows = []
    for k in range(steps + 1):
        t = k * T
        x, b, g = normal_form(z)
        broadcast = np.empty((N + 1, 5))
        broadcast[0, :4] = xd
        broadcast[0, 4] = leader_rhs(xd, t)[3]
        broadcast[1:, :4] = x
        broadcast[1:, 4] = b + g * u_prev
        ref = ADJ[1:] @ broadcast                       # (N, 5): y_ir .. y_ir''''
        zbar = x - ref[:, :4]
        s = zbar[:, :3] @ LAM + zbar[:, 3]
        zin = np.concatenate([x, z[:, 2:3], zbar, ref[:, 4:5]], axis=1)
        zn = (zin - OFFSET) / SCALE
        d2 = ((zn[:, None, :] - CENTRES[None, :, :]) ** 2).sum(axis=2)
        psi = np.exp(-d2 / WIDTH**2)
        u = np.clip(-SIGN_G * ((theta * psi).sum(axis=1) + K * s + phi * s / 2), -UMAX, UMAX)
        if k % record_every == 0:
            rows.append((t, xd[0], z[:, 0].copy(), u.copy(), s.copy(),
                         np.linalg.norm(theta, axis=1), phi.copy(), z[:, 2].copy()))
        if k == steps:
            break
        theta += T * G2 * (psi * s[:, None] - S2 * theta)
        phi += T * G1 * (s**2 / 2 - S1 * phi)
        z = rk4(lambda zz, _h: plant_rhs(zz, u), z, T)
        xd = rk4(lambda v, h: leader_rhs(v, t + h), xd, T)
        u_prev = u
    return rows


def flat(row):
    """One trace row: t, y_d, then per follower y, u, s, ‖θ̂‖, φ̂, η."""
    t, yd, y, u, s, th, ph, eta = row
    vals = [t, yd]
    for i in range(N):
        vals += [y[i], u[i], s[i], th[i], ph[i], eta[i]]
    return vals


def main():
    args = parse_args(__doc__)
    start = time.perf_counter()
    rows = simulate(args.horizon)
    wall = time.perf_counter() - start
    if args.trace:
        write_trace((flat(r) for r in rows), args.trace)
    errs = np.array([np.abs(r[2] - r[1]) for r in rows if r[0] >= 5.0])
    print(f"wall_s={wall:.3f} realtime_factor={args.horizon / wall:.2f} "
          f"max_abs_error_after_5s={errs.max() if errs.size else float('nan'):.3e}", file=sys.stderr)


if __name__ == "__main__":
    main()
