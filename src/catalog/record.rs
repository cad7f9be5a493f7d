//! One raw row of the catalog CSV.

/// One raw catalog row, exactly as in the CSV (units in the column names).
#[derive(Debug, Clone, serde::Deserialize)]
pub struct MotorRecord {
    /// Unique id.
    pub id: String,
}
