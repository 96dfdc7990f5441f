//! [`ParamError`]: a parameter out of its allowed range, or two parameters
//! that contradict each other, named by its TOML key.

use thiserror::Error;

/// A bad parameter. `field` is the TOML key, dotted for nested tables and
/// with `[i]` for list items (`material.rock_rock.bond_modulus_gpa`,
/// `path[0].ice_fraction`); `message` says what is wrong, with the allowed
/// range and the value given.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("parameter `{field}`: {message}")]
pub struct ParamError {
    /// The TOML key.
    pub field: String,
    /// What is wrong, with the allowed range and the value given.
    pub message: String,
}

impl ParamError {
    /// An error for `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// The key `name` inside the table `at` (`at` empty: the top level).
pub fn key(at: &str, name: &str) -> String {
    if at.is_empty() {
        name.to_string()
    } else {
        format!("{at}.{name}")
    }
}

/// Check that no text of `texts` (key, value) is empty or blank, naming the
/// first that is below the table `at`: names, labels and column headers,
/// which a schema cannot require.
pub fn check_not_blank<'a>(
    at: &str,
    texts: impl IntoIterator<Item = (&'a str, &'a str)>,
) -> Result<(), ParamError> {
    match texts.into_iter().find(|(_, v)| v.trim().is_empty()) {
        Some((name, _)) => Err(ParamError::new(key(at, name), "must not be empty")),
        None => Ok(()),
    }
}

/// Check that `value` is finite and in `[min, max]`, naming `field`: for
/// the bounds that depend on another field (a fixed range belongs in the
/// schema, see [`crate::Validate`]).
pub fn check_range(field: &str, value: f64, min: f64, max: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("must be in [{min}, {max}], got {value}"),
        ))
    }
}
