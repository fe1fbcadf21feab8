//! The depth of stock a round wheel meets ahead of its tip, (1) of
//! proofs/force_law_on_a_rough_edge.md: the traverse term of the `round_wheel` law.

use crate::model::edge::Edge;
use crate::model::scalar::{c, re, Scalar};
use num_dual::Dual64;

/// Points per scan of the part of the leading arc where stock may or may not lie (see
/// [`leading_depth`]). A stretch narrower than the spacing, around a peak of the burrs that
/// pokes through the wheel's boundary between two points (or a gap as narrow), is found from
/// the sign change of g′ (or a jump of the profile) in its cell. Three crossings within one cell
/// are not resolved.
const SCAN: usize = 64;

/// Bisection steps refining a crossing found by the scan (to 2⁻²⁴ of the spacing, under 4 pm).
const BISECT: usize = 24;

/// The leading depth d_ℓ (m) of a wheel of radius R (m) whose tip is at (n, s) on `edge` about
/// the contour at `n_contour`: the sum, over the stretches of the leading arc 0 ≤ x ≤ X in which
/// the stock lies within the wheel, of the rise δ(x_end) − δ(x_start) of the wheel's boundary,
/// δ(x) = R − √(R² − x²). The traverse then removes b v_t d_ℓ, (1) of
/// proofs/force_law_on_a_rough_edge.md; on a flat edge d_ℓ = d, the depth at the tip.
///
/// The stock at x ahead lies within the wheel where g(x) = d₀ + burr(s + x) − δ(x) > 0, with
/// d₀ = n − (n_contour − h_c) the depth below the cut layer. X is where δ reaches d₀ plus the
/// edge's highest burr; up to where δ reaches d₀ plus its lowest, g > 0 surely. The crossings
/// of g in between are scanned and bisected, then refined by one Newton step in the scalar type,
/// x_T = x − g_T(x)/g′(x), which also gives their derivatives; at a jump of the burr profile the
/// crossing is the jump's own position s_b − s.
pub fn leading_depth<T: Scalar>(edge: &Edge, n_contour: f64, radius: f64, n: T, s: T) -> T {
    let d0 = n - c::<T>(n_contour - edge.cut_layer);
    let (lowest, highest) = (edge.min_height(), edge.max_height());
    let (d0f, sf) = (re(d0), re(s));
    let top = d0f + highest;
    if top <= 0.0 {
        return T::zero();
    }
    // The arc's distance ahead at which the wheel's boundary has dropped by δ.
    let ahead = |delta: f64| {
        let h = (radius - delta).max(0.0);
        (radius * radius - h * h).sqrt()
    };
    let drop = |x: f64| radius - (radius * radius - x * x).max(0.0).sqrt();
    let g = |x: f64| d0f + edge.burr(sf + x) - drop(x);
    let drop_t = |x: T| c::<T>(radius) - (c::<T>(radius * radius) - x * x).sqrt();
    // Up to `lo`, where δ = d₀ + the lowest burr, the stock is surely within the wheel: that
    // stretch adds δ(lo) = d₀ + lowest. Beyond `reach`, where δ = d₀ + the highest, it surely
    // is not. Only [lo, reach] is scanned.
    let (lo, mut total, mut open) = if d0f + lowest > 0.0 {
        let rise = d0 + c::<T>(lowest);
        (ahead(d0f + lowest), rise, None)
    } else {
        (0.0, T::zero(), None)
    };
    if lo > 0.0 {
        open = (g(lo) > 0.0).then_some(d0 + c::<T>(lowest));
    } else if g(0.0) > 0.0 {
        open = Some(T::zero());
    }
    let reach = ahead(top);
    if reach <= lo {
        return total;
    }
    // g′(x) = burr′(s + x) − x/√(R² − x²), the burr's slope by a dual number.
    let slope = |x: f64| {
        let burr: Dual64 = edge.burr(Dual64::new(sf + x, 1.0));
        burr.eps - x / (radius * radius - x * x).sqrt()
    };
    // The crossing in [a, b] (g(a), g(b) of opposite signs) as a T.
    let crossing = |mut a: f64, mut b: f64| -> T {
        let rising = g(a) <= 0.0;
        for _ in 0..BISECT {
            let m = 0.5 * (a + b);
            if (g(m) > 0.0) == rising {
                b = m;
            } else {
                a = m;
            }
        }
        if let Some(sb) = edge.jump_in(sf + a, sf + b) {
            return c::<T>(sb) - s;
        }
        let x = 0.5 * (a + b);
        let gx = slope(x);
        if gx == 0.0 || !gx.is_finite() {
            return c(x);
        }
        let g_t = d0 + edge.burr(s + c::<T>(x)) - drop_t(c(x));
        c::<T>(x) - g_t / c::<T>(gx)
    };
    // A cell [a, b] whose ends are on the same side may hold a narrow stretch of the other
    // side around an extremum of g: where g′ changes sign (rising to falling for a peak out of
    // the stock, falling to rising for a dip inside it), or just past a jump of the burr.
    let extremum = |a: f64, b: f64, inside: bool| -> Option<f64> {
        if let Some(sb) = edge.jump_in(sf + a, sf + b) {
            for x in [sb - sf - 1e-12 * radius, sb - sf + 1e-12 * radius] {
                if x > a && x < b && (g(x) > 0.0) != inside {
                    return Some(x);
                }
            }
            return None;
        }
        let up = |x: f64| (slope(x) > 0.0) != inside;
        if !(up(a) && !up(b)) {
            return None;
        }
        let (mut lo_, mut hi_) = (a, b);
        for _ in 0..BISECT {
            let m = 0.5 * (lo_ + hi_);
            if up(m) {
                lo_ = m;
            } else {
                hi_ = m;
            }
        }
        let x = 0.5 * (lo_ + hi_);
        ((g(x) > 0.0) != inside).then_some(x)
    };
    let mut prev = (lo, g(lo));
    for i in 1..=SCAN {
        let x = lo + (reach - lo) * i as f64 / SCAN as f64;
        let gi = g(x);
        if (gi > 0.0) != (prev.1 > 0.0) {
            let at = drop_t(crossing(prev.0, x));
            match open.take() {
                Some(from) => total += at - from,
                None => open = Some(at),
            }
        } else {
            // A narrow stretch in stock (+) or a narrow gap in it (−) within the cell.
            let inside = gi > 0.0;
            if let Some(m) = extremum(prev.0, x, inside) {
                let width = drop_t(crossing(m, x)) - drop_t(crossing(prev.0, m));
                total += if inside { -width } else { width };
            }
        }
        prev = (x, gi);
    }
    if let Some(from) = open {
        total += drop_t(c(reach)) - from;
    }
    total
}
