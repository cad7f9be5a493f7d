//! Study files (TOML): what to size and against which requirements.

/// A validated study.
#[derive(Debug, Clone)]
pub struct Study {}
