//! Errors of the model layer: each names the field (or file and line), the value and the rule.

use std::fmt::Display;

pub mod located;

/// An error building a model from parameters or data.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ModelError {
    /// A file that does not parse.
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    /// A value that breaks a rule.
    #[error("invalid {field} = {}: {rule}", crate::number::tidy(value))]
    Invalid {
        field: String,
        value: String,
        rule: String,
    },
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
        ModelError::Invalid {
            field: field.into(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// The same error with an [`ModelError::Invalid`] field named within `part` (`part.field`),
    /// for a value that belongs to one part of a larger whole.
    pub fn within(self, part: &str) -> Self {
        match self {
            ModelError::Invalid { field, value, rule } => ModelError::Invalid {
                field: format!("{part}.{field}"),
                value,
                rule,
            },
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
