//! Sensitivity of the gradeability to the two numbers the paper does not give reliably:
//! the rolling-resistance coefficient and the gearbox efficiency.

use super::gradeability::gradeability_envelope_rad;
use super::{Gearbox, Vehicle};
use crate::PhysicsError;
use crate::envelope::Envelope;
use crate::units::rad_to_grade_pct;
use crate::valid;

/// One cell of the c_rr × η_gbx table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensitivityCell {
    /// Rolling-resistance coefficient used.
    pub c_rr: f64,
    /// Gearbox efficiency used.
    pub efficiency: f64,
    /// Gradeability with the continuous envelope, percent.
    pub cont_grade_pct: f64,
    /// Gradeability with the peak envelope, percent.
    pub peak_grade_pct: f64,
}

/// Eq. (3) over a grid: continuous and peak gradeability (percent) at `speed_m_s` for every
/// `c_rr` in `c_rr_values` and every η in `efficiencies`, gear ratio `ratio`.
///
/// *Model.* [`gradeability_envelope_rad`] with `vehicle.c_rr` and the gearbox efficiency
/// replaced by the cell's values; all else from `vehicle`.
///
/// *Units.* m/s in; percent out. Cells in row-major order: `c_rr` outer, η inner.
pub fn sensitivity(
    vehicle: &Vehicle,
    ratio: f64,
    cont: &Envelope,
    peak: &Envelope,
    speed_m_s: f64,
    c_rr_values: &[f64],
    efficiencies: &[f64],
) -> Result<Vec<SensitivityCell>, PhysicsError> {
    valid::positive("gear ratio", ratio)?;
    let mut cells = Vec::with_capacity(c_rr_values.len() * efficiencies.len());
    for &c_rr in c_rr_values {
        let v = Vehicle { c_rr, ..*vehicle };
        for &efficiency in efficiencies {
            let g = Gearbox { ratio, efficiency };
            cells.push(SensitivityCell {
                c_rr,
                efficiency,
                cont_grade_pct: rad_to_grade_pct(gradeability_envelope_rad(
                    &v, &g, cont, speed_m_s,
                )?),
                peak_grade_pct: rad_to_grade_pct(gradeability_envelope_rad(
                    &v, &g, peak, speed_m_s,
                )?),
            });
        }
    }
    Ok(cells)
}
