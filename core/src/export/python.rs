//! The controller as one Python module, `NAME.py`, needing only numpy: the matrices, a
//! `Controller` class with `step(y, r_new)` and `reset()`, `state_space()` (the
//! controller's realisations as numpy matrices) and `ss()`, the same as `control.ss`
//! objects with the sample time where python-control is installed.

use super::text::{fill, prefixed, wrapped};
use super::{File, Runnable};
use crate::linalg::row_major;

const TEMPLATE: &str = r#"import numpy as np

NY = @NY@  # measurements y
NR = @NR@  # previewed channels r
NU = @NU@  # controls u
NX = @NX@  # controller order n_K
N = @N@  # ring-buffer length (samples of r kept)
NV = @NV@  # length of v = F [r(k-N); ...; r(k-1)]
TS = @TS@  # sample time (s)

# K = [A B; C D] on [xi; y; r(k-N); r(k); v] -> [xi(k+1); u(k)]
K = np.array([
@K@
], dtype=float).reshape(NX + NU, NX + NY + 2 * NR + NV)

# F: v = F [r(k-N); ...; r(k-1)]
F = np.array([
@F@
], dtype=float).reshape(NV, N * NR)

def _vector(value, size, what):
    v = np.asarray(value, dtype=float).reshape(-1)
    if v.size != size:
        raise ValueError(f"{what}: expected {size} values, got {v.size}")
    return v

class Controller:
    """The controller from rest; step(y, r_new) returns u(k) as a numpy array."""

    def __init__(self):
        self.reset()

    def reset(self):
        """Back to rest: zero state, r(k-N) ... r(k-1) = 0."""
        self.x = np.zeros(NX)
        self.ring = np.zeros((N, NR))  # r(k-N) ... r(k-1); the oldest in row head
        self.head = 0

    def step(self, y, r_new):
        """One sample: y (NY values), r_new = r(k) (NR values) -> u(k) (NU values)."""
        y = _vector(y, NY, "y")
        r_new = _vector(r_new, NR, "r_new")
        if N > 0:
            window = np.concatenate((self.ring[self.head:], self.ring[:self.head])).reshape(-1)
            r_old = self.ring[self.head]
        else:
            window = np.zeros(0)
            r_old = r_new
        xz = np.concatenate((self.x, y, r_old, r_new, F @ window))
        nxt = K @ xz
        self.x = nxt[:NX]
        if N > 0:
            self.ring[self.head] = r_new
            self.head = (self.head + 1) % N
        return nxt[NX:]

def state_space():
    """The controller as numpy (A, B, C, D) pairs:

    kbar: inputs [y; r(k-N); ...; r(k)], state xi (order NX): the thesis' K-bar;
    full: inputs [y; r(k)], state [xi; r(k-N); ...; r(k-1)] (order NX + N NR), the
          same input-output map as Controller.step.
    """
    nz = NY + 2 * NR + NV
    a, b = K[:NX, :NX], K[:NX, NX:]
    c, d = K[NX:, :NX], K[NX:, NX:]

    def taps(m):
        """[M_y, M_0 ... M_{N-1}, M_N]: the columns acting on y and each r(k-N+j)."""
        my, m_old = m[:, :NY], m[:, NY:NY + NR]
        m_new, m_v = m[:, NY + NR:NY + 2 * NR], m[:, NY + 2 * NR:nz]
        window = m_v @ F if N > 0 else np.zeros((m.shape[0], 0))
        if N > 0:
            window[:, :NR] += m_old
            return my, window, m_new
        return my, window, m_old + m_new

    by, bw, bn = taps(b)
    dy, dw, dn = taps(d)
    kbar = (a, np.hstack((by, bw, bn)), c, np.hstack((dy, dw, dn)))
    n_p = N * NR
    shift = np.eye(n_p, k=NR)  # r(k-N+j) <- r(k-N+j+1)
    enter = np.zeros((n_p, NR))
    if n_p > 0:
        enter[n_p - NR:, :] = np.eye(NR)
    full_a = np.block([[a, bw], [np.zeros((n_p, NX)), shift]])
    full_b = np.block([[by, bn], [np.zeros((n_p, NY)), enter]])
    full = (full_a, full_b, np.hstack((c, dw)), np.hstack((dy, dn)))
    return {"kbar": kbar, "full": full}

def ss():
    """state_space() as python-control systems with dt = TS (needs python-control)."""
    import control

    return {key: control.ss(*m, TS) for key, m in state_space().items()}
"#;

/// `NAME.py`.
pub fn generate(r: &Runnable, name: &str) -> File {
    let k = &r.controller;
    let body = fill(
        TEMPLATE,
        r,
        &[
            ("@K@", wrapped(&row_major(&r.k_matrix()), 4, "    ", ",\n")),
            ("@F@", wrapped(&row_major(&k.fir), 4, "    ", ",\n")),
        ],
    );
    let doc = prefixed(&r.description(name), "");
    let use_line =
        format!("Use: from {name} import Controller; c = Controller(); u = c.step(y, r_new) once per sample.");
    File { name: format!("{name}.py"), contents: format!("\"\"\"{doc}\n\n{use_line}\n\"\"\"\n\n{body}") }
}
