#!/usr/bin/env python3
"""Reference values for thesis Table 8.1 from scipy and mpmath, independent of the Rust code.

The chapter 8 plant (8.1) is 101/(s(s^2 + 2s + 101)), discretised by Tustin at Ts = 1 ms;
the generalised plant is Fig. 8.2 with Wr = 1, z = [We·(r(k−N) − G·u); u], full
information, for We = 1000 and We = 100/(1 − Z). For each N of the table:

- the H2-optimal full-information cost, by scipy's DARE on the augmented plant (order
  3 + N, plus 1 for the integrating We), the closed loop built here and its norm from a
  discrete Lyapunov equation;
- γ%,imp = 100·sqrt((J(0) − J(N)) / (J(0) − J(∞))), J = ‖T‖₂², with J(∞) the
  non-causal limit (1/2π)∫ |We|²/(1 + |We·G|²) dθ (pointwise minimum over u = Q·r of
  |We(1 − GQ)|² + |Q|²), integrated with mpmath;
- γ_low = max_θ |We|/sqrt(1 + |We·G|²), the frequency-wise H∞ bound, by a dense sweep
  refined with mpmath.

Run by hand (not in CI), in a virtual environment outside the repository:

    python3 -m venv /tmp/reference-venv
    /tmp/reference-venv/bin/pip install numpy scipy mpmath
    /tmp/reference-venv/bin/python scripts/reference/table_8_1.py > tests/data/table_8_1_reference.json

and review the diff. The output records the tool versions.
"""

import json
import platform
import sys

import mpmath
import numpy as np
import scipy
from scipy import linalg, signal

TS = 0.001
PREVIEWS = [0, 30, 50, 200]


def plant():
    """(8.1) in controllable canonical form, Tustin-discretised."""
    a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -101.0, -2.0]])
    b = np.array([[0.0], [0.0], [1.0]])
    c = np.array([[101.0, 0.0, 0.0]])
    d = np.array([[0.0]])
    ad, bd, cd, dd, _ = signal.cont2discrete((a, b, c, d), TS, method="bilinear")
    return ad, bd, cd, dd


def augmented(we, n):
    """A, B1 (η), B2 (u), C1, D11, D12 of the FI preview problem with state [x_g; x_w; x_p]."""
    ag, bg, cg, dg = plant()
    nw = 1 if we == "100/(1-Z)" else 0
    ng, nx = 3, 3 + nw + n
    a = np.zeros((nx, nx))
    b1 = np.zeros((nx, 1))
    b2 = np.zeros((nx, 1))
    a[:ng, :ng] = ag
    b2[:ng, :] = bg
    # e = r(k−N) − Cg x_g − Dg u, with r(k−N) = x_p[0] (N ≥ 1) or η (N = 0).
    ce = np.zeros((1, nx))
    ce[0, :ng] = -cg
    de_eta = np.zeros((1, 1))
    de_u = -dg
    if n == 0:
        de_eta[0, 0] = 1.0
    else:
        p0 = ng + nw
        ce[0, p0] = 1.0
        for i in range(n - 1):
            a[p0 + i, p0 + i + 1] = 1.0
        b1[p0 + n - 1, 0] = 1.0
    c1 = np.zeros((2, nx))
    d11 = np.zeros((2, 1))
    d12 = np.array([[0.0], [1.0]])
    if nw:
        # We = 100/(1 − Z) = −100/(Z − 1): x_w⁺ = x_w + e, We·e = −100·x_w.
        a[ng, :] += ce[0]
        b1[ng, :] += de_eta[0]
        b2[ng, :] += de_u[0]
        a[ng, ng] += 1.0
        c1[0, ng] = -100.0
    else:
        c1[0, :] = 1000.0 * ce[0]
        d11[0, :] = 1000.0 * de_eta[0]
        d12[0, :] = 1000.0 * de_u[0]
    return a, b1, b2, c1, d11, d12


def h2_cost(we, n):
    """‖T‖₂² of the H2-optimal FI closed loop."""
    a, b1, b2, c1, d11, d12 = augmented(we, n)
    x = linalg.solve_discrete_are(a, b2, c1.T @ c1, d12.T @ d12, s=c1.T @ d12)
    rbar = d12.T @ d12 + b2.T @ x @ b2
    f = -linalg.solve(rbar, b2.T @ x @ a + d12.T @ c1)
    f0 = -linalg.solve(rbar, b2.T @ x @ b1 + d12.T @ d11)
    acl, bcl = a + b2 @ f, b1 + b2 @ f0
    ccl, dcl = c1 + d12 @ f, d11 + d12 @ f0
    gram = linalg.solve_discrete_lyapunov(acl.T, ccl.T @ ccl)
    return float(np.trace(dcl.T @ dcl + bcl.T @ gram @ bcl))


def frequency_functions(we):
    """|We(e^{jθ})|² and |G(e^{jθ})|² as mpmath functions (G as a rational function of s)."""
    def g2(theta):
        z = mpmath.expj(theta)
        s = 2 / mpmath.mpf(TS) * (z - 1) / (z + 1)
        return abs(101 / (s * (s * s + 2 * s + 101))) ** 2

    def we2(theta):
        if we == "1000":
            return mpmath.mpf(10) ** 6
        return abs(100 / (1 - mpmath.expj(theta))) ** 2

    return we2, g2


def infinite_preview_cost(we):
    """(1/2π)∫_{−π}^{π} |We|²/(1 + |We·G|²) dθ = (1/π)∫_0^π …; the integrand is 0 at θ = 0."""
    we2, g2 = frequency_functions(we)
    f = lambda t: we2(t) / (1 + we2(t) * g2(t))
    # The integrand varies on the scale of the plant's resonance (θ ≈ 0.01) and We's pole.
    points = [mpmath.mpf(0), mpmath.mpf("1e-4"), mpmath.mpf("1e-3"), mpmath.mpf("0.005"),
              mpmath.mpf("0.01"), mpmath.mpf("0.02"), mpmath.mpf("0.1"), mpmath.mpf(1), mpmath.pi]
    return float(mpmath.quad(f, points) / mpmath.pi)


def gamma_low(we):
    """max_θ |We|/sqrt(1 + |We·G|²) and its θ: a dense logarithmic sweep, then golden refinement."""
    we2, g2 = frequency_functions(we)
    f = lambda t: mpmath.sqrt(we2(t) / (1 + we2(t) * g2(t)))
    grid = np.concatenate([np.geomspace(1e-6, np.pi, 20000)])
    values = [float(f(t)) for t in grid]
    k = int(np.argmax(values))
    lo, hi = mpmath.mpf(grid[max(k - 1, 0)]), mpmath.mpf(grid[min(k + 1, len(grid) - 1)])
    r = (mpmath.sqrt(5) - 1) / 2
    for _ in range(200):
        x1, x2 = hi - r * (hi - lo), lo + r * (hi - lo)
        if f(x1) >= f(x2):
            hi = x2
        else:
            lo = x1
    theta = (lo + hi) / 2
    return float(f(theta)), float(theta)


def main():
    mpmath.mp.dps = 30
    out = {
        "generator": "scripts/reference/table_8_1.py",
        "tools": {
            "python": platform.python_version(),
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "mpmath": mpmath.__version__,
        },
        "ts": TS,
        "weights": [],
    }
    for we in ["1000", "100/(1-Z)"]:
        costs = {n: h2_cost(we, n) for n in PREVIEWS}
        j_inf = infinite_preview_cost(we)
        gl, theta = gamma_low(we)
        cases = []
        for n in PREVIEWS:
            imp = 100.0 * np.sqrt((costs[0] - costs[n]) / (costs[0] - j_inf))
            cases.append({"preview": n, "h2_norm": np.sqrt(costs[n]), "gamma_imp_percent": float(imp)})
        out["weights"].append({
            "we": we,
            "cases": cases,
            "h2_norm_infinite_preview": float(np.sqrt(j_inf)),
            "gamma_low": gl,
            "gamma_low_theta": theta,
        })
    json.dump(out, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
