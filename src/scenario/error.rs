//! Errors in a scenario file: each names the file, the field, the value and the rule.

use crate::error::{Invalid, ModelError};

/// A scenario that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Not valid TOML, an unknown key, a missing field, a wrong type.
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    /// A value that breaks a rule.
    #[error("{origin}: {invalid}")]
    Invalid { origin: String, invalid: Invalid },
    /// A file that cannot be read, or a name that is no built-in scenario.
    #[error("{message}")]
    NotFound { message: String },
    /// An error of a file the scenario refers to.
    #[error("{origin}: {source}")]
    Model {
        origin: String,
        #[source]
        source: ModelError,
    },
}

impl ScenarioError {
    /// An [`ScenarioError::Invalid`] in file `origin`.
    pub fn invalid(
        origin: impl Into<String>,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        ScenarioError::Invalid {
            origin: origin.into(),
            invalid: Invalid::new(field, value, rule),
        }
    }

    /// A model error re-labelled with the scenario's section, e.g. `edge.burrs[0].frequency`.
    pub fn in_section(origin: &str, section: &str, e: ModelError) -> Self {
        match e {
            ModelError::Invalid(e) => ScenarioError::Invalid {
                origin: origin.to_string(),
                invalid: e.within(section),
            },
            other => ScenarioError::Model {
                origin: origin.to_string(),
                source: other,
            },
        }
    }
}
