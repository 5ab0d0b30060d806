//! # dynctl-test-rng
//!
//! The seeded pseudo-random generator every dynctl test draws its random states from, in a
//! crate of its own with no dependencies so that any crate of the workspace (the runtime
//! included) can take it as a dev-dependency without a cycle. Its bits are the runtime's
//! SplitMix64 (`dynctl-runtime/src/seeded.rs`, included here by `#[path]`): one generator. Helpers that need dynctl's types
//! (a random configuration of a model) live in the crates that have them (`dynctl-tests`).
//!
//! ```
//! use dynctl_test_rng::Rng;
//! let mut rng = Rng::new(7);
//! let x = rng.vec(4, -1.0, 1.0);
//! assert!(x.iter().all(|v| (-1.0..1.0).contains(v)));
//! assert_eq!(Rng::new(7).vec(4, -1.0, 1.0), x);
//! ```
#![warn(missing_docs)]

#[path = "../../dynctl-runtime/src/seeded.rs"]
mod seeded;

/// A small, fast, seeded pseudo-random generator (SplitMix64): the same seed gives the same
/// sequence on every platform, so a failing random state can be reproduced from its seed.
/// Not for cryptography.
#[derive(Clone, Debug)]
pub struct Rng {
    state: seeded::SplitMix,
    /// The second normal deviate of the last Box–Muller pair, if not used yet.
    spare: Option<f64>,
}

impl Rng {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Rng {
            state: seeded::SplitMix(seed ^ 0x853C_49E6_748F_EA9B),
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state.next_u64()
    }

    /// Uniform in `[0, 1)`, 53 random bits.
    pub fn unit(&mut self) -> f64 {
        self.state.unit()
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.state.uniform(lo, hi)
    }

    /// `n` numbers uniform in `[lo, hi)`.
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    /// Uniform in `0..n` (`n > 0`; the modulo bias, below `n / 2⁶⁴`, is negligible here).
    pub fn below(&mut self, n: usize) -> usize {
        assert!(n > 0, "Rng::below(0): the range is empty");
        (self.next_u64() % n as u64) as usize
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1 = 1.0 - self.unit();
        let u2 = self.unit();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// `n` standard normal numbers.
    pub fn normal_vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.normal()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_has_unit_variance_and_is_reproducible() {
        let mut rng = Rng::new(42);
        let x = rng.normal_vec(20_000);
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "variance {var}");
        assert_eq!(Rng::new(42).normal_vec(5), x[..5]);
        assert_ne!(Rng::new(43).normal_vec(5), x[..5]);
    }

    #[test]
    fn uniform_stays_in_range_and_fills_it() {
        let mut rng = Rng::new(1);
        let x = rng.vec(10_000, -2.0, 3.0);
        assert!(x.iter().all(|u| (-2.0..3.0).contains(u)));
        let (lo, hi) = x
            .iter()
            .fold((3.0, -2.0), |(l, h), &u| (u.min(l), u.max(h)));
        assert!(lo < -1.99 && hi > 2.99, "[{lo}, {hi}]");
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        assert!((mean - 0.5).abs() < 0.05, "mean {mean}");
    }

    /// The sequence is SplitMix64's: the first outputs of seed 0 (Vigna's reference values)
    /// after the seed's fixed mask.
    #[test]
    fn bits_are_splitmix64() {
        let mut rng = Rng::new(0x853C_49E6_748F_EA9B);
        let first = [rng.next_u64(), rng.next_u64()];
        assert_eq!(first, [0xE220_A839_7B1D_CDAF, 0x6E78_9E6A_A1B9_65F4]);
    }

    #[test]
    fn below_hits_every_value() {
        let mut rng = Rng::new(3);
        let mut seen = [0usize; 5];
        for _ in 0..1000 {
            seen[rng.below(5)] += 1;
        }
        assert!(seen.iter().all(|&c| c > 150), "{seen:?}");
    }
}
