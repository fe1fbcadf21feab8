//! Errors of the model layer: each names the field (or file and line), the value and the rule.

use std::fmt::Display;

pub mod located;

/// A value that breaks a rule: the field it is in (a dotted path in a file, a flag on the
/// command line), the value as given, and the rule. The one such error of every layer:
/// [`ModelError::Invalid`], `scenario::ScenarioError::Invalid` (with the file), and the CLI's
/// bad arguments wrap it.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
#[error("invalid {field} = {}: {rule}", crate::number::tidy(value))]
pub struct Invalid {
    pub field: String,
    pub value: String,
    pub rule: String,
}

impl Invalid {
    /// The field's name, its value and the rule it breaks.
    pub fn new(field: impl Into<String>, value: impl Display, rule: impl Into<String>) -> Self {
        Invalid {
            field: field.into(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// The same error with its field named within `part` (`part.field`; `part` empty: as is).
    pub fn within(self, part: &str) -> Self {
        if part.is_empty() {
            return self;
        }
        Invalid {
            field: format!("{part}.{}", self.field),
            ..self
        }
    }
}

/// An error building a model from parameters or data.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ModelError {
    /// A file that does not parse.
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    /// A value that breaks a rule.
    #[error(transparent)]
    Invalid(Invalid),
    /// A data file with a bad row.
    #[error("{origin}, line {line}: {message}")]
    BadRow {
        origin: String,
        line: usize,
        message: String,
    },
    /// A file that cannot be read.
    #[error("cannot read {path}: {message}")]
    Io { path: String, message: String },
}

impl ModelError {
    /// An [`ModelError::Invalid`] with the field's name, its value and the rule it breaks.
    pub fn invalid(field: impl Into<String>, value: impl Display, rule: impl Into<String>) -> Self {
        ModelError::Invalid(Invalid::new(field, value, rule))
    }

    /// The same error with an [`ModelError::Invalid`] field named within `part` (`part.field`),
    /// for a value that belongs to one part of a larger whole.
    pub fn within(self, part: &str) -> Self {
        match self {
            ModelError::Invalid(e) => ModelError::Invalid(e.within(part)),
            other => other,
        }
    }
}

/// `value` if it is finite and > 0, else an error naming `field`.
pub fn require_positive(field: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::invalid(field, value, "must be finite and > 0"))
    }
}

/// `value` if it is finite and ≥ 0, else an error naming `field`.
pub fn require_non_negative(field: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::invalid(field, value, "must be finite and ≥ 0"))
    }
}

/// `value` if it is finite, else an error naming `field`.
pub fn require_finite(field: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::invalid(field, value, "must be finite"))
    }
}
