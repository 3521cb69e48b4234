#!/usr/bin/env python3
"""Green & Limebeer's discrete H∞ existence test, with scipy's DARE, on the Pick problems of
core/tests/hinf_oracles.rs: evidence that the Pick value is γ_opt for those plants and that
the tests ignored there fail for want of a Riccati solve, not because the oracle is wrong.

For each problem the test is run at 0.99 and 1.01 times the Pick value: X of the control
DARE (6.1) and Y of the filtering DARE (6.74), their feasibility (∇ < 0), the closed-loop
spectral radii of both, and ρ(XY)/γ². It prints one line per level; run by hand:

    /tmp/reference-venv/bin/python scripts/reference/pick_existence.py

(virtual environment as in docs/testing.md). Expected: infeasible at 0.99 (ρ(XY) ≥ γ², or
Y fails), feasible at 1.01 (X, Y ≥ 0, ∇ < 0, stable, ρ(XY) < γ²) for every problem.
"""

import numpy as np
from scipy import linalg


def section(pole, zero, gain):
    """g·(z − zero)/(z − pole) as (A, C, D) with B = 1."""
    return pole, gain * (pole - zero), gain


def pick_value(t1, z1, z2):
    w = [t1[2] * (z - t1[1]) / (z - t1[0]) for z in (z1, z2)]
    zeta = [1 / z1, 1 / z2]
    a = np.array([[1 / (1 - zi * zj) for zj in zeta] for zi in zeta])
    b = np.array([[w[i] * w[j] * a[i, j] for j in range(2)] for i in range(2)])
    return float(np.sqrt(max(linalg.eigvals(b, a).real)))


def riccati(a, b, q, r, s, k):
    """The stabilising DARE solution, min eig, max eig of ∇ (first k inputs) and ρ(A − BK)."""
    x = linalg.solve_discrete_are(a, b, q, r, s=s)
    rbar = r + b.T @ x @ b
    lbar = s.T + b.T @ x @ a
    rho = max(abs(np.linalg.eigvals(a - b @ np.linalg.solve(rbar, lbar))))
    nabla = rbar[:k, :k] - rbar[:k, k:] @ np.linalg.solve(rbar[k:, k:], rbar[k:, :k])
    return x, min(np.linalg.eigvalsh(x)), max(np.linalg.eigvalsh(nabla)), rho


# (case, T1, T2, T3), each section (pole, zero, gain), numbered as in pick_problems() (case
# 1 is case 0 with D22 ≠ 0, which the existence test does not see).
PROBLEMS = [
    (0, (0.5, -0.3, 1.0), (0.2, 1.5, 1.0), (-0.4, -2.0, 0.8)),
    (2, (-0.7, 0.9, 2.0), (0.6, 1.2, -0.5), (0.1, 3.0, 1.5)),
    (3, (0.8, 0.0, 0.3), (-0.5, -1.1, 2.0), (0.3, 1.3, 1.0)),
]


def main():
    for case, t1, t2, t3 in PROBLEMS:
        (p1, c1, g1), (p2, c2, g2), (p3, c3, g3) = section(*t1), section(*t2), section(*t3)
        a = np.diag([p1, p2, p3])
        b1, b2 = np.array([[1.0], [0.0], [1.0]]), np.array([[0.0], [1.0], [0.0]])
        c1m, c2m = np.array([[c1, c2, 0.0]]), np.array([[0.0, 0.0, c3]])
        d11, d12, d21 = np.array([[g1]]), np.array([[g2]]), np.array([[g3]])
        pk = pick_value(t1, t2[1], t3[1])
        for factor in (0.99, 1.01):
            gam = pk * factor
            b, d1 = np.hstack([b1, b2]), np.hstack([d11, d12])
            x, xmin, xnab, xrho = riccati(a, b, c1m.T @ c1m, d1.T @ d1 - np.diag([gam**2, 0]), c1m.T @ d1, 1)
            c, dd = np.vstack([c1m, c2m]), np.vstack([d11, d21])
            y, ymin, ynab, yrho = riccati(a.T, c.T, b1 @ b1.T, dd @ dd.T - np.diag([gam**2, 0]), b1 @ dd.T, 1)
            coupling = max(abs(np.linalg.eigvals(x @ y))) / gam**2
            print(f"case {case}: γ = {factor}·{pk:.10f}: X min {xmin:.1e}, ∇ {xnab:.2e}, ρ {xrho:.3f}; "
                  f"Y min {ymin:.1e}, ∇ {ynab:.2e}, ρ {yrho:.3f}; ρ(XY)/γ² {coupling:.4f}")


if __name__ == "__main__":
    main()
