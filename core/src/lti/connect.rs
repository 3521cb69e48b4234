//! Interconnections of state-space systems: series, parallel, stacking, feedback and the
//! lower linear fractional transformation. Every function checks that the systems share
//! one time domain (same kind, same sample time) and that the signal sizes agree.

use super::{StateSpace, TimeDomain};
use crate::error::{Error, Result};
use crate::linalg::balance::{osborne, scale_columns, scale_rows, unscale_rows};
use crate::linalg::{Lu, Matrix, block, block_diag, eye, hstack, sub, vstack, zeros};

/// Sample times that differ by less than this relative amount count as equal.
const TS_RTOL: f64 = 1e-12;

/// The sign of the feedback in [`feedback`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeedbackSign {
    /// `u = r − K·y`, the usual negative feedback.
    Negative,
    /// `u = r + K·y`.
    Positive,
}

/// The common domain of `systems`, or an error naming the first that differs.
fn common_domain(what: &str, systems: &[&StateSpace]) -> Result<TimeDomain> {
    let Some(first) = systems.first() else {
        return Err(Error::input(what, "no systems were given", "pass at least one system"));
    };
    let same = |d: TimeDomain| match (first.domain, d) {
        (TimeDomain::Continuous, TimeDomain::Continuous) => true,
        (TimeDomain::Discrete { ts: a }, TimeDomain::Discrete { ts: b }) => {
            (a - b).abs() <= TS_RTOL * a.abs().max(b.abs())
        }
        _ => false,
    };
    match systems.iter().position(|s| !same(s.domain)) {
        None => Ok(first.domain),
        Some(i) => Err(Error::input(
            what,
            format!("system {} is {} but system 1 is {}", i + 1, describe(systems[i].domain), describe(first.domain)),
            "discretise the continuous systems with one sample time before connecting them",
        )),
    }
}

fn describe(domain: TimeDomain) -> String {
    match domain {
        TimeDomain::Continuous => "continuous".into(),
        TimeDomain::Discrete { ts } => format!("discrete with Ts = {ts}"),
    }
}

/// An error unless `found == expected`, naming the signal.
fn sizes_agree(what: &str, signal: &str, expected: usize, found: usize, fix: &str) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(Error::dimension(what, format!("{expected} {signal}"), format!("{found} {signal}"), fix))
    }
}

/// `g2·g1`: the output of `g1` drives `g2`. With `x = [x₁; x₂]`:
/// `A = [A₁ 0; B₂C₁ A₂]`, `B = [B₁; B₂D₁]`, `C = [D₂C₁ C₂]`, `D = D₂D₁`.
pub fn series(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace> {
    let domain = common_domain("series connection", &[g1, g2])?;
    sizes_agree(
        "series connection",
        "signals",
        g1.outputs(),
        g2.inputs(),
        "g2 must have as many inputs as g1 has outputs",
    )?;
    let a = block(&[&[&g1.a, &zeros(g1.order(), g2.order())], &[&(&g2.b * &g1.c), &g2.a]]);
    let b = vstack(&[&g1.b, &(&g2.b * &g1.d)]);
    let c = hstack(&[&(&g2.d * &g1.c), &g2.c]);
    Ok(StateSpace { a, b, c, d: &g2.d * &g1.d, domain })
}

/// `g1 + g2` (same inputs, outputs added): `A = diag(A₁, A₂)`, `B = [B₁; B₂]`,
/// `C = [C₁ C₂]`, `D = D₁ + D₂`.
pub fn parallel(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace> {
    let domain = common_domain("parallel connection", &[g1, g2])?;
    let fix = "give both systems the same numbers of inputs and of outputs";
    sizes_agree("parallel connection", "inputs", g1.inputs(), g2.inputs(), fix)?;
    sizes_agree("parallel connection", "outputs", g1.outputs(), g2.outputs(), fix)?;
    Ok(StateSpace {
        a: block_diag(&[&g1.a, &g2.a]),
        b: vstack(&[&g1.b, &g2.b]),
        c: hstack(&[&g1.c, &g2.c]),
        d: &g1.d + &g2.d,
        domain,
    })
}

/// `diag(G₁, G₂, …)`: independent systems side by side, inputs and outputs concatenated.
pub fn append(systems: &[&StateSpace]) -> Result<StateSpace> {
    let domain = common_domain("append", systems)?;
    let diag = |f: fn(&StateSpace) -> &Matrix| block_diag(&parts(systems, f));
    Ok(StateSpace { a: diag(|s| &s.a), b: diag(|s| &s.b), c: diag(|s| &s.c), d: diag(|s| &s.d), domain })
}

/// `[G₁; G₂; …]`: one input vector drives every system, outputs concatenated.
pub fn stack_outputs(systems: &[&StateSpace]) -> Result<StateSpace> {
    let domain = common_domain("output stacking", systems)?;
    for s in systems {
        sizes_agree(
            "output stacking",
            "inputs",
            systems[0].inputs(),
            s.inputs(),
            "stacked systems must share their inputs",
        )?;
    }
    let all = |f| parts(systems, f);
    Ok(StateSpace {
        a: block_diag(&all(|s| &s.a)),
        b: vstack(&all(|s| &s.b)),
        c: block_diag(&all(|s| &s.c)),
        d: vstack(&all(|s| &s.d)),
        domain,
    })
}

/// `[G₁, G₂, …]`: inputs concatenated, outputs added.
pub fn stack_inputs(systems: &[&StateSpace]) -> Result<StateSpace> {
    let domain = common_domain("input stacking", systems)?;
    for s in systems {
        sizes_agree(
            "input stacking",
            "outputs",
            systems[0].outputs(),
            s.outputs(),
            "stacked systems must share their outputs",
        )?;
    }
    let all = |f| parts(systems, f);
    Ok(StateSpace {
        a: block_diag(&all(|s| &s.a)),
        b: block_diag(&all(|s| &s.b)),
        c: hstack(&all(|s| &s.c)),
        d: hstack(&all(|s| &s.d)),
        domain,
    })
}

/// The closed loop `y = G(r ± K y)`, i.e. `G(I ∓ KG)⁻¹` from `r` to `y`, computed as the
/// lower LFT of `P = [G G; G G]` with `±K` (see [`lft`]), or, when K is a static gain,
/// by [`static_feedback`].
pub fn feedback(g: &StateSpace, k: &StateSpace, sign: FeedbackSign) -> Result<StateSpace> {
    common_domain("feedback", &[g, k])?;
    let fix = "K must have as many inputs as G has outputs, and as many outputs as G has inputs";
    sizes_agree("feedback", "controller inputs (the outputs of G)", g.outputs(), k.inputs(), fix)?;
    sizes_agree("feedback", "controller outputs (the inputs of G)", g.inputs(), k.outputs(), fix)?;
    if k.order() == 0 {
        return static_feedback(g, &k.d, sign);
    }
    let p = StateSpace {
        a: g.a.clone(),
        b: hstack(&[&g.b, &g.b]),
        c: vstack(&[&g.c, &g.c]),
        d: block(&[&[&g.d, &g.d], &[&g.d, &g.d]]),
        domain: g.domain,
    };
    let k = match sign {
        FeedbackSign::Negative => k.scaled(-1.0),
        FeedbackSign::Positive => k.clone(),
    };
    lft(&p, &k, g.outputs(), g.inputs())
}

/// The closed loop `y = G(r ± K y)` around a static gain K, in the sizes of G alone:
/// with `E = (I ∓ D K)⁻¹` (outputs × outputs of G), `A ← A ± B K E C`,
/// `B ← B ± B K E D`, `C ← E C`, `D ← E D`. The LFT of [`lft`] would factor a matrix of
/// the size of G's inputs plus outputs, which grows with a long input vector (the
/// preview controller's `[y; r(k−N); …; r(k)]`) where this does not.
fn static_feedback(g: &StateSpace, k: &Matrix, sign: FeedbackSign) -> Result<StateSpace> {
    let s = match sign {
        FeedbackSign::Negative => -1.0,
        FeedbackSign::Positive => 1.0,
    };
    let loop_gain = eye(g.outputs()) - times(s, &(&g.d * k));
    let lu = Lu::new(&loop_gain, "I ∓ D·K").map_err(|_| {
        Error::input(
            "feedback",
            "I ∓ D·K is singular: the direct feedthroughs of G and of the static gain K close an algebraic loop with no solution",
            "make G strictly proper (zero D), or change the gains so that I ∓ D·K is invertible",
        )
    })?;
    let (ec, ed) = (lu.solve(&g.c), lu.solve(&g.d));
    let bk = times(s, &(&g.b * k));
    Ok(StateSpace { a: &g.a + &(&bk * &ec), b: &g.b + &(&bk * &ed), c: ec, d: ed, domain: g.domain })
}

/// The lower LFT `Fl(P, K) = P₁₁ + P₁₂K(I − P₂₂K)⁻¹P₂₁` (thesis, Notation), where the
/// last `ny` outputs of `P` are measured by `K` and the last `nu` inputs of `P` are driven
/// by it. With `v = [u; y]` the loop equations `u = C_K x_K + D_K y`,
/// `y = C₂x + D₂₁w + D₂₂u` read `L v = M [x; x_K] + N w` with
/// `L = [I −D_K; −D₂₂ I]`, `M = [0 C_K; C₂ 0]`, `N = [0; D₂₁]`; then
/// `A = diag(A, A_K) + diag(B₂, B_K)L⁻¹M`, `B = [B₁; 0] + diag(B₂, B_K)L⁻¹N`,
/// `C = [C₁ 0] + [D₁₂ 0]L⁻¹M`, `D = D₁₁ + [D₁₂ 0]L⁻¹N`. `L` is singular exactly when
/// `I − D₂₂D_K` is: the loop is then algebraic and has no solution.
pub fn lft(p: &StateSpace, k: &StateSpace, ny: usize, nu: usize) -> Result<StateSpace> {
    let domain = common_domain("linear fractional transformation", &[p, k])?;
    let what = "linear fractional transformation";
    if ny > p.outputs() || nu > p.inputs() {
        return Err(Error::dimension(
            what,
            format!("at most {} measurements and {} controls (the outputs and inputs of P)", p.outputs(), p.inputs()),
            format!("{ny} measurements and {nu} controls"),
            "choose ny and nu no larger than P's numbers of outputs and inputs",
        ));
    }
    sizes_agree(what, "controller inputs (measurements ny)", ny, k.inputs(), "K must have ny inputs and nu outputs")?;
    sizes_agree(what, "controller outputs (controls nu)", nu, k.outputs(), "K must have ny inputs and nu outputs")?;
    let (n, nk, nw, nz) = (p.order(), k.order(), p.inputs() - nu, p.outputs() - ny);
    let (b1, b2) = (sub(&p.b, 0, 0, n, nw), sub(&p.b, 0, nw, n, nu));
    let (c1, c2) = (sub(&p.c, 0, 0, nz, n), sub(&p.c, nz, 0, ny, n));
    let (d11, d12) = (sub(&p.d, 0, 0, nz, nw), sub(&p.d, 0, nw, nz, nu));
    let (d21, d22) = (sub(&p.d, nz, 0, ny, nw), sub(&p.d, nz, nw, ny, nu));
    // The loop equation L·[u; y] = …, solved after an exact diagonal similarity
    // (powers of two) that balances L: with u and y in very different units (D_K ~ 1e12,
    // D22 ~ 1e-12) the LU's pivot test would otherwise call a well-posed loop singular.
    let l = block(&[&[&eye(nu), &times(-1.0, &k.d)], &[&times(-1.0, &d22), &eye(ny)]]);
    let t = osborne(&l, &[], &[]);
    let lu = Lu::new(&scale_rows(&scale_columns(&l, &t), &t), "I - D22·DK").map_err(|_| {
        Error::input(
            what,
            "I − D22·DK is singular: the direct feedthroughs of P (from u to y) and of K close an algebraic loop with no solution",
            "make P22 or K strictly proper (zero D), or change the gains so that I − D22·DK is invertible",
        )
    })?;
    let m = block(&[&[&zeros(nu, n), &k.c], &[&c2, &zeros(ny, nk)]]);
    let big_n = vstack(&[&zeros(nu, nw), &d21]);
    let solve = |rhs: &Matrix| unscale_rows(&lu.solve(&scale_rows(rhs, &t)), &t);
    let (vx, vw) = (solve(&m), solve(&big_n));
    let drive = block_diag(&[&b2, &k.b]);
    let d12_0 = hstack(&[&d12, &zeros(nz, ny)]);
    Ok(StateSpace {
        a: &block_diag(&[&p.a, &k.a]) + &(&drive * &vx),
        b: &vstack(&[&b1, &zeros(nk, nw)]) + &(&drive * &vw),
        c: &hstack(&[&c1, &zeros(nz, nk)]) + &(&d12_0 * &vx),
        d: &d11 + &(&d12_0 * &vw),
        domain,
    })
}

/// `k·m`.
fn times(k: f64, m: &Matrix) -> Matrix {
    faer::Scale(k) * m
}

/// One matrix of every system, e.g. `parts(systems, |s| &s.a)`.
fn parts<'a>(systems: &[&'a StateSpace], f: fn(&StateSpace) -> &Matrix) -> Vec<&'a Matrix> {
    systems.iter().map(|s| f(s)).collect()
}

impl StateSpace {
    /// `k·G`: the outputs scaled by `k` (`C ← kC`, `D ← kD`).
    pub fn scaled(&self, k: f64) -> StateSpace {
        StateSpace { c: times(k, &self.c), d: times(k, &self.d), ..self.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{c64, from_row_slice};
    use crate::lti::test_support::{distance, inverse, response, scalar};
    use faer::Mat;

    const TS: TimeDomain = TimeDomain::Discrete { ts: 0.1 };

    /// A system with deterministic, unstructured entries.
    fn system(n: usize, m: usize, p: usize, seed: f64) -> StateSpace {
        let entry = |k: usize| ((k as f64 + 1.0) * seed).sin();
        let mat = |r: usize, c: usize, off: usize| Mat::from_fn(r, c, |i, j| entry(off + i * c + j));
        StateSpace::new(mat(n, n, 0), mat(n, m, 100), mat(p, n, 200), mat(p, m, 300), TS).unwrap()
    }

    fn points() -> [c64; 3] {
        [c64::new(0.4, 0.9), c64::new(-1.5, 0.2), c64::new(2.0, -3.0)]
    }

    /// `m` restricted to rows `r0..r0+nr` and columns `c0..c0+nc`.
    fn part(m: &Mat<c64>, r0: usize, c0: usize, nr: usize, nc: usize) -> Mat<c64> {
        m.as_ref().submatrix(r0, c0, nr, nc).to_owned()
    }

    #[test]
    fn series_and_parallel_match_products_and_sums() {
        let (g1, g2, g3) = (system(2, 1, 2, 0.7), system(3, 2, 1, 1.3), system(1, 1, 2, 2.1));
        let s = series(&g1, &g2).unwrap();
        let p = parallel(&g1, &g3).unwrap();
        for x in points() {
            assert!(distance(&response(&s, x), &(response(&g2, x) * response(&g1, x))) < 1e-12);
            assert!(distance(&response(&p, x), &(response(&g1, x) + response(&g3, x))) < 1e-12);
        }
        assert!(matches!(series(&g1, &g3), Err(Error::Dimension { .. })));
        assert!(matches!(parallel(&g1, &g2), Err(Error::Dimension { .. })));
    }

    #[test]
    fn stacking_places_blocks() {
        let (g1, g2) = (system(2, 1, 2, 0.7), system(1, 1, 1, 1.9));
        let (o, i, a) = (
            stack_outputs(&[&g1, &g2]).unwrap(),
            stack_inputs(&[&g2, &g2.scaled(2.0)]).unwrap(),
            append(&[&g1, &g2]).unwrap(),
        );
        assert_eq!((a.inputs(), a.outputs()), (2, 3));
        for x in points() {
            let (h1, h2) = (response(&g1, x), response(&g2, x));
            let ho = response(&o, x);
            assert!(distance(&part(&ho, 0, 0, 2, 1), &h1) < 1e-12 && distance(&part(&ho, 2, 0, 1, 1), &h2) < 1e-12);
            let hi = response(&i, x);
            assert!(distance(&part(&hi, 0, 0, 1, 1), &h2) < 1e-12);
            assert!((hi[(0, 1)] - h2[(0, 0)] * 2.0).norm() < 1e-12);
            let ha = response(&a, x);
            assert!(distance(&part(&ha, 0, 0, 2, 1), &h1) < 1e-12 && distance(&part(&ha, 2, 1, 1, 1), &h2) < 1e-12);
            assert!(part(&ha, 0, 1, 2, 1).norm_max() == 0.0 && part(&ha, 2, 0, 1, 1).norm_max() == 0.0);
        }
        assert!(stack_inputs(&[&g1, &g2]).is_err() && stack_outputs(&[&g1, &system(1, 2, 1, 0.3)]).is_err());
        assert!(append(&[]).is_err());
    }

    #[test]
    fn feedback_matches_closed_loop_formula() {
        let (g, k) = (system(2, 2, 2, 0.45), system(1, 2, 2, 1.7));
        let eye2 = Mat::<c64>::identity(2, 2);
        for (sign, sigma) in [(FeedbackSign::Negative, -1.0), (FeedbackSign::Positive, 1.0)] {
            let cl = feedback(&g, &k, sign).unwrap();
            for x in points() {
                let (hg, hk) = (response(&g, x), response(&k, x));
                // y = G(r + σKy)  ⇒  y = (I − σGK)⁻¹G r
                let want = inverse(&(&eye2 - faer::Scale(c64::new(sigma, 0.0)) * (&hg * &hk))) * &hg;
                assert!(distance(&response(&cl, x), &want) < 1e-11, "{sign:?} at {x}");
            }
        }
    }

    #[test]
    fn feedback_around_a_static_gain_matches_the_closed_loop_formula() {
        // G with many inputs and few outputs (a preview controller's shape), K static.
        let (g, k) = (system(3, 40, 2, 0.61), system(0, 2, 40, 1.3));
        for (sign, sigma) in [(FeedbackSign::Negative, -1.0), (FeedbackSign::Positive, 1.0)] {
            let cl = feedback(&g, &k, sign).unwrap();
            assert_eq!((cl.order(), cl.inputs(), cl.outputs()), (3, 40, 2));
            for x in points() {
                let (hg, hk) = (response(&g, x), response(&k, x));
                // y = G(r + σKy)  ⇒  y = (I − σGK)⁻¹G r
                let loop_gain = Mat::<c64>::identity(2, 2) - faer::Scale(c64::new(sigma, 0.0)) * (&hg * &hk);
                let want = inverse(&loop_gain) * &hg;
                assert!(distance(&response(&cl, x), &want) < 1e-10, "{sign:?} at {x}");
            }
        }
        let unit = StateSpace::gain(scalar(1.0), TS);
        let e = feedback(&unit, &unit, FeedbackSign::Positive).unwrap_err().to_string();
        assert!(e.contains("algebraic loop"), "{e}");
    }

    #[test]
    fn lft_matches_fl_formula() {
        let (p, k) = (system(3, 3, 3, 0.9), system(2, 2, 1, 0.35));
        let (ny, nu) = (2, 1);
        let cl = lft(&p, &k, ny, nu).unwrap();
        assert_eq!((cl.order(), cl.inputs(), cl.outputs()), (5, 2, 1));
        for x in points() {
            let (hp, hk) = (response(&p, x), response(&k, x));
            let (p11, p12, p21, p22) =
                (part(&hp, 0, 0, 1, 2), part(&hp, 0, 2, 1, 1), part(&hp, 1, 0, 2, 2), part(&hp, 1, 2, 2, 1));
            // Fl(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21
            let loop_inv = inverse(&(Mat::<c64>::identity(2, 2) - &p22 * &hk));
            let want = &p11 + &p12 * &hk * loop_inv * &p21;
            assert!(distance(&response(&cl, x), &want) < 1e-11, "at {x}");
        }
        assert!(lft(&p, &k, 1, 1).is_err() && lft(&p, &k, 4, 1).is_err());
    }

    /// The same loop with its control and its measurements in units 1e-9 of the original
    /// (D22 ~ 1e18, D_K ~ 1e-18): well posed, and the closed loop is the original's.
    /// Unbalanced, the loop equation's LU pivots on D22 and then finds pivots 1e-18 of
    /// that and refuses it.
    #[test]
    fn lft_does_not_depend_on_the_units_of_u_and_y() {
        let (p, k) = (system(3, 3, 3, 0.9), system(2, 2, 1, 0.35));
        let (ny, nu) = (2, 1);
        let (su, sy) = (1e9, [1e9, 1e9]);
        // u = su·u′, y′ = Sy·y: P's u column times su, its y rows times Sy; K′ = su⁻¹·K·Sy⁻¹.
        let p2 = StateSpace {
            b: Matrix::from_fn(3, 3, |i, j| p.b[(i, j)] * if j == 2 { su } else { 1.0 }),
            c: Matrix::from_fn(3, 3, |i, j| p.c[(i, j)] * if i >= 1 { sy[i - 1] } else { 1.0 }),
            d: Matrix::from_fn(3, 3, |i, j| {
                p.d[(i, j)] * if i >= 1 { sy[i - 1] } else { 1.0 } * if j == 2 { su } else { 1.0 }
            }),
            ..p.clone()
        };
        let k2 = StateSpace {
            b: Matrix::from_fn(2, 2, |i, j| k.b[(i, j)] / sy[j]),
            c: Matrix::from_fn(1, 2, |i, j| k.c[(i, j)] / su),
            d: Matrix::from_fn(1, 2, |i, j| k.d[(i, j)] / (su * sy[j])),
            ..k.clone()
        };
        let (cl, cl2) = (lft(&p, &k, ny, nu).unwrap(), lft(&p2, &k2, ny, nu).unwrap());
        for x in points() {
            let want = response(&cl, x);
            assert!(distance(&response(&cl2, x), &want) < 1e-11, "at {x}");
        }
    }

    #[test]
    fn algebraic_loop_and_domains_are_reported() {
        let p = StateSpace::gain(from_row_slice(2, 2, &[0.0, 1.0, 1.0, 1.0]), TS);
        let e = lft(&p, &StateSpace::gain(scalar(1.0), TS), 1, 1).unwrap_err().to_string();
        assert!(e.contains("algebraic loop"), "{e}");
        let c = StateSpace::gain(scalar(1.0), TimeDomain::Continuous);
        let e = series(&system(1, 1, 1, 0.5), &c).unwrap_err().to_string();
        assert!(e.contains("continuous") && e.contains("Ts = 0.1"), "{e}");
        let other = StateSpace { domain: TimeDomain::Discrete { ts: 0.2 }, ..system(1, 1, 1, 0.5) };
        assert!(parallel(&system(1, 1, 1, 0.5), &other).is_err());
    }
}
