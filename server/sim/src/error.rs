//! Errors of the simulator's input paths. Every rejection names the field,
//! the value given and the allowed range, so the CLI and the API can show it.

use serde::Serialize;
use thiserror::Error;

/// A configuration value outside its allowed range (or of the wrong shape).
#[derive(Debug, Clone, PartialEq, Error, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[error("{field}: {value} is not allowed (allowed: {allowed})")]
pub struct FieldError {
    /// Dotted path of the field, e.g. `maneuver.segments[0].omega_max_rad_s`.
    pub field: String,
    /// The offending value as text.
    pub value: String,
    /// The allowed range or set, as text.
    pub allowed: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        FieldError {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// Prefixes the field path with `parent.`.
    pub fn within(mut self, parent: &str) -> Self {
        self.field = if self.field.is_empty() {
            parent.to_string()
        } else if self.field.starts_with('[') {
            format!("{parent}{}", self.field)
        } else {
            format!("{parent}.{}", self.field)
        };
        self
    }
}

/// Result alias for validated input.
pub type FieldResult<T> = Result<T, FieldError>;

/// Checks `lo <= value <= hi` (and finiteness).
pub fn check_range(field: &str, value: f64, lo: f64, hi: f64, unit: &str) -> FieldResult<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(FieldError::new(
            field,
            value,
            format!("{lo} to {hi} {unit}").trim_end().to_string(),
        ))
    }
}

/// Checks `lo < value <= hi` (strictly positive lower bound).
pub fn check_positive(field: &str, value: f64, hi: f64, unit: &str) -> FieldResult<f64> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(value)
    } else {
        Err(FieldError::new(
            field,
            value,
            format!("greater than 0 and at most {hi} {unit}")
                .trim_end()
                .to_string(),
        ))
    }
}
