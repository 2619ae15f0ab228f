//! Errors of the renderer: one typed enum, a result alias.

use thiserror::Error;

/// Result alias of this crate.
pub type RenderResult<T> = Result<T, RenderError>;

/// What can go wrong while setting up the GPU or rendering a run.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No wgpu adapter exists for the requested backends. `hint` names the
    /// Debian packages that provide a software driver; show it to the user
    /// (the server answers 503 with it).
    #[error("no GPU adapter for backend(s) {backends}: {hint}")]
    NoAdapter { backends: String, hint: String },

    /// The adapter exists but refused to create a device.
    #[error("could not create a GPU device on {adapter}: {message}")]
    Device { adapter: String, message: String },

    /// A request field is out of range; `field` is its name as in the JSON
    /// request, `allowed` the accepted range.
    #[error("{field} = {value} is out of range (allowed: {allowed})")]
    BadField {
        field: &'static str,
        value: String,
        allowed: String,
    },

    /// The run cannot be drawn (no samples, mismatched columns, non-finite positions).
    #[error("cannot render this run: {0}")]
    BadRun(String),

    /// The GPU reported an error (validation, out of memory, lost device).
    #[error("GPU error: {0}")]
    Gpu(String),

    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
}

impl RenderError {
    pub(crate) fn bad_field(
        field: &'static str,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        RenderError::BadField {
            field,
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}
