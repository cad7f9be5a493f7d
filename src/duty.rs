//! Piecewise-constant duty cycles and their RMS value: eq. (6) of the paper.
//!
//! The same rule serves torque (fan, traction) and power (hydraulic consumers, eq. (12)).

use crate::PhysicsError;
use crate::valid;

/// One piece of a piecewise-constant duty cycle: `value` held for `duration_s`.
///
/// `value` is a torque in N·m or a power in W, whichever the caller's cycle is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// How long the value is held, s (≥ 0).
    pub duration_s: f64,
    /// The value held (N·m or W).
    pub value: f64,
}

impl Segment {
    /// A segment of `duration_s` at `value`.
    pub fn new(duration_s: f64, value: f64) -> Segment {
        Segment { duration_s, value }
    }
}

fn check(segments: &[Segment]) -> Result<f64, PhysicsError> {
    let mut total_s = 0.0;
    for (i, s) in segments.iter().enumerate() {
        let of = |e: valid::InvalidValue| e.of(&format!("segment {i}"));
        valid::non_negative("duration_s", s.duration_s).map_err(of)?;
        valid::finite("value", s.value).map_err(of)?;
        total_s += s.duration_s;
    }
    if total_s > 0.0 {
        Ok(total_s)
    } else {
        Err(PhysicsError::invalid(
            "total duty-cycle duration_s",
            total_s,
            "a positive total duration",
        ))
    }
}

/// Eq. (6) of the paper: the RMS value of a piecewise-constant cycle,
/// `M_RMS = sqrt( Σ Tᵢ·Mᵢ² / Σ Tᵢ )`.
///
/// *Assumptions.* The cycle repeats; each value is held constant over its segment.
/// *Units.* Same unit as the segment values.
pub fn rms(segments: &[Segment]) -> Result<f64, PhysicsError> {
    let total_s = check(segments)?;
    let sum_sq: f64 = segments
        .iter()
        .map(|s| s.duration_s * s.value * s.value)
        .sum();
    Ok((sum_sq / total_s).sqrt())
}

/// Time-weighted mean of a piecewise-constant cycle, `Σ Tᵢ·Mᵢ / Σ Tᵢ`.
pub fn mean(segments: &[Segment]) -> Result<f64, PhysicsError> {
    let total_s = check(segments)?;
    Ok(segments.iter().map(|s| s.duration_s * s.value).sum::<f64>() / total_s)
}

/// Largest absolute value over segments of non-zero duration.
pub fn peak(segments: &[Segment]) -> Result<f64, PhysicsError> {
    check(segments)?;
    Ok(segments
        .iter()
        .filter(|s| s.duration_s > 0.0)
        .map(|s| s.value.abs())
        .fold(0.0, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_value_has_rms_equal_to_itself() {
        let r = rms(&[Segment::new(3.0, 27.0), Segment::new(5.0, 27.0)]).unwrap();
        assert!((r - 27.0).abs() < 1e-12);
    }

    #[test]
    fn two_level_cycle_closed_form() {
        // 1 s at 3, 3 s at 1: sqrt((9 + 3)/4) = sqrt(3).
        let r = rms(&[Segment::new(1.0, 3.0), Segment::new(3.0, 1.0)]).unwrap();
        assert!((r - 3f64.sqrt()).abs() < 1e-12);
        let m = mean(&[Segment::new(1.0, 3.0), Segment::new(3.0, 1.0)]).unwrap();
        assert!((m - 1.5).abs() < 1e-12);
    }

    #[test]
    fn sign_does_not_matter() {
        let a = rms(&[Segment::new(1.0, -4.0), Segment::new(1.0, 2.0)]).unwrap();
        let b = rms(&[Segment::new(1.0, 4.0), Segment::new(1.0, 2.0)]).unwrap();
        assert!((a - b).abs() < 1e-15);
        assert!(
            (peak(&[Segment::new(1.0, -4.0), Segment::new(0.0, 9.0)]).unwrap() - 4.0).abs() < 1e-15
        );
    }

    #[test]
    fn empty_or_zero_length_cycle_is_an_error() {
        assert!(rms(&[]).is_err());
        assert!(rms(&[Segment::new(0.0, 1.0)]).is_err());
        assert!(rms(&[Segment::new(-1.0, 1.0), Segment::new(2.0, 1.0)]).is_err());
        assert!(rms(&[Segment::new(1.0, f64::NAN)]).is_err());
    }
}
