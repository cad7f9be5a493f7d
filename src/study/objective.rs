//! What the drive sets are optimised for: two or three additive objectives chosen in the
//! study (`[objectives] minimize = [...]`), each a sum over the set's drives.

/// One objective of the drive sets (all minimised, each a sum over the set's members).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Objective {
    /// The drives' hardware: each motor with its inverter and DC/DC converter, kg.
    MotorMass,
    /// The hardware plus each drive's share of the battery, kg.
    SetMass,
    /// The energy the battery's cells give per shift, kWh.
    EnergyPerShift,
    /// The installed battery energy of each drive's share (its mass × the pack's specific
    /// energy), kWh.
    BatteryEnergy,
    /// The motors' prices from the catalog's `price_eur` column, €; rows without a price
    /// cannot be members of a set.
    Cost,
    /// Each drive's peak power drawn from the DC bus, summed (the coincident worst case), kW.
    PeakDcPower,
}

impl Objective {
    /// Every objective, in the order of the result files' total columns.
    pub const ALL: [Objective; 6] = [
        Objective::MotorMass,
        Objective::SetMass,
        Objective::EnergyPerShift,
        Objective::BatteryEnergy,
        Objective::Cost,
        Objective::PeakDcPower,
    ];

    /// The objective's name in study files.
    pub fn as_str(self) -> &'static str {
        match self {
            Objective::MotorMass => "motor_mass",
            Objective::SetMass => "set_mass",
            Objective::EnergyPerShift => "energy_per_shift",
            Objective::BatteryEnergy => "battery_energy",
            Objective::Cost => "cost",
            Objective::PeakDcPower => "peak_dc_power",
        }
    }

    /// The objective named `s` in a study file.
    pub fn parse(s: &str) -> Option<Objective> {
        Objective::ALL.into_iter().find(|o| o.as_str() == s)
    }

    /// Its column in `pareto.csv` and `best.csv` (name with unit).
    pub fn column(self) -> &'static str {
        match self {
            Objective::MotorMass => "motor_mass_kg",
            Objective::SetMass => "set_mass_kg",
            Objective::EnergyPerShift => "energy_per_shift_kwh",
            Objective::BatteryEnergy => "battery_energy_kwh",
            Objective::Cost => "cost_eur",
            Objective::PeakDcPower => "peak_dc_power_kw",
        }
    }

    /// What a person reads: the name and the typeset unit.
    pub fn label(self) -> (&'static str, &'static str) {
        match self {
            Objective::MotorMass => ("motor mass", "kg"),
            Objective::SetMass => ("set mass", "kg"),
            Objective::EnergyPerShift => ("energy per shift", "kWh"),
            Objective::BatteryEnergy => ("battery energy", "kWh"),
            Objective::Cost => ("motor cost", "€"),
            Objective::PeakDcPower => ("peak DC power", "kW"),
        }
    }
}

/// The study's objectives, in its order: two or three distinct ones.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Objectives(Vec<Objective>);

impl Default for Objectives {
    /// Motor mass against energy per shift: the trade-off an engineer has to decide (a
    /// battery sized from the energy would make set mass and energy move together).
    fn default() -> Self {
        Objectives(vec![Objective::MotorMass, Objective::EnergyPerShift])
    }
}

impl Objectives {
    /// Most objectives a study may choose.
    pub const MAX: usize = 3;

    /// The objectives `list` if it has two or three distinct ones.
    pub fn new(list: Vec<Objective>) -> Option<Objectives> {
        let distinct = list.iter().collect::<std::collections::BTreeSet<_>>().len();
        ((2..=Self::MAX).contains(&list.len()) && distinct == list.len())
            .then_some(Objectives(list))
    }

    /// The objectives in the study's order.
    pub fn list(&self) -> &[Objective] {
        &self.0
    }

    /// Whether `o` is one of them.
    pub fn contains(&self, o: Objective) -> bool {
        self.0.contains(&o)
    }

    /// The accepted names, for error messages.
    pub fn accepted() -> String {
        let names: Vec<String> = Objective::ALL
            .iter()
            .map(|o| format!("\"{}\"", o.as_str()))
            .collect();
        format!("two or three distinct objectives of {}", names.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_lists_are_checked() {
        for o in Objective::ALL {
            assert_eq!(Objective::parse(o.as_str()), Some(o));
        }
        assert_eq!(Objective::parse("mass"), None);
        use Objective::*;
        assert!(Objectives::new(vec![MotorMass]).is_none());
        assert!(Objectives::new(vec![MotorMass, MotorMass]).is_none());
        assert!(Objectives::new(vec![MotorMass, Cost, SetMass, EnergyPerShift]).is_none());
        let o = Objectives::new(vec![Cost, MotorMass, PeakDcPower]).unwrap();
        assert_eq!(o.list(), &[Cost, MotorMass, PeakDcPower]);
        assert_eq!(Objectives::default().list(), &[MotorMass, EnergyPerShift]);
    }
}
