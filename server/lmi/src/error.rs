//! The crate's error type. Input paths return errors naming the bad field;
//! an LMI that is merely infeasible is not an error but a result.

/// Everything that can go wrong in this crate.
#[derive(Debug, thiserror::Error)]
pub enum LmiError {
    /// An input value is outside its allowed range.
    #[error("bad value for `{field}`: {reason}")]
    BadInput {
        /// The field, as spelled in the input struct or grid file.
        field: &'static str,
        /// What was wrong and what is allowed.
        reason: String,
    },
    /// A grid file could not be parsed.
    #[error("grid file: {0}")]
    GridParse(String),
    /// Reading or writing sweep output failed.
    #[error("i/o on {path}: {source}")]
    Io {
        /// The file concerned.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Existing sweep output does not belong to this grid.
    #[error("existing output {path} does not match this sweep: {reason}")]
    ResumeMismatch {
        /// The file concerned.
        path: String,
        /// Why it does not match.
        reason: String,
    },
}

/// Result alias of this crate.
pub type LmiResult<T> = Result<T, LmiError>;
