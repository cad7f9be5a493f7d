//! Centrifugal fan drive: load torque k·ω² (eq. 4–5), RMS torque over the damper duty cycle
//! (eq. 6), acceleration (eq. 7–8), inertia from geometry (eq. 9) and the highest allowed speed
//! set-point with and without field weakening (eq. 10–11).

/// The fan's aerodynamic load: the ventilation factors of eq. (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanLoad {
    /// Ventilation factor with the damper open (undamped), k₁, N·m·s²/rad².
    pub k_open: f64,
    /// Ventilation factor with the damper closed (damped), k₂, N·m·s²/rad².
    pub k_damped: f64,
}

/// One ring (cylindrical shell) of the fan impeller, eq. (9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring {
    /// Axial length l_i, m.
    pub length_m: f64,
    /// Inner radius r_in,i, m (the paper says "diameter"; see the errata).
    pub inner_radius_m: f64,
}

/// Geometry of the rotating parts, decomposed into plain shapes for eq. (9).
#[derive(Debug, Clone, PartialEq)]
pub struct FanGeometry {
    /// Motor rotor inertia J_M, kg·m².
    pub motor_inertia_kgm2: f64,
    /// Steel density ρ, kg/m³.
    pub steel_density_kg_m3: f64,
    /// Outer radius of the blades r_out, m.
    pub outer_radius_m: f64,
    /// Thickness d of the back-plate steel sheet, m.
    pub sheet_thickness_m: f64,
    /// The ring sections.
    pub rings: Vec<Ring>,
}

/// The damper duty cycle of the fan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanDuty {
    /// Period of one damper cycle, s.
    pub period_s: f64,
    /// Fraction of the period with the damper open (k₁), in [0, 1].
    pub open_fraction: f64,
    /// Motor torque during acceleration as a multiple of the open-damper load torque at the
    /// set-point, k₁·ω², (the paper's 150 %).
    pub accel_torque_factor: f64,
    /// Fraction of the period spent accelerating. `Some(f)`: fixed (the paper's 2 %);
    /// `None`: from eq. (8) at the set-point.
    pub accel_fraction: Option<f64>,
}
