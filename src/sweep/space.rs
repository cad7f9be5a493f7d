//! The design space of a study: every drive design, numbered.
//!
//! Designs are numbered traction first (motor-major, then gear ratio), then fan (motor, then
//! set-point, open fraction, period), then hydraulic (motor); the number is the design id, the
//! row order of `designs.csv`, and the unit of work of the parallel runner and of the shards.
//! A design is decoded from its number on demand, so the space costs no memory however large.

use crate::catalog::{Catalog, Motor, Role};
use crate::reference::{SizingError, motor_for};
use crate::study::{MotorSelection, Study};

/// The drive a design is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Drive {
    /// Traction motor with its gear ratio.
    Traction,
    /// Centrifugal fan motor with its set-point and damper duty.
    Fan,
    /// Electrohydraulic pump motor.
    Hydraulic,
}

impl Drive {
    /// Every drive, in design order.
    pub const ALL: [Drive; 3] = [Drive::Traction, Drive::Fan, Drive::Hydraulic];

    /// Name used in outputs.
    pub fn as_str(self) -> &'static str {
        match self {
            Drive::Traction => "traction",
            Drive::Fan => "fan",
            Drive::Hydraulic => "hydraulic",
        }
    }

    /// The catalog role a motor needs for this drive.
    pub fn role(self) -> Role {
        match self {
            Drive::Traction => Role::Traction,
            Drive::Fan => Role::Fan,
            Drive::Hydraulic => Role::Hydraulic,
        }
    }
}

/// One drive design: a catalog motor (index into the catalog) and its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DesignSpec {
    /// Traction motor with a gear ratio.
    Traction {
        /// Catalog index of the motor.
        motor: usize,
        /// Gear ratio.
        ratio: f64,
    },
    /// Fan motor with a speed set-point and a damper duty.
    Fan {
        /// Catalog index of the motor.
        motor: usize,
        /// Speed set-point, rad/s.
        set_point_rad_s: f64,
        /// Damper open fraction.
        open_fraction: f64,
        /// Damper cycle period, s.
        period_s: f64,
    },
    /// Pump motor (judged over every hydraulic scenario).
    Hydraulic {
        /// Catalog index of the motor.
        motor: usize,
    },
}

impl DesignSpec {
    /// The drive.
    pub fn drive(&self) -> Drive {
        match self {
            DesignSpec::Traction { .. } => Drive::Traction,
            DesignSpec::Fan { .. } => Drive::Fan,
            DesignSpec::Hydraulic { .. } => Drive::Hydraulic,
        }
    }

    /// Catalog index of the motor.
    pub fn motor(&self) -> usize {
        match *self {
            DesignSpec::Traction { motor, .. }
            | DesignSpec::Fan { motor, .. }
            | DesignSpec::Hydraulic { motor } => motor,
        }
    }
}

/// The numbered design space of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpace {
    traction_motors: Vec<usize>,
    fan_motors: Vec<usize>,
    hydraulic_motors: Vec<usize>,
    ratios: Vec<f64>,
    set_points_rad_s: Vec<f64>,
    open_fractions: Vec<f64>,
    periods_s: Vec<f64>,
}

fn candidates(
    catalog: &Catalog,
    selection: &MotorSelection,
    key: &'static str,
    drive: Drive,
) -> Result<Vec<usize>, SizingError> {
    let index = |m: &Motor| {
        catalog
            .motors()
            .iter()
            .position(|c| c.id == m.id)
            .expect("a motor of this catalog")
    };
    match selection {
        MotorSelection::ByRole => Ok(catalog.by_role(drive.role()).map(index).collect()),
        MotorSelection::All => Ok((0..catalog.motors().len()).collect()),
        MotorSelection::Ids(ids) => ids
            .iter()
            .map(|id| motor_for(catalog, key, id, drive.role()).map(index))
            .collect(),
    }
}

impl DesignSpace {
    /// The design space of `study` over `catalog`. Errors only for a study naming a motor the
    /// catalog does not have (or has under another role).
    pub fn new(study: &Study, catalog: &Catalog) -> Result<DesignSpace, SizingError> {
        Ok(DesignSpace {
            traction_motors: candidates(
                catalog,
                &study.traction.motors,
                "traction.motors",
                Drive::Traction,
            )?,
            fan_motors: candidates(catalog, &study.fan.motors, "fan.motors", Drive::Fan)?,
            hydraulic_motors: candidates(
                catalog,
                &study.hydraulic.motors,
                "hydraulic.motors",
                Drive::Hydraulic,
            )?,
            ratios: study.sweep.gear_ratios.clone(),
            set_points_rad_s: study.sweep.fan_set_points_rad_s.clone(),
            open_fractions: study.sweep.fan_open_fractions.clone(),
            periods_s: study.sweep.fan_periods_s.clone(),
        })
    }

    /// Damper duty scenarios of every fan design (open fractions × periods).
    pub fn fan_duty_scenarios(&self) -> usize {
        self.open_fractions.len() * self.periods_s.len()
    }

    fn fan_per_motor(&self) -> usize {
        self.set_points_rad_s.len() * self.open_fractions.len() * self.periods_s.len()
    }

    /// Number of designs of `drive`.
    pub fn count(&self, drive: Drive) -> usize {
        match drive {
            Drive::Traction => self.traction_motors.len() * self.ratios.len(),
            Drive::Fan => self.fan_motors.len() * self.fan_per_motor(),
            Drive::Hydraulic => self.hydraulic_motors.len(),
        }
    }

    /// Number of designs.
    pub fn len(&self) -> usize {
        Drive::ALL.iter().map(|&d| self.count(d)).sum()
    }

    /// Whether there are no designs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The design numbered `id` (< [`len`](Self::len)).
    pub fn get(&self, id: usize) -> Option<DesignSpec> {
        let nt = self.count(Drive::Traction);
        let nf = self.count(Drive::Fan);
        if id < nt {
            let (m, r) = (id / self.ratios.len(), id % self.ratios.len());
            return Some(DesignSpec::Traction {
                motor: self.traction_motors[m],
                ratio: self.ratios[r],
            });
        }
        let id = id - nt;
        if id < nf {
            let per = self.fan_per_motor();
            let (m, mut k) = (id / per, id % per);
            let np = self.periods_s.len();
            let no = self.open_fractions.len();
            let p = k % np;
            k /= np;
            let o = k % no;
            let s = k / no;
            return Some(DesignSpec::Fan {
                motor: self.fan_motors[m],
                set_point_rad_s: self.set_points_rad_s[s],
                open_fraction: self.open_fractions[o],
                period_s: self.periods_s[p],
            });
        }
        let id = id - nf;
        self.hydraulic_motors
            .get(id)
            .map(|&motor| DesignSpec::Hydraulic { motor })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space() -> DesignSpace {
        DesignSpace {
            traction_motors: vec![0, 2],
            fan_motors: vec![1],
            hydraulic_motors: vec![1, 3, 4],
            ratios: vec![8.0, 9.0, 10.0],
            set_points_rad_s: vec![300.0, 350.0],
            open_fractions: vec![0.2, 0.4],
            periods_s: vec![460.0],
        }
    }

    /// `SweepResult` groups a fan design's duty scenarios by their being consecutive.
    #[test]
    fn the_duty_scenarios_of_a_fan_design_are_consecutive_ids() {
        let mut s = space();
        s.fan_motors = vec![1, 2];
        s.periods_s = vec![230.0, 460.0, 690.0];
        assert_eq!(s.fan_duty_scenarios(), 6);
        let fan: Vec<(usize, u64)> = (0..s.len())
            .filter_map(|i| match s.get(i) {
                Some(DesignSpec::Fan {
                    motor,
                    set_point_rad_s,
                    ..
                }) => Some((motor, set_point_rad_s.to_bits())),
                _ => None,
            })
            .collect();
        assert_eq!(fan.len(), 2 * 2 * 6);
        for chunk in fan.chunks(6) {
            assert!(chunk.iter().all(|k| *k == chunk[0]), "{chunk:?}");
        }
        let mut designs: Vec<_> = fan.chunks(6).map(|c| c[0]).collect();
        designs.dedup();
        assert_eq!(designs.len(), 4);
    }

    #[test]
    fn numbering_is_traction_then_fan_then_hydraulic() {
        let s = space();
        assert_eq!(s.len(), 6 + 4 + 3);
        assert_eq!(
            s.get(4),
            Some(DesignSpec::Traction {
                motor: 2,
                ratio: 9.0
            })
        );
        assert_eq!(
            s.get(6 + 1),
            Some(DesignSpec::Fan {
                motor: 1,
                set_point_rad_s: 300.0,
                open_fraction: 0.4,
                period_s: 460.0
            })
        );
        assert_eq!(s.get(12), Some(DesignSpec::Hydraulic { motor: 4 }));
        assert_eq!(s.get(13), None);
    }

    #[test]
    fn every_design_is_distinct() {
        let s = space();
        let all: Vec<_> = (0..s.len()).map(|i| s.get(i).unwrap()).collect();
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                assert_ne!(a, b);
            }
        }
    }
}
