//! Measurement noise and quantisation of the digital loop's readings.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::Implementation;

/// Draws the noise of each sample, in a fixed order (q1, q2, q̇1, q̇2, F_n, F_t), from one
/// ChaCha8 stream seeded by the implementation's seed: the same seed gives the same numbers on
/// every machine and thread count.
#[derive(Debug, Clone)]
pub struct NoiseSource {
    rng: ChaCha8Rng,
    std: [f64; 6],
    active: bool,
}

impl NoiseSource {
    /// The noise of `imp`.
    pub fn new(imp: &Implementation) -> Self {
        let n = &imp.noise;
        NoiseSource {
            rng: ChaCha8Rng::seed_from_u64(n.seed),
            std: [
                n.q_std,
                n.q_std,
                n.qd_std,
                n.qd_std,
                n.force_std,
                n.force_std,
            ],
            active: n.is_some(),
        }
    }

    /// One sample's noise [n_q1, n_q2, n_q̇1, n_q̇2, n_Fn, n_Ft] (rad, rad/s, N): σ·N(0, 1) each.
    pub fn draw(&mut self) -> [f64; 6] {
        if !self.active {
            return [0.0; 6];
        }
        let mut out = [0.0; 6];
        for (o, s) in out.iter_mut().zip(self.std) {
            let z: f64 = StandardNormal.sample(&mut self.rng);
            *o = s * z;
        }
        out
    }
}

/// An angle read by an encoder of step Δ (rad): Δ·round(q/Δ), the nearest count.
pub fn quantise(q: f64, step: Option<f64>) -> f64 {
    match step {
        Some(d) => d * (q / d).round(),
        None => q,
    }
}
