//! Electrohydraulic drive: RMS power of continuous and intermittent hydraulic consumers
//! (eq. 12), the true RMS of their summed power profile, and its peak.

/// One pulse of an intermittent consumer within the scenario period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// Start time within the period, s.
    pub start_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Hydraulic power drawn during the pulse, W.
    pub power_w: f64,
}

/// How a consumer draws power.
#[derive(Debug, Clone, PartialEq)]
pub enum ConsumerLoad {
    /// Constant power all the time the sweeper cleans, W.
    Continuous {
        /// Power, W.
        power_w: f64,
    },
    /// Pulses within the scenario period (zero power between them).
    Intermittent {
        /// The pulses.
        pulses: Vec<Pulse>,
    },
}

/// A hydraulic consumer (brush drive, hopper lift, …).
#[derive(Debug, Clone, PartialEq)]
pub struct Consumer {
    /// Name.
    pub name: String,
    /// Its load.
    pub load: ConsumerLoad,
}

/// A scenario: the consumers over one common period.
#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicScenario {
    /// Name of the scenario.
    pub name: String,
    /// Common period of all intermittent consumers, s.
    pub period_s: f64,
    /// The consumers.
    pub consumers: Vec<Consumer>,
}
