//! An edge measured on a part: burr height against position along the edge, read from CSV.

use std::path::Path;

use crate::error::ModelError;
use crate::model::scalar::{c, re, Scalar};

/// A measured burr profile, linearly interpolated between its points; zero outside them.
///
/// The CSV has two columns, position along the edge s (m) and burr height (m), an optional
/// header row, and at least two rows with strictly increasing s and finite values.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    s: Vec<f64>,
    h: Vec<f64>,
}

impl MeasuredProfile {
    /// Reads a profile from a CSV file.
    pub fn from_csv_file(path: &Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Parses a profile; `origin` names the source in errors.
    pub fn from_csv_str(text: &str, origin: &str) -> Result<Self, ModelError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .flexible(true)
            .from_reader(text.as_bytes());
        let (mut s, mut h) = (Vec::new(), Vec::new());
        for (i, rec) in reader.records().enumerate() {
            let bad = |line: usize, message: String| ModelError::BadRow {
                origin: origin.to_string(),
                line,
                message,
            };
            let rec = rec.map_err(|e| {
                let line = e.position().map(|p| p.line() as usize).unwrap_or(i + 1);
                bad(line, e.to_string())
            })?;
            let line = rec.position().map(|p| p.line() as usize).unwrap_or(i + 1);
            if rec.len() != 2 {
                return Err(bad(
                    line,
                    format!("expected 2 columns (s, height), found {}", rec.len()),
                ));
            }
            let parsed: Result<Vec<f64>, _> = rec.iter().map(str::parse::<f64>).collect();
            let vals = match parsed {
                Ok(v) => v,
                Err(_) if s.is_empty() && i == 0 => continue, // a header row
                Err(_) => {
                    return Err(bad(
                        line,
                        format!("not two numbers: {:?}", rec.iter().collect::<Vec<_>>()),
                    ))
                }
            };
            if !vals.iter().all(|v| v.is_finite()) {
                return Err(bad(
                    line,
                    format!("values must be finite, found {:?}", vals),
                ));
            }
            if let Some(&last) = s.last() {
                if vals[0] <= last {
                    return Err(bad(
                        line,
                        format!(
                            "s = {} must be greater than the previous s = {}",
                            vals[0], last
                        ),
                    ));
                }
            }
            s.push(vals[0]);
            h.push(vals[1]);
        }
        if s.len() < 2 {
            return Err(ModelError::invalid(
                format!("{origin}: rows"),
                s.len(),
                "a profile needs at least 2 rows of (s, height)",
            ));
        }
        Ok(MeasuredProfile { s, h })
    }

    /// The profile's points (s, height), m.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.s.iter().copied().zip(self.h.iter().copied())
    }

    /// The highest measured height, m (0 if all are below 0).
    pub fn max_height(&self) -> f64 {
        self.h.iter().copied().fold(0.0, f64::max)
    }

    /// The lowest measured height, m.
    pub fn min_height(&self) -> f64 {
        self.h.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Burr height at s by linear interpolation, m; 0 outside the measured range.
    pub fn height<T: Scalar>(&self, s: T) -> T {
        let x = re(s);
        let (first, last) = (self.s[0], self.s[self.s.len() - 1]);
        if !(first..=last).contains(&x) {
            return T::zero();
        }
        let i = match self.s.partition_point(|&v| v <= x) {
            0 => 0,
            n if n >= self.s.len() => self.s.len() - 2,
            n => n - 1,
        };
        let (s0, s1, h0, h1) = (self.s[i], self.s[i + 1], self.h[i], self.h[i + 1]);
        c::<T>(h0) + (s - c(s0)) * c((h1 - h0) / (s1 - s0))
    }
}
