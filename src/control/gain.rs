//! The gains of the outer loops, named: what a critical-gain search scales and a report prints.
//!
//! Every gain is a diagonal entry of one of a controller's gain matrices, on the normal (n) or
//! the tangential (t) axis of the controller's task coordinates (docs/conventions.md). Each
//! controller declares its matrices ([`super::Law::GAINS`]) with their units, in its own file.

/// One gain matrix of a controller: its name in reports and claim keys, and its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct GainKind {
    name: &'static str,
    unit: &'static str,
}

impl GainKind {
    /// A gain matrix named `name` (lower case, no axis suffix) in `unit`.
    pub const fn new(name: &'static str, unit: &'static str) -> Self {
        GainKind { name, unit }
    }

    /// The matrix's name in reports and claim keys.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The gain's unit.
    pub fn unit(&self) -> &'static str {
        self.unit
    }
}

/// One diagonal entry: a gain matrix and an axis (0 normal, 1 tangential).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Gain {
    pub kind: GainKind,
    pub axis: usize,
}

impl Gain {
    /// `kp_n`, `damping_t`: the matrix and the axis.
    pub fn name(&self) -> String {
        format!(
            "{}_{}",
            self.kind.name(),
            if self.axis == 0 { "n" } else { "t" }
        )
    }
}
