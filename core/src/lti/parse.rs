//! Reading transfer functions from text such as `101/(s^3+2s^2+101s)` or
//! `100*(z-0.5)/(z^2-1.8*z+0.81)`.
//!
//! Grammar (whitespace is ignored; positions in errors count characters from 1):
//!
//! ```text
//! expr     := term (("+" | "-") term)*
//! term     := product (("*" | "/") product)*
//! product  := unary unary*            implicit multiplication: 2s, 2(s+1), (s+1)(s+2)
//! unary    := ("-" | "+") unary | power
//! power    := atom ("^" exponent)?     "**" is accepted for "^"
//! exponent := ["-" | "+"] integer | "(" ["-" | "+"] integer ")"
//! atom     := number | "s" | "z" | "(" expr ")"
//! ```
//!
//! Implicit multiplication binds tighter than `*` and `/`, so `1/s(s+1)` is
//! `1/(s(s+1))` and `1/2s` is `1/(2s)`. Every sub-expression is evaluated exactly as a
//! ratio of polynomials, so negative powers (`1/(1-z^-1)` = `z/(z-1)`) are as clean as
//! positive ones; a common factor `xᵏ` of the final numerator and denominator (which
//! negative powers create) is cancelled, no other factor is.

use super::{TimeDomain, TransferFunction, poly};
use crate::error::{Error, Result};

/// The largest polynomial degree an expression may reach.
const MAX_DEGREE: usize = 200;

const FIELD: &str = "transfer function";

#[derive(Debug, Clone, Copy, PartialEq)]
enum Token {
    Number(f64),
    Variable(char),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    Open,
    Close,
    End,
}

impl Token {
    fn describe(self) -> String {
        match self {
            Token::Number(v) => format!("the number {v}"),
            Token::Variable(c) => format!("`{c}`"),
            Token::Plus => "`+`".into(),
            Token::Minus => "`-`".into(),
            Token::Star => "`*`".into(),
            Token::Slash => "`/`".into(),
            Token::Caret => "`^`".into(),
            Token::Open => "`(`".into(),
            Token::Close => "`)`".into(),
            Token::End => "the end of the expression".into(),
        }
    }

    /// Whether the token can begin a factor of an implicit product.
    fn starts_factor(self) -> bool {
        matches!(self, Token::Number(_) | Token::Variable(_) | Token::Open)
    }
}

fn syntax(position: usize, problem: impl std::fmt::Display) -> Error {
    Error::input(
        FIELD,
        format!("at character {position}: {problem}"),
        "write a ratio of polynomials in s (continuous) or z (discrete), e.g. 101/(s^3 + 2s^2 + 101s) or 0.5*(z - 0.5)/(z^2 - 1.8z + 0.81)",
    )
}

/// Splits `text` into tokens, each with its 1-based character position.
fn tokenize(text: &str) -> Result<Vec<(Token, usize)>> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let (c, at) = (chars[i], i + 1);
        let single = match c {
            ' ' | '\t' | '\n' | '\r' => None,
            '+' => Some(Token::Plus),
            '-' => Some(Token::Minus),
            '*' if chars.get(i + 1) == Some(&'*') => {
                i += 1;
                Some(Token::Caret)
            }
            '*' | '·' | '×' => Some(Token::Star),
            '/' => Some(Token::Slash),
            '^' => Some(Token::Caret),
            '(' => Some(Token::Open),
            ')' => Some(Token::Close),
            's' | 'z' => Some(Token::Variable(c)),
            '0'..='9' | '.' => {
                let (value, next) = number(&chars, i)?;
                tokens.push((Token::Number(value), at));
                i = next;
                continue;
            }
            other => {
                return Err(syntax(at, format!("unexpected character `{other}` (the variable must be s or z)")));
            }
        };
        tokens.extend(single.map(|t| (t, at)));
        i += 1;
    }
    tokens.push((Token::End, chars.len() + 1));
    Ok(tokens)
}

/// Reads the number starting at `chars[start]`: digits with at most one point, then an
/// optional exponent `e±digits`. Returns the value and the index after it.
fn number(chars: &[char], start: usize) -> Result<(f64, usize)> {
    let digits_from = |i: usize| (i..chars.len()).find(|&k| !chars[k].is_ascii_digit()).unwrap_or(chars.len());
    let mut end = digits_from(start);
    if chars.get(end) == Some(&'.') {
        end = digits_from(end + 1);
    }
    if matches!(chars.get(end), Some('e' | 'E')) {
        let sign = usize::from(matches!(chars.get(end + 1), Some('+' | '-')));
        let exp_end = digits_from(end + 1 + sign);
        if exp_end == end + 1 + sign {
            return Err(syntax(end + 1, "expected the digits of an exponent after `e` (as in 1e-3)"));
        }
        end = exp_end;
    }
    let text: String = chars[start..end].iter().collect();
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok((v, end)),
        Ok(_) => Err(syntax(start + 1, format!("the number {text} is too large"))),
        Err(_) => Err(syntax(start + 1, format!("`{text}` is not a number"))),
    }
}

/// A ratio of polynomials, kept unreduced while the expression is evaluated.
#[derive(Debug, Clone)]
struct Rational {
    num: Vec<f64>,
    den: Vec<f64>,
}

impl Rational {
    fn constant(c: f64) -> Self {
        Rational { num: vec![c], den: vec![1.0] }
    }

    fn checked(self, position: usize) -> Result<Self> {
        let degree = poly::degree(&self.num).max(poly::degree(&self.den));
        if degree > MAX_DEGREE {
            return Err(syntax(
                position,
                format!("the expression reaches degree {degree}, above the limit {MAX_DEGREE}"),
            ));
        }
        Ok(self)
    }

    fn add(self, other: Rational, position: usize) -> Result<Self> {
        let r = if self.den == other.den {
            Rational { num: poly::add(&self.num, &other.num), den: self.den }
        } else {
            Rational {
                num: poly::add(&poly::mul(&self.num, &other.den), &poly::mul(&other.num, &self.den)),
                den: poly::mul(&self.den, &other.den),
            }
        };
        r.checked(position)
    }

    fn negate(self) -> Self {
        Rational { num: poly::scale(&self.num, -1.0), den: self.den }
    }

    fn mul(self, other: Rational, position: usize) -> Result<Self> {
        Rational { num: poly::mul(&self.num, &other.num), den: poly::mul(&self.den, &other.den) }.checked(position)
    }

    fn invert(self, position: usize) -> Result<Self> {
        if poly::is_zero(&self.num) {
            return Err(syntax(position, "division by zero"));
        }
        Ok(Rational { num: self.den, den: self.num })
    }

    fn pow(self, k: i64, position: usize) -> Result<Self> {
        let base = if k < 0 { self.invert(position)? } else { self };
        let k = k.unsigned_abs();
        let degree = poly::degree(&base.num).max(poly::degree(&base.den)) as u64 * k;
        if degree > MAX_DEGREE as u64 {
            return Err(syntax(position, format!("the power reaches degree {degree}, above the limit {MAX_DEGREE}")));
        }
        let k = k as u32;
        Ok(Rational { num: poly::pow(&base.num, k), den: poly::pow(&base.den, k) })
    }

    /// Cancels the common factor `xᵏ` (trailing zero coefficients of both).
    fn cancel_common_power(mut self) -> Self {
        if !poly::is_zero(&self.num) {
            let k = poly::zero_root_multiplicity(&self.num).min(poly::zero_root_multiplicity(&self.den));
            self.num.truncate(self.num.len() - k);
            self.den.truncate(self.den.len() - k);
        }
        self
    }
}

/// A recursive-descent parser over the token list; remembers the variable it has seen.
struct Parser {
    tokens: Vec<(Token, usize)>,
    next: usize,
    variable: Option<(char, usize)>,
}

impl Parser {
    fn peek(&self) -> (Token, usize) {
        self.tokens[self.next]
    }

    fn advance(&mut self) -> (Token, usize) {
        let t = self.peek();
        if t.0 != Token::End {
            self.next += 1;
        }
        t
    }

    fn unexpected<T>(&self, expected: &str) -> Result<T> {
        let (token, at) = self.peek();
        Err(syntax(at, format!("expected {expected}, found {}", token.describe())))
    }

    fn expr(&mut self) -> Result<Rational> {
        let mut value = self.term()?;
        loop {
            let (token, at) = self.peek();
            match token {
                Token::Plus | Token::Minus => {
                    self.advance();
                    let rhs = self.term()?;
                    let rhs = if token == Token::Minus { rhs.negate() } else { rhs };
                    value = value.add(rhs, at)?;
                }
                _ => return Ok(value),
            }
        }
    }

    fn term(&mut self) -> Result<Rational> {
        let mut value = self.product()?;
        loop {
            let (token, at) = self.peek();
            match token {
                Token::Star => {
                    self.advance();
                    value = value.mul(self.product()?, at)?;
                }
                Token::Slash => {
                    self.advance();
                    value = value.mul(self.product()?.invert(at)?, at)?;
                }
                _ => return Ok(value),
            }
        }
    }

    fn product(&mut self) -> Result<Rational> {
        let mut value = self.unary()?;
        while self.peek().0.starts_factor() {
            let at = self.peek().1;
            value = value.mul(self.unary()?, at)?;
        }
        Ok(value)
    }

    fn unary(&mut self) -> Result<Rational> {
        match self.peek().0 {
            Token::Minus => {
                self.advance();
                Ok(self.unary()?.negate())
            }
            Token::Plus => {
                self.advance();
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Rational> {
        let base = self.atom()?;
        if self.peek().0 != Token::Caret {
            return Ok(base);
        }
        let at = self.advance().1;
        let k = self.exponent()?;
        base.pow(k, at)
    }

    fn exponent(&mut self) -> Result<i64> {
        let parenthesised = self.peek().0 == Token::Open;
        if parenthesised {
            self.advance();
        }
        let negative = match self.peek().0 {
            Token::Minus => {
                self.advance();
                true
            }
            Token::Plus => {
                self.advance();
                false
            }
            _ => false,
        };
        let (token, at) = self.peek();
        let Token::Number(v) = token else {
            return self.unexpected("an integer exponent");
        };
        if v.fract() != 0.0 || v > MAX_DEGREE as f64 {
            return Err(syntax(at, format!("the exponent {v} is not an integer between 0 and {MAX_DEGREE}")));
        }
        self.advance();
        if parenthesised {
            self.expect_close()?;
        }
        Ok(if negative { -(v as i64) } else { v as i64 })
    }

    fn expect_close(&mut self) -> Result<()> {
        if self.peek().0 == Token::Close {
            self.advance();
            Ok(())
        } else {
            self.unexpected("`)`")
        }
    }

    fn atom(&mut self) -> Result<Rational> {
        let (token, at) = self.peek();
        match token {
            Token::Number(v) => {
                self.advance();
                Ok(Rational::constant(v))
            }
            Token::Variable(c) => {
                self.see_variable(c, at)?;
                self.advance();
                Ok(Rational { num: vec![1.0, 0.0], den: vec![1.0] })
            }
            Token::Open => {
                self.advance();
                let inner = self.expr()?;
                self.expect_close()?;
                Ok(inner)
            }
            _ => self.unexpected("a number, `s`, `z` or `(`"),
        }
    }

    fn see_variable(&mut self, c: char, at: usize) -> Result<()> {
        match self.variable {
            Some((seen, first)) if seen != c => Err(syntax(
                at,
                format!(
                    "`{c}` mixes with `{seen}` (character {first}); use s for a continuous system or z for a discrete one, not both"
                ),
            )),
            Some(_) => Ok(()),
            None => {
                self.variable = Some((c, at));
                Ok(())
            }
        }
    }
}

impl TransferFunction {
    /// Reads a rational expression in `s` (continuous) or `z` (discrete), e.g.
    /// `101/(s^3+2s^2+101s)`, `100*(z-0.5)/(z^2-1.8*z+0.81)`, `1e-3 z/(z-1)`,
    /// `1/(1-z^-1)` or `0.5`. See the module documentation for the grammar.
    ///
    /// `ts` is the sample time of a `z` expression and is required for one. An `s`
    /// expression is continuous whatever `ts` is; a constant is discrete when `ts` is
    /// given, continuous otherwise. Improper results (deg num > deg den) are accepted
    /// here and rejected by the conversion to state space.
    pub fn parse(text: &str, ts: Option<f64>) -> Result<TransferFunction> {
        let mut parser = Parser { tokens: tokenize(text)?, next: 0, variable: None };
        if parser.peek().0 == Token::End {
            return Err(syntax(1, "the expression is empty"));
        }
        let value = parser.expr()?;
        if parser.peek().0 != Token::End {
            return parser.unexpected("an operator (+ - * / ^) or the end of the expression");
        }
        let domain = match (parser.variable, ts) {
            (Some(('s', _)), _) => TimeDomain::Continuous,
            (Some(_), Some(ts)) | (None, Some(ts)) => TimeDomain::Discrete { ts },
            (Some(_), None) => {
                return Err(Error::input(
                    FIELD,
                    "the expression is in z (discrete) but no sample time was given",
                    "give the sample time Ts in seconds (e.g. 0.001), or write a continuous transfer function in s",
                ));
            }
            (None, None) => TimeDomain::Continuous,
        };
        let value = value.cancel_common_power();
        TransferFunction::new(value.num, value.den, domain)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> TransferFunction {
        TransferFunction::parse(text, Some(0.001)).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn coefficients(text: &str) -> (Vec<f64>, Vec<f64>) {
        let g = parse(text);
        (g.num, g.den)
    }

    fn error(text: &str) -> String {
        TransferFunction::parse(text, Some(0.001)).unwrap_err().to_string()
    }

    #[test]
    fn reads_the_examples() {
        assert_eq!(coefficients("101/(s^3+2s^2+101s)"), (vec![101.0], vec![1.0, 2.0, 101.0, 0.0]));
        let (num, den) = coefficients("100*(z-0.5)/(z^2-1.8*z+0.81)");
        assert_eq!((num, den), (vec![100.0, -50.0], vec![1.0, -1.8, 0.81]));
        assert_eq!(coefficients("(s+1)^2/(s*(s+3))"), (vec![1.0, 2.0, 1.0], vec![1.0, 3.0, 0.0]));
        assert_eq!(coefficients("1e-3 z/(z-1)"), (vec![1e-3, 0.0], vec![1.0, -1.0]));
        assert_eq!(coefficients("0.5"), (vec![0.5], vec![1.0]));
        assert_eq!(coefficients("1/(1-z^-1)"), (vec![1.0, 0.0], vec![1.0, -1.0]));
        assert_eq!(coefficients("z^-1/(1 - 0.5 z^(-1))"), (vec![1.0], vec![1.0, -0.5]));
    }

    #[test]
    fn domains_follow_the_variable() {
        assert_eq!(parse("1/(s+1)").domain, TimeDomain::Continuous);
        assert_eq!(parse("1/(z+1)").domain, TimeDomain::Discrete { ts: 0.001 });
        assert_eq!(parse("2").domain, TimeDomain::Discrete { ts: 0.001 });
        assert_eq!(TransferFunction::parse("2", None).unwrap().domain, TimeDomain::Continuous);
        let e = TransferFunction::parse("1/(z-1)", None).unwrap_err().to_string();
        assert!(e.contains("no sample time") && e.contains("Ts"), "{e}");
        assert!(TransferFunction::parse("1/(z-1)", Some(-1.0)).is_err());
    }

    #[test]
    fn precedence_and_implicit_products() {
        assert_eq!(coefficients("2(s+1)(s-1)"), (vec![2.0, 0.0, -2.0], vec![1.0]));
        assert_eq!(coefficients("1/s(s+1)"), (vec![1.0], vec![1.0, 1.0, 0.0]));
        assert_eq!(coefficients("-s^2 + 3"), (vec![-1.0, 0.0, 3.0], vec![1.0]));
        assert_eq!(coefficients("2*-s"), (vec![-2.0, 0.0], vec![1.0]));
        assert_eq!(coefficients("1 - -1"), (vec![2.0], vec![1.0]));
        assert_eq!(coefficients("s**2 / 4"), (vec![0.25, 0.0, 0.0], vec![1.0]));
        assert_eq!(coefficients("1.5E+2 s + .5"), (vec![150.0, 0.5], vec![1.0]));
        // Sums of fractions combine over the product of the denominators.
        assert_eq!(coefficients("1/(s+1) + 1/(s+2)"), (vec![2.0, 3.0], vec![1.0, 3.0, 2.0]));
        assert_eq!(coefficients("s/(s+1) - 1/(s+1)"), (vec![1.0, -1.0], vec![1.0, 1.0]));
    }

    #[test]
    fn errors_name_the_position_and_expectation() {
        let e = error("1/(s+1");
        assert!(e.starts_with("transfer function: at character 7: expected `)`"), "{e}");
        let e = error("s + z");
        assert!(e.contains("character 5") && e.contains("not both"), "{e}");
        let e = error("2x");
        assert!(e.contains("character 2") && e.contains("`x`"), "{e}");
        assert!(error("s^2.5").contains("not an integer"));
        assert!(error("s^").contains("integer exponent"));
        assert!(error("1e").contains("exponent"));
        assert!(error("").contains("empty"));
        assert!(error("1/(s-s)").contains("division by zero"));
        assert!(error("(s+1))").contains("expected an operator"));
        assert!(error("s*").contains("expected a number"));
        assert!(error("1e999").contains("too large"));
        assert!(error("((s+1)^100)^100").contains("above the limit"));
    }

    #[test]
    fn improper_expressions_parse() {
        let g = parse("s^2/(s+1)");
        assert!(!g.is_proper());
    }

    #[test]
    fn display_reads_back() {
        for text in ["101/(s^3+2s^2+101s)", "-3e-9 (z+0.25)/(z^2-1.999 z+0.999)", "0.5", "-z/(z-1)", "s^2 - 1/7"] {
            let g = parse(text);
            let again = TransferFunction::parse(&g.to_string(), g.domain.sample_time()).unwrap();
            assert_eq!(again, g, "{text} → {g}");
        }
    }
}
