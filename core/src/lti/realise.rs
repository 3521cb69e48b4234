//! State-space realisations of transfer functions and transfer matrices.

use super::{StateSpace, TransferFunction, connect, poly};
use crate::error::{Error, Result};
use crate::linalg::{from_row_slice, zeros};

impl TransferFunction {
    /// A realisation in controller canonical form (the layout of MATLAB's and SciPy's
    /// `tf2ss`). With `den = xⁿ + a₁xⁿ⁻¹ + … + aₙ` and `num = b₀xⁿ + … + bₙ`:
    /// `A` has first row `[−a₁ … −aₙ]` and ones on the subdiagonal, `B = e₁`,
    /// `C = [b₁ − b₀a₁, …, bₙ − b₀aₙ]`, `D = b₀`. Improper transfer functions
    /// (deg num > deg den) have no realisation and are an error.
    pub fn to_state_space(&self) -> Result<StateSpace> {
        let g = TransferFunction::new(self.num.clone(), self.den.clone(), self.domain)?;
        if !g.is_proper() {
            return Err(Error::input(
                "transfer function",
                format!(
                    "{g} is improper (numerator degree {} > denominator degree {}), so it has no state-space realisation",
                    poly::degree(&g.num),
                    poly::degree(&g.den)
                ),
                "add poles (e.g. a fast roll-off 1/(0.001s + 1)) or lower the numerator degree",
            ));
        }
        let n = g.den.len() - 1;
        let b: Vec<f64> = std::iter::repeat_n(0.0, n + 1 - g.num.len()).chain(g.num.iter().copied()).collect();
        let mut a = zeros(n, n);
        for j in 0..n {
            a[(0, j)] = -g.den[j + 1];
        }
        for i in 1..n {
            a[(i, i - 1)] = 1.0;
        }
        let mut bm = zeros(n, 1);
        if n > 0 {
            bm[(0, 0)] = 1.0;
        }
        let c: Vec<f64> = (1..=n).map(|i| b[i] - b[0] * g.den[i]).collect();
        StateSpace::new(a, bm, from_row_slice(1, n, &c), from_row_slice(1, 1, &[b[0]]), g.domain)
    }
}

impl StateSpace {
    /// A realisation of the transfer matrix `entries` (rows are outputs, columns inputs),
    /// built channel by channel: each entry is realised by
    /// [`TransferFunction::to_state_space`], each column is stacked by
    /// [`connect::stack_outputs`] and the columns side by side by
    /// [`connect::stack_inputs`]. The order is the sum of the entries' orders; reduce it
    /// with [`StateSpace::minimal`]. Constant entries (static gains, whose text says
    /// nothing about s or z) take the domain of the first dynamic entry; the dynamic
    /// entries must share one domain.
    pub fn from_transfer_matrix(entries: &[Vec<TransferFunction>]) -> Result<StateSpace> {
        let field = "transfer matrix";
        let cols = entries.first().map_or(0, Vec::len);
        if cols == 0 {
            return Err(Error::input(field, "it has no entries", "give at least one row with one transfer function"));
        }
        if let Some(i) = entries.iter().position(|row| row.len() != cols) {
            return Err(Error::dimension(
                format!("{field}, row {}", i + 1),
                format!("{cols} entries like row 1"),
                format!("{} entries", entries[i].len()),
                "give every row one transfer function per input",
            ));
        }
        let is_static = |g: &TransferFunction| poly::degree(&g.num) == 0 && poly::degree(&g.den) == 0;
        let domain = entries.iter().flatten().find(|g| !is_static(g)).unwrap_or(&entries[0][0]).domain;
        let realise = |g: &TransferFunction| {
            let g = if is_static(g) { TransferFunction { domain, ..g.clone() } } else { g.clone() };
            g.to_state_space()
        };
        let realised: Vec<Vec<StateSpace>> =
            entries.iter().map(|row| row.iter().map(realise).collect()).collect::<Result<_>>()?;
        let columns: Vec<StateSpace> = (0..cols)
            .map(|j| connect::stack_outputs(&realised.iter().map(|row| &row[j]).collect::<Vec<_>>()))
            .collect::<Result<_>>()?;
        connect::stack_inputs(&columns.iter().collect::<Vec<_>>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::c64;
    use crate::lti::TimeDomain;
    use crate::lti::test_support::{response, scalar};

    /// Discrete (Ts = 0.01) when the text has a z, else continuous.
    fn tf(text: &str) -> TransferFunction {
        TransferFunction::parse(text, text.contains('z').then_some(0.01)).unwrap()
    }

    fn points() -> Vec<c64> {
        vec![c64::new(0.3, 0.7), c64::new(-2.0, 5.0), c64::new(0.0, 0.1), c64::new(4.0, -1.0)]
    }

    #[test]
    fn realisation_has_the_same_transfer_function() {
        for text in [
            "101/(s^3+2s^2+101s)",
            "(s+1)^2/(s*(s+3))",
            "100*(z-0.5)/(z^2-1.8*z+0.81)",
            "0.5",
            "(2s^2 - 3)/(s^2 + 0.5 s + 4)",
        ] {
            let g = tf(text);
            let ss = g.to_state_space().unwrap();
            assert_eq!(ss.order(), poly::degree(&g.den));
            for x in points() {
                let (h, want) = (response(&ss, x)[(0, 0)], g.evaluate(x));
                assert!((h - want).norm() < 1e-12 * want.norm().max(1.0), "{text} at {x}: {h} vs {want}");
            }
        }
    }

    #[test]
    fn improper_is_rejected_with_the_degrees() {
        let e = tf("s^2/(s+1)").to_state_space().unwrap_err().to_string();
        assert!(e.contains("improper") && e.contains("degree 2 > denominator degree 1"), "{e}");
    }

    #[test]
    fn transfer_matrix_channels() {
        let entries =
            vec![vec![tf("1/(s+1)"), tf("2/(s^2+s+1)"), tf("3")], vec![tf("(s-1)/(s+4)"), tf("0"), tf("s/(s+2)")]];
        let ss = StateSpace::from_transfer_matrix(&entries).unwrap();
        assert_eq!((ss.outputs(), ss.inputs(), ss.order()), (2, 3, 5));
        for x in points() {
            let h = response(&ss, x);
            for (i, row) in entries.iter().enumerate() {
                for (j, g) in row.iter().enumerate() {
                    assert!((h[(i, j)] - g.evaluate(x)).norm() < 1e-12, "entry ({i},{j}) at {x}");
                }
            }
        }
        let gain = TransferFunction::parse("3", Some(0.01)).unwrap();
        let with_gain = StateSpace::from_transfer_matrix(&[vec![tf("1/(s+1)"), gain]]).unwrap();
        assert_eq!(with_gain.domain, TimeDomain::Continuous);
        let mixed = vec![vec![tf("1/(s+1)"), tf("1/(z+1)")]];
        assert!(StateSpace::from_transfer_matrix(&mixed).unwrap_err().to_string().contains("discretise"));
        let ragged = vec![vec![tf("1")], vec![tf("1"), tf("2")]];
        assert!(StateSpace::from_transfer_matrix(&ragged).unwrap_err().to_string().contains("row 2"));
        assert_eq!(tf("3").to_state_space().unwrap(), StateSpace::gain(scalar(3.0), TimeDomain::Continuous));
    }
}

#[cfg(test)]
mod properties {
    use crate::linalg::c64;
    use crate::lti::test_support::response;
    use crate::lti::{TimeDomain, TransferFunction};
    use proptest::prelude::*;

    /// A proper transfer function with a monic denominator of degree 1..=5.
    fn proper() -> impl Strategy<Value = TransferFunction> {
        (1usize..=5).prop_flat_map(|n| {
            (prop::collection::vec(-10.0..10.0f64, n + 1), prop::collection::vec(-10.0..10.0f64, n)).prop_map(
                |(num, tail)| {
                    let den = std::iter::once(1.0).chain(tail).collect();
                    TransferFunction::new(num, den, TimeDomain::Discrete { ts: 0.1 }).unwrap()
                },
            )
        })
    }

    proptest! {
        #[test]
        fn realisation_reproduces_the_transfer_function(g in proper(), re in -2.0..2.0f64, im in 0.1..2.0f64) {
            let x = c64::new(re, im);
            let want = g.evaluate(x);
            let h = response(&g.to_state_space().unwrap(), x)[(0, 0)];
            prop_assume!(want.norm() < 1e6);
            prop_assert!((h - want).norm() <= 1e-9 * want.norm().max(1.0), "{g} at {x}: {h} vs {want}");
        }

        #[test]
        fn display_parses_back_exactly(g in proper()) {
            let again = TransferFunction::parse(&g.to_string(), Some(0.1)).unwrap();
            prop_assert_eq!(again, g);
        }

        #[test]
        fn zero_pole_gain_round_trip(g in proper()) {
            let back = g.to_zero_pole_gain().unwrap().to_transfer_function().unwrap();
            let x = c64::new(0.3, 1.7);
            let (a, b) = (back.evaluate(x), g.evaluate(x));
            prop_assert!((a - b).norm() <= 1e-7 * b.norm().max(1.0), "{g}: {a} vs {b}");
        }
    }
}
