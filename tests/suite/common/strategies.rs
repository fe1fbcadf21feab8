//! Proptest strategies shared by every property test (the nalgebra way: one module).

use nalgebra::Vector2;
use proptest::prelude::*;

use deburr::model::contour::Ellipse;

/// q in the reachable workspace away from singularities: q1 ∈ [−π, π], q2 ∈ [0.15, π − 0.15]
/// rad (elbow branch q2 > 0, |sin q2| ≥ 0.149 so det J_c = l1 l2 sin q2 stays away from 0).
pub fn joint_angles() -> impl Strategy<Value = Vector2<f64>> {
    (
        -std::f64::consts::PI..std::f64::consts::PI,
        0.15..(std::f64::consts::PI - 0.15),
    )
        .prop_map(|(a, b)| Vector2::new(a, b))
}

/// q̇ or q̈ components in [−3, 3] rad/s (rad/s²).
pub fn joint_rates() -> impl Strategy<Value = Vector2<f64>> {
    (-3.0..3.0, -3.0..3.0).prop_map(|(a, b)| Vector2::new(a, b))
}

/// A point within 5 mm of the upper arc of simulation 10's ellipse, for x from about 0.08 to
/// 0.22 m (the thesis' arc is 0.1 … 0.2 m).
pub fn near_arc_point() -> impl Strategy<Value = Vector2<f64>> {
    let e = Ellipse::THESIS;
    let lo = e.theta_at_x(0.22).unwrap();
    let hi = e.theta_at_x(0.08).unwrap();
    (lo..hi, -0.005..0.005).prop_map(move |(th, n)| e.point(th) + e.normal(th) * n)
}

/// A reference-frame velocity with components in [−0.05, 0.05] m/s.
pub fn planar_velocity() -> impl Strategy<Value = Vector2<f64>> {
    (-0.05..0.05, -0.05..0.05).prop_map(|(a, b)| Vector2::new(a, b))
}

/// A grinding nominal (ẋ_td, ẋ_nd, d0): 1…50 mm/s, 0…5 mm/s, 10 µm…2 mm.
pub fn nominal() -> impl Strategy<Value = (f64, f64, f64)> {
    (1e-3..5e-2, 0.0..5e-3, 1e-5..2e-3)
}

/// Perturbation fractions of the nominal, each within ±10 % (the thesis' assumption).
pub fn ten_percent() -> impl Strategy<Value = (f64, f64, f64)> {
    (-0.1..=0.1, -0.1..=0.1, -0.1..=0.1)
}

/// One edit of a scenario file's text, for the fuzz target (tests/fuzz_scenarios.rs).
#[derive(Debug, Clone)]
pub enum TextEdit {
    /// The k-th number (mod the count) replaced by a value from [`ODD_NUMBERS`].
    Number(usize, usize),
    /// Line k (mod the count) deleted.
    DeleteLine(usize),
    /// Line k duplicated.
    DuplicateLine(usize),
    /// Lines a and b swapped.
    SwapLines(usize, usize),
    /// A line from [`ODD_LINES`] inserted before line k.
    InsertLine(usize, usize),
    /// The text cut at byte k (mod its length, on a character boundary).
    Truncate(usize),
    /// The byte at k replaced by b (the text kept where that breaks UTF-8).
    Byte(usize, u8),
}

/// Numbers at the edges of what a field takes.
pub const ODD_NUMBERS: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1",
    "2",
    "1.5",
    "1e308",
    "-1e308",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "1e12",
    "1e-12",
    "18446744073709551615",
    "-9223372036854775808",
    "1e6",
    "0.999999",
    "\"x\"",
    "[]",
    "[1.0]",
    "[1.0, 2.0, 3.0]",
    "true",
    "{}",
];

/// Lines that do not belong, or belong elsewhere.
pub const ODD_LINES: &[&str] = &[
    "[[edge.burrs]]",
    "kind = \"rectangle\"",
    "kind = \"scallops\"",
    "kind = \"profile\"",
    "start = 0.15",
    "x = 1",
    "[implementation]",
    "sample_period = 1e-3",
    "delay_samples = 1",
    "[controller.schedule]",
    "[grinding.wear]",
    "[[grinding.sections]]",
    "law = \"round_wheel\"",
    "method = \"bdf\"",
    "= 3",
    "[",
    "\"",
];

/// Up to `n` edits.
pub fn text_edits(n: usize) -> impl Strategy<Value = Vec<TextEdit>> {
    let edit = prop_oneof![
        4 => (any::<usize>(), 0..ODD_NUMBERS.len()).prop_map(|(k, v)| TextEdit::Number(k, v)),
        1 => any::<usize>().prop_map(TextEdit::DeleteLine),
        1 => any::<usize>().prop_map(TextEdit::DuplicateLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| TextEdit::SwapLines(a, b)),
        2 => (any::<usize>(), 0..ODD_LINES.len()).prop_map(|(k, l)| TextEdit::InsertLine(k, l)),
        1 => any::<usize>().prop_map(TextEdit::Truncate),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(k, b)| TextEdit::Byte(k, b)),
    ];
    proptest::collection::vec(edit, 1..=n)
}

/// `text` with `edits` applied in order.
pub fn apply_edits(text: &str, edits: &[TextEdit]) -> String {
    let mut s = text.to_string();
    for e in edits {
        let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
        let n = lines.len().max(1);
        match *e {
            TextEdit::Number(k, v) => {
                // Spans of numbers: after `= ` or inside `[…]`, up to a delimiter.
                let bytes = s.as_bytes();
                let mut spans = Vec::new();
                let mut i = 0;
                while i < bytes.len() {
                    let c = bytes[i];
                    let starts = (c.is_ascii_digit() || c == b'-')
                        && i > 0
                        && matches!(bytes[i - 1], b' ' | b'[' | b',' | b'=');
                    if starts {
                        let j = (i..bytes.len())
                            .find(|&j| matches!(bytes[j], b' ' | b',' | b']' | b'\n' | b'#'))
                            .unwrap_or(bytes.len());
                        spans.push((i, j));
                        i = j;
                    } else {
                        i += 1;
                    }
                }
                if let Some(&(a, b)) = spans.get(k % spans.len().max(1)) {
                    s = format!("{}{}{}", &s[..a], ODD_NUMBERS[v], &s[b..]);
                }
                continue;
            }
            TextEdit::DeleteLine(k) => {
                if !lines.is_empty() {
                    lines.remove(k % n);
                }
            }
            TextEdit::DuplicateLine(k) => {
                if !lines.is_empty() {
                    let l = lines[k % n].clone();
                    lines.insert(k % n, l);
                }
            }
            TextEdit::SwapLines(a, b) => {
                if !lines.is_empty() {
                    lines.swap(a % n, b % n);
                }
            }
            TextEdit::InsertLine(k, l) => lines.insert(k % (lines.len() + 1), ODD_LINES[l].into()),
            TextEdit::Truncate(k) => {
                let mut k = k % (s.len() + 1);
                while !s.is_char_boundary(k) {
                    k -= 1;
                }
                s.truncate(k);
                continue;
            }
            TextEdit::Byte(k, b) => {
                let mut v = s.clone().into_bytes();
                if !v.is_empty() {
                    let k = k % v.len();
                    v[k] = b;
                }
                if let Ok(t) = String::from_utf8(v) {
                    s = t;
                }
                continue;
            }
        }
        s = lines.join("\n") + "\n";
    }
    s
}
