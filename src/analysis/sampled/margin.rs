//! The sampled assessment's answer to the verdict: the largest sample period that keeps the loop
//! stable (docs/stability.md, "Verdict"; proofs/sampled_data.md).

use super::{Limit, SampledAnalysis};
use crate::analysis::stability::{Class, SamplingMargin, StabilityVerdict};
use crate::sim::{Implementation, Noise};

/// The implementation a scenario without one is assessed at, for the verdict's sampling margin
/// and the claims' sampled facts: 1 kHz, a one-sample computation delay, an ideal sensor, no
/// noise, an exact model, a rigid wrist.
pub fn reference_implementation() -> Implementation {
    Implementation {
        sample_period: 1e-3,
        delay_samples: 1,
        sensor: None,
        noise: Noise::NONE,
        encoder_counts: None,
        model: None,
        wrist: None,
        inertia_estimation: None,
        gain_change: None,
    }
}

/// The largest sample period T with every shorter one stable, at the implementation's delay, over
/// the modes `verdict` finds stable (or slow) in continuous time: the smallest of their limits
/// and the mode that sets it. None if no mode is stable. A mode unstable at every period scanned
/// gives T = 0.
pub fn sampling_margin(a: &SampledAnalysis, verdict: &StabilityVerdict) -> Option<SamplingMargin> {
    let delay = a.implementation.delay_samples;
    let stable = |name: &str| {
        verdict
            .modes
            .iter()
            .any(|m| m.mode == name && m.class <= Class::Slow)
    };
    let limit = |m: &super::SampledModeReport| {
        if delay == 0 {
            m.largest_period_s
        } else {
            m.largest_period_delayed_s
        }
    };
    let (mode, period, l) = a
        .modes
        .iter()
        .filter(|m| stable(&m.name))
        .map(|m| {
            let l = limit(m);
            let period = if let Limit::Never(_) = l {
                0.0
            } else {
                l.value()
            };
            (m.name.clone(), period, l)
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))?;
    let imp = &a.implementation;
    Some(SamplingMargin {
        period_s: period,
        beyond_scan: matches!(l, Limit::BeyondRange(_)),
        delay_samples: delay,
        mode,
        implementation: format!(
            "sensor {}, wrist {}{}",
            imp.sensor,
            imp.wrist,
            if imp.model_error { ", model error" } else { "" }
        ),
    })
}
