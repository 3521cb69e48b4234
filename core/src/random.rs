//! Seeded pseudo-random numbers for reproducible data: the rig's synthetic test data and
//! the random test problems. Not for anything that needs unpredictability.

use crate::linalg::Matrix;

/// SplitMix64 (Steele, Lea & Flood 2014): a small, well-mixed 64-bit generator whose
/// whole state is one `u64`, so a seed reproduces its sequence on every target.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The generator whose state is `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// An integer in `lo..=hi` (`lo ≤ hi`), by reduction modulo the range: the bias is
    /// below range/2⁶⁴, nothing for test data.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }

    /// An index in `0..n`; 0 when `n` is 0.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    /// A copy of one of `items` (not empty), each equally likely.
    pub fn pick<T: Clone>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())].clone()
    }

    /// An r×c matrix of entries uniform in [−1, 1), drawn in `Matrix::from_fn`'s order.
    pub fn matrix(&mut self, r: usize, c: usize) -> Matrix {
        Matrix::from_fn(r, c, |_, _| self.uniform(-1.0, 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_sequence() {
        // The first outputs from state 1234567 of splitmix64.c (Vigna), as an independent
        // Python transcription of it prints them.
        let mut rng = SplitMix64::new(1234567);
        assert_eq!(rng.next_u64(), 6457827717110365317);
        assert_eq!(rng.next_u64(), 3203168211198807973);
        let u = SplitMix64::new(7).unit();
        assert!((0.0..1.0).contains(&u));
    }

    #[test]
    fn draws_stay_in_their_ranges_and_cover_them() {
        let mut rng = SplitMix64::new(3);
        let ints: Vec<usize> = (0..400).map(|_| rng.int(2, 5)).collect();
        assert!(ints.iter().all(|i| (2..=5).contains(i)));
        assert!((2..=5).all(|v| ints.contains(&v)), "every value of 2..=5 is drawn");
        let below: Vec<usize> = (0..400).map(|_| rng.below(3)).collect();
        assert!((0..3).all(|v| below.contains(&v)) && below.iter().all(|&i| i < 3));
        assert_eq!(rng.below(0), 0);
        let xs: Vec<f64> = (0..400).map(|_| rng.uniform(-2.0, 3.0)).collect();
        assert!(xs.iter().all(|x| (-2.0..3.0).contains(x)));
        assert!(xs.iter().any(|&x| x < -1.5) && xs.iter().any(|&x| x > 2.5));
        let heads = (0..1000).filter(|_| rng.chance(0.25)).count();
        assert!((200..300).contains(&heads), "{heads} of 1000 at p = 0.25");
        assert!(!rng.chance(0.0) && rng.chance(1.0));
        let items = ["a", "b", "c"];
        let picked: Vec<&str> = (0..100).map(|_| rng.pick(&items)).collect();
        assert!(items.iter().all(|i| picked.contains(i)));
        let m = rng.matrix(3, 4);
        assert_eq!((m.nrows(), m.ncols()), (3, 4));
        assert!((0..3).all(|i| (0..4).all(|j| (-1.0..1.0).contains(&m[(i, j)]))));
        assert!(m[(0, 0)] != m[(2, 3)]);
    }
}
