//! A mission's energy at any winding temperature from one pass over its samples.
//!
//! *Why.* A sweep evaluates the same stretch of a simulated cycle (a fan's start-up, a damper
//! switching) in many duties, each at the winding temperature of its own thermal check.
//!
//! *Model.* Only the copper loss depends on the winding temperature T_w, through the
//! resistance factor r = 1 + α·(T_w − 20 °C) ([`LossModel::resistance_factor`]). At every
//! quadrature node of [`mission_energy`](super::mission_energy) the DC power is therefore
//! P_elec = a + r·b with a = T·ω + (every loss but copper) and b = k_cu·(T² + T_d²) ≥ 0, the
//! copper loss at r = 1. [`WindingEnergy::new`] keeps (weight, a, b) of every node and their
//! sums; [`WindingEnergy::at`] gives what [`mission_energy_into`](super::mission_energy_into)
//! gives at one temperature, to rounding: in closed form when a > 0 at every node (the power
//! is then drawn at every temperature, r ≥ 0), else node by node.

use super::battery::BusProfile;
use super::{LossError, LossModel, MissionEnergy, OperatingPoint, for_each_node};
use crate::valid;

/// The energy of one set of samples as a function of the winding temperature.
#[derive(Debug, Clone, PartialEq)]
pub struct WindingEnergy {
    model: LossModel,
    /// The energies at r = 0 (no copper loss).
    fixed: MissionEnergy,
    /// ∫ copper loss dt at r = 1, J.
    copper_j: f64,
    /// Whether a > 0 at every node.
    all_drawn: bool,
    /// (weight s, a W, b W) of every node.
    nodes: Vec<[f64; 3]>,
}

impl WindingEnergy {
    /// The samples `points` (linear in between) under `model`.
    ///
    /// # Errors
    /// As [`mission_energy`](super::mission_energy).
    pub fn new(model: &LossModel, points: &[OperatingPoint]) -> Result<WindingEnergy, LossError> {
        super::check_mission(model, points)?;
        let mut fixed = MissionEnergy::none(points[points.len() - 1].time_s - points[0].time_s);
        let (mut copper_j, mut all_drawn, mut nodes) = (0.0, true, Vec::new());
        let corner = model.field_weakening.map(|fw| fw.corner_speed_rad_s);
        for_each_node(points, corner, |wh, t, sp| {
            let l = model.losses(t, sp, super::COPPER_REF_TEMP_C);
            let (b, rest) = (l.copper_w, l.stator_w() + l.inverter_w);
            let mech = t * sp;
            fixed.add_power(wh, mech, rest, None);
            copper_j += wh * b;
            all_drawn &= mech + rest > 0.0;
            nodes.push([wh, mech + rest, b]);
        });
        Ok(WindingEnergy {
            model: *model,
            fixed,
            copper_j,
            all_drawn,
            nodes,
        })
    }

    /// The energies with the winding at `winding_temp_c`, adding the DC power to `bus`.
    ///
    /// # Errors
    /// [`LossError::Invalid`] for a non-finite temperature.
    pub fn at(
        &self,
        winding_temp_c: f64,
        bus: Option<&mut BusProfile>,
    ) -> Result<MissionEnergy, LossError> {
        valid::finite("winding_temp_c", winding_temp_c)?;
        let r = self.model.resistance_factor(winding_temp_c);
        let mut e = MissionEnergy {
            losses_j: self.fixed.losses_j + r * self.copper_j,
            dc_drawn_j: 0.0,
            dc_returned_j: 0.0,
            ..self.fixed
        };
        if self.all_drawn {
            e.dc_drawn_j = self.fixed.dc_drawn_j + r * self.copper_j;
            if let Some(b) = bus {
                let peak = self
                    .nodes
                    .iter()
                    .fold(0.0f64, |m, n| m.max(n[1] + r * n[2]));
                b.drawn_j += e.dc_drawn_j;
                b.peak_drawn_w = b.peak_drawn_w.max(peak);
            }
            return Ok(e);
        }
        let mut bus = bus;
        for &[wh, a, b] in &self.nodes {
            let elec = a + r * b;
            if elec > 0.0 {
                e.dc_drawn_j += wh * elec;
            } else {
                e.dc_returned_j -= wh * elec;
            }
            if let Some(bus) = bus.as_deref_mut() {
                bus.push(wh, elec);
            }
        }
        Ok(e)
    }
}

/// The energies of torque `torque_nm` at speed `speed_rad_s` held for `duration_s` with the
/// winding at `winding_temp_c` (a constant stretch, exactly), adding its DC power to `bus`.
pub fn hold_energy(
    model: &LossModel,
    (torque_nm, speed_rad_s): (f64, f64),
    duration_s: f64,
    winding_temp_c: f64,
    bus: Option<&mut BusProfile>,
) -> MissionEnergy {
    let mut e = MissionEnergy::none(duration_s);
    let loss = model.loss_w(torque_nm, speed_rad_s, winding_temp_c);
    e.add_power(duration_s, torque_nm * speed_rad_s, loss, bus);
    e
}
