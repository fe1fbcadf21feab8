//! The noise RMS measured in simulation, to hold the predicted one ([`super::noise_gain`]) to:
//! the RMS of the difference between a noisy and a noise-free sampled run of the same scenario.

use serde::Serialize;

use crate::sim::{simulate, ClosedLoop, Implementation, Noise, SimError, SolverOptions, STATES};

/// RMS of e_n (m) and F_n (N) of (noisy − noise-free) over t ≥ `from` (s), and the seed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimulatedNoise {
    pub e_n_rms_m: f64,
    pub f_n_rms_n: f64,
    pub from_s: f64,
    pub seed: u64,
}

/// Runs the loop `cl` with the implementation `imp` twice, with its noise and without (seed and
/// everything else equal), and measures the RMS of the difference from `from` s to the end.
/// Encoder quantisation is left out of both runs (it is not white noise; the prediction treats
/// noise only).
pub fn simulated_noise(
    cl: &ClosedLoop,
    imp: &Implementation,
    opts: &SolverOptions,
    x0: [f64; STATES],
    from: f64,
) -> Result<SimulatedNoise, SimError> {
    let mut noisy = imp.clone();
    noisy.encoder_counts = None;
    let mut quiet = noisy.clone();
    quiet.noise = Noise::NONE;
    let run = |i: Implementation| {
        let mut c = cl.clone();
        c.implementation = Some(i);
        simulate(&c, opts, x0, &mut |_| {}).map(|(t, _)| t)
    };
    let a = run(noisy)?;
    let b = run(quiet)?;
    let (mut se, mut sf, mut n) = (0.0, 0.0, 0usize);
    for (x, y) in a
        .samples
        .iter()
        .zip(&b.samples)
        .filter(|(s, _)| s.t >= from)
    {
        se += (x.e_n - y.e_n).powi(2);
        sf += (x.f_n - y.f_n).powi(2);
        n += 1;
    }
    let n = n.max(1) as f64;
    Ok(SimulatedNoise {
        e_n_rms_m: (se / n).sqrt(),
        f_n_rms_n: (sf / n).sqrt(),
        from_s: from,
        seed: imp.noise.seed,
    })
}
