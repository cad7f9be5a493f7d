//! Lumped-parameter thermal network of a motor (winding and housing nodes to a sink), its exact
//! discretisation, periodic steady states of duty cycles and the thermal verdict.
//!
//! *Model.* Two nodes with temperature rises θ = (θ_w, θ_h) above the sink (coolant inlet or
//! ambient air) at T_s:
//!
//! ```text
//! C_w·θ̇_w = P_cu(T, θ_w) − G_wh·(θ_w − θ_h)
//! C_h·θ̇_h = P_st(ω)      + G_wh·(θ_w − θ_h) − G_hs·θ_h
//! ```
//!
//! with the copper loss into the winding and the stator/mechanical losses (hysteresis, eddy,
//! friction, windage) into the housing; the inverter loss is not in the motor. The copper loss
//! P_cu = k_cu,20·(1 + α·(T_s + θ_w − 20 °C))·T² is *affine in θ_w*, so the temperature
//! coupling is part of the state matrix of each segment, A = C⁻¹·(−G + diag(k_cu,20·α·T², 0)),
//! and needs no fixed-point iteration: it is exact. On a segment of constant torque and speed
//! the system ẋ = A·x + b is integrated exactly (zero-order hold): x(h) = e^{Ah}·x(0) +
//! ∫₀ʰ e^{Aτ} dτ·b, in closed form from A's two real eigenvalues (`zoh`). Adjacent segments of
//! equal load are one segment when no trace is kept.
//!
//! *Assumptions.* Two lumped nodes; constant conductances and capacities; sink at constant
//! temperature (infinite coolant flow); losses as in [`crate::losses::LossModel`].
//!
//! *Units.* °C for temperatures (`_c`), K for differences (`_k`), W, J/K, W/K, s.
//!
//! *Reference.* The paper leaves the thermal check as future work ("A thermal calculation should
//! be implemented to verify that a motor operates within allowed thermal limits"). Network
//! after the usual lumped-parameter (LPTN) motor models, e.g. Boglietti et al., "Evolution and
//! Modern Approaches for Thermal Analysis of Electrical Machines", IEEE TIE 56(3), 2009.

mod consistency;
pub mod overload;
mod zoh;

pub use consistency::{PeakConsistency, peak_consistency};

use crate::valid;
use nalgebra::{Matrix2, Vector2};
use zoh::Segment;

use crate::catalog::{Cooling, Motor};
use crate::losses::{CalibrationSettings, LossError, LossModel};
use crate::optim::{OptimError, scalar};

/// Rated sink temperature of a cooling kind, °C ([`Cooling::rated_sink_temp_c`]).
pub fn rated_sink_temp_c(cooling: Cooling) -> f64 {
    cooling.rated_sink_temp_c()
}

/// Default share of the rated winding rise dropped between winding and housing: 0.7 for liquid
/// and combined cooling (the slot insulation and impregnation dominate when the jacket is
/// well cooled), 0.5 for air cooling (the housing-to-air convection is a large resistance too).
pub fn default_winding_drop_fraction(cooling: Cooling) -> f64 {
    match cooling {
        Cooling::Liquid | Cooling::Combined => 0.7,
        Cooling::Air => 0.5,
    }
}

/// Rounding allowance of [`ThermalCheck::passed`], K: a cycle that reaches the limit exactly
/// (e.g. the continuous rating, whose steady state *is* the limit) passes.
pub const PASS_TOLERANCE_K: f64 = 1e-9;

/// Errors of the thermal layer: inputs outside the model's domain, solver failures.
#[derive(Debug, thiserror::Error)]
pub enum ThermalError {
    /// A parameter is outside the range the model accepts.
    #[error("{quantity} = {value} is out of range: expected {accepted}")]
    Invalid {
        /// Which parameter (with its unit).
        quantity: String,
        /// The bad value.
        value: f64,
        /// What is accepted.
        accepted: &'static str,
    },
    /// The loss model could not be built.
    #[error(transparent)]
    Losses(#[from] LossError),
    /// A numeric solver failed.
    #[error("numeric solver: {0}")]
    Optim(#[from] OptimError),
}

fn invalid(quantity: impl Into<String>, value: f64, accepted: &'static str) -> ThermalError {
    ThermalError::Invalid {
        quantity: quantity.into(),
        value,
        accepted,
    }
}

/// Parameters of the two-node network.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalParams {
    /// Winding heat capacity C_w, J/K.
    pub c_winding_j_per_k: f64,
    /// Housing/stator heat capacity C_h, J/K.
    pub c_housing_j_per_k: f64,
    /// Winding-to-housing conductance G_wh, W/K.
    pub g_wh_w_per_k: f64,
    /// Housing-to-sink conductance G_hs, W/K.
    pub g_hs_w_per_k: f64,
    /// Sink (coolant inlet / ambient) temperature T_s, °C.
    pub sink_temp_c: f64,
    /// Highest allowed winding temperature, °C (> sink).
    pub limit_c: f64,
}

impl ThermalParams {
    /// Every capacity and conductance finite and > 0; limit above the sink.
    pub fn validate(&self) -> Result<(), ThermalError> {
        valid::positive("c_winding_j_per_k", self.c_winding_j_per_k)?;
        valid::positive("c_housing_j_per_k", self.c_housing_j_per_k)?;
        valid::positive("g_wh_w_per_k", self.g_wh_w_per_k)?;
        valid::positive("g_hs_w_per_k", self.g_hs_w_per_k)?;
        valid::finite("sink_temp_c", self.sink_temp_c)?;
        valid::finite("limit_c", self.limit_c)?;
        if self.limit_c <= self.sink_temp_c {
            return Err(invalid(
                "limit_c",
                self.limit_c,
                "a winding limit above the sink temperature",
            ));
        }
        Ok(())
    }
}

/// Settings of [`ThermalModel::from_motor`] (plain data with defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalSettings {
    /// How the loss model is calibrated from the catalog.
    pub losses: CalibrationSettings,
    /// Sink temperature at which the catalog rating holds (the network is calibrated there),
    /// °C; `None`: [`rated_sink_temp_c`] of the motor's cooling.
    pub sink_temp_c: Option<f64>,
    /// Sink temperature in operation (the vehicle's coolant or ambient), °C; `None`: the
    /// calibration sink. The conductances stay those of the rating: a hotter sink raises
    /// every temperature, it is not compensated.
    pub operating_sink_temp_c: Option<f64>,
    /// Share of the rated winding rise across G_wh, in (0, 1); `None`:
    /// [`default_winding_drop_fraction`].
    pub winding_drop_fraction: Option<f64>,
    /// Effective specific heat of the motor mass for the housing node, J/(kg·K): 500 by default
    /// (steel 460, copper 385, magnets ≈ 440, aluminium 900; a mass-weighted mix).
    pub housing_specific_heat_j_per_kg_k: f64,
}

impl Default for ThermalSettings {
    fn default() -> Self {
        ThermalSettings {
            losses: CalibrationSettings::default(),
            sink_temp_c: None,
            operating_sink_temp_c: None,
            winding_drop_fraction: None,
            housing_specific_heat_j_per_kg_k: 500.0,
        }
    }
}

/// One piece of a duty cycle: torque and speed held for a duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadSegment {
    /// Duration, s (≥ 0).
    pub duration_s: f64,
    /// Shaft torque, N·m (signed).
    pub torque_nm: f64,
    /// Shaft speed, rad/s (signed).
    pub speed_rad_s: f64,
}

impl LoadSegment {
    /// `torque_nm` at `speed_rad_s` for `duration_s`.
    pub fn new(duration_s: f64, torque_nm: f64, speed_rad_s: f64) -> LoadSegment {
        LoadSegment {
            duration_s,
            torque_nm,
            speed_rad_s,
        }
    }
}

/// Node temperatures, °C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeTemps {
    /// Winding, °C.
    pub winding_c: f64,
    /// Housing/stator, °C.
    pub housing_c: f64,
}

/// One sample of a temperature trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceSample {
    /// Time from the start of the run (or cycle), s.
    pub time_s: f64,
    /// Winding, °C.
    pub winding_c: f64,
    /// Housing, °C.
    pub housing_c: f64,
}

/// A run over a sequence of segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Temperatures at the end.
    pub end: NodeTemps,
    /// Highest winding temperature over the run (interior maxima of segments included), °C.
    pub peak_winding_c: f64,
    /// When it occurs, s.
    pub peak_time_s: f64,
    /// Samples at every segment start and end, plus `samples_per_segment` interior samples
    /// each (empty when not requested).
    pub samples: Vec<TraceSample>,
}

/// The periodic steady state of a cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicState {
    /// Temperatures at the start (and end) of the cycle.
    pub start: NodeTemps,
    /// The cycle run from `start` (peak, trace).
    pub cycle: Trace,
    /// Spectral radius of the cycle's transition matrix (< 1): how fast cycles converge.
    pub spectral_radius: f64,
}

/// Outcome of [`ThermalModel::periodic_steady_state`] (verdict as data).
#[derive(Debug, Clone, PartialEq)]
pub enum Periodic {
    /// The cycle settles.
    Settled(PeriodicState),
    /// No bounded periodic state: the copper loss grows with temperature faster than the
    /// network removes it (thermal runaway of the winding).
    Runaway {
        /// Spectral radius of the cycle's transition matrix (≥ 1).
        spectral_radius: f64,
    },
}

/// Result of [`ThermalModel::periodic_by_repetition`].
#[derive(Debug, Clone, PartialEq)]
pub struct Repetition {
    /// Cycles run.
    pub cycles: usize,
    /// Whether the change of the cycle-start temperatures fell below the tolerance.
    pub converged: bool,
    /// Largest change of a node's cycle-start temperature over the last cycle, K.
    pub last_change_k: f64,
    /// Estimated distance of `start` from the periodic state, `last_change_k·ρ/(1 − ρ)` with ρ
    /// the cycle's spectral radius, K (asymptotically exact once the slowest mode dominates;
    /// infinite on runaway).
    pub estimated_error_k: f64,
    /// Temperatures at the start of the last cycle.
    pub start: NodeTemps,
    /// Peak winding temperature over the last cycle, °C.
    pub peak_winding_c: f64,
}

/// The thermal verdict of a duty cycle at its periodic steady state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ThermalCheck {
    /// Peak winding temperature over the cycle, °C (`f64::INFINITY` on runaway).
    pub peak_winding_c: f64,
    /// The winding limit, °C.
    pub limit_c: f64,
    /// `limit_c − peak_winding_c`, K (negative: over the limit).
    pub margin_k: f64,
    /// Whether the peak stays at or below the limit (within [`PASS_TOLERANCE_K`]).
    pub passed: bool,
    /// Whether the winding runs away (no periodic steady state).
    pub runaway: bool,
}

/// A motor's thermal network with its loss model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalModel {
    /// Network parameters.
    pub params: ThermalParams,
    /// Loss model (copper into the winding, stator losses into the housing).
    pub losses: LossModel,
}

impl ThermalModel {
    /// A model from explicit parameters.
    pub fn new(params: ThermalParams, losses: LossModel) -> Result<ThermalModel, ThermalError> {
        params.validate()?;
        losses.validate()?;
        Ok(ThermalModel { params, losses })
    }

    /// The network of a catalog motor, with its loss model from [`LossModel::of_motor`]
    /// (fitted to the motor's efficiency map, or calibrated from its ratings).
    pub fn from_motor(
        motor: &Motor,
        settings: &ThermalSettings,
    ) -> Result<ThermalModel, ThermalError> {
        let losses = LossModel::of_motor(motor, &settings.losses)?;
        ThermalModel::from_motor_with_losses(motor, &losses, settings)
    }

    /// The network of a catalog motor for a given loss model (e.g. one fitted to a map).
    ///
    /// *Model (the rule).* With T_s the sink temperature, T_max = `max_winding_temp_c`,
    /// ΔT = T_max − T_s, the rated losses at continuous torque T_c and base speed ω_b with the
    /// winding at T_max, P_cu,r = k_cu(T_max)·T_c² and P_st,r = P_st(ω_b), and f the winding drop
    /// fraction:
    /// - G_wh = P_cu,r / (f·ΔT), G_hs = (P_cu,r + P_st,r) / ((1 − f)·ΔT), so that the steady
    ///   winding temperature at the continuous rating is **exactly** T_max (the continuous
    ///   rating is the thermal limit);
    /// - C_w = τ·G_wh with τ = `thermal_time_const_s` (the catalog's time constant is the
    ///   winding's, against its housing);
    /// - C_h = m·c with m = `mass_kg` and c the effective specific heat (the whole mass as the
    ///   housing/stator node).
    ///
    /// *Errors.* Invalid settings; no losses at the rating point; runaway at the rating point.
    pub fn from_motor_with_losses(
        motor: &Motor,
        losses: &LossModel,
        settings: &ThermalSettings,
    ) -> Result<ThermalModel, ThermalError> {
        losses.validate()?;
        let sink_c = match settings.sink_temp_c {
            Some(t) => valid::finite("sink_temp_c", t)?,
            None => rated_sink_temp_c(motor.cooling),
        };
        let f = settings
            .winding_drop_fraction
            .unwrap_or(default_winding_drop_fraction(motor.cooling));
        if !(f.is_finite() && f > 0.0 && f < 1.0) {
            return Err(invalid("winding_drop_fraction", f, "a fraction in (0, 1)"));
        }
        let c_spec = valid::positive(
            "housing_specific_heat_j_per_kg_k",
            settings.housing_specific_heat_j_per_kg_k,
        )?;
        let limit_c = motor.max_winding_temp_c;
        let dt_k = limit_c - sink_c;
        if !(dt_k.is_finite() && dt_k > 0.0) {
            return Err(invalid(
                format!("{} max_winding_temp_c", motor.id),
                limit_c,
                "above the sink temperature",
            ));
        }
        let tau = valid::positive("thermal_time_const_s", motor.thermal_time_const_s)?;
        let mass = valid::positive("mass_kg", motor.mass_kg)?;
        let rated = losses.losses(motor.cont_torque_nm, motor.base_speed_rad_s, limit_c);
        let p_cu = valid::positive("rated copper loss (W)", rated.copper_w)?;
        let p_st = rated.stator_w();
        let g_wh = p_cu / (f * dt_k);
        let g_hs = (p_cu + p_st) / ((1.0 - f) * dt_k);
        let model = ThermalModel::new(
            ThermalParams {
                c_winding_j_per_k: tau * g_wh,
                c_housing_j_per_k: mass * c_spec,
                g_wh_w_per_k: g_wh,
                g_hs_w_per_k: g_hs,
                sink_temp_c: match settings.operating_sink_temp_c {
                    Some(t) => valid::finite("operating_sink_temp_c", t)?,
                    None => sink_c,
                },
                limit_c,
            },
            *losses,
        )?;
        if model
            .steady_state(motor.cont_torque_nm, motor.base_speed_rad_s)?
            .is_none()
        {
            return Err(invalid(
                format!("{} rated copper loss (W)", motor.id),
                p_cu,
                "a rating the network can hold without thermal runaway",
            ));
        }
        Ok(model)
    }

    /// State matrix A and input b (rise coordinates) for constant `torque_nm`, `speed_rad_s`.
    fn system(&self, torque_nm: f64, speed_rad_s: f64) -> (Matrix2<f64>, Vector2<f64>) {
        let p = &self.params;
        let l = &self.losses;
        // The squared current in torque units, T² + T_d(ω)² (with the field-weakening current).
        let t2 = l.current_sq_nm2(torque_nm, speed_rad_s);
        // P_cu = k20·T²·(1 + α(T_s − 20)) + k20·T²·α·θ_w.
        let cu0 = l.k_cu_w_per_nm2 * t2 * l.resistance_factor(p.sink_temp_c);
        let cu1 = l.k_cu_w_per_nm2 * t2 * l.cu_alpha_per_k;
        let st = l.losses(0.0, speed_rad_s, p.sink_temp_c).stator_w();
        let (cw, ch) = (p.c_winding_j_per_k, p.c_housing_j_per_k);
        let (gwh, ghs) = (p.g_wh_w_per_k, p.g_hs_w_per_k);
        let a = Matrix2::new((-gwh + cu1) / cw, gwh / cw, gwh / ch, -(gwh + ghs) / ch);
        (a, Vector2::new(cu0 / cw, st / ch))
    }

    /// Steady node temperatures under constant load; `None` on runaway (A not Hurwitz).
    pub fn steady_state(
        &self,
        torque_nm: f64,
        speed_rad_s: f64,
    ) -> Result<Option<NodeTemps>, ThermalError> {
        valid::finite("torque_nm", torque_nm)?;
        valid::finite("speed_rad_s", speed_rad_s)?;
        let (a, b) = self.system(torque_nm, speed_rad_s);
        // 2×2 Hurwitz: trace < 0 and det > 0.
        if !(a.trace() < 0.0 && a.determinant() > 0.0) {
            return Ok(None);
        }
        let x = a
            .lu()
            .solve(&(-b))
            .ok_or(ThermalError::Optim(OptimError::Solver(
                "singular thermal state matrix".into(),
            )))?;
        Ok(Some(self.temps(&x)))
    }

    fn temps(&self, x: &Vector2<f64>) -> NodeTemps {
        NodeTemps {
            winding_c: self.params.sink_temp_c + x[0],
            housing_c: self.params.sink_temp_c + x[1],
        }
    }

    fn rise(&self, t: &NodeTemps) -> Vector2<f64> {
        Vector2::new(
            t.winding_c - self.params.sink_temp_c,
            t.housing_c - self.params.sink_temp_c,
        )
    }

    /// The node temperatures at the sink temperature (a cold start).
    pub fn cold(&self) -> NodeTemps {
        NodeTemps {
            winding_c: self.params.sink_temp_c,
            housing_c: self.params.sink_temp_c,
        }
    }

    /// Exact temperatures after `t_s` at constant load from `start` (zero-order hold via the
    /// matrix exponential of the augmented matrix).
    pub fn propagate(
        &self,
        start: NodeTemps,
        torque_nm: f64,
        speed_rad_s: f64,
        t_s: f64,
    ) -> Result<NodeTemps, ThermalError> {
        valid::finite("start winding_c", start.winding_c)?;
        valid::finite("start housing_c", start.housing_c)?;
        valid::finite("torque_nm", torque_nm)?;
        valid::finite("speed_rad_s", speed_rad_s)?;
        valid::non_negative("t_s", t_s)?;
        let seg = self.segment(torque_nm, speed_rad_s);
        Ok(self.temps(&seg.state(&self.rise(&start), t_s)))
    }

    /// Runs `segments` once from `start`. `samples_per_segment` interior samples per segment go
    /// into the trace (0: segment boundaries only); `keep_trace = false` keeps no samples.
    pub fn simulate(
        &self,
        segments: &[LoadSegment],
        start: NodeTemps,
        keep_trace: bool,
        samples_per_segment: usize,
    ) -> Result<Trace, ThermalError> {
        check_segments(segments)?;
        valid::finite("start winding_c", start.winding_c)?;
        valid::finite("start housing_c", start.housing_c)?;
        let steps = self.steps(segments, !keep_trace);
        self.run_steps(&steps, start, keep_trace, samples_per_segment)
    }

    /// The transitions of `segments` (those of positive length), each computed once; with
    /// `merge`, adjacent segments of equal load are one (exact: the input is the same).
    fn steps(&self, segments: &[LoadSegment], merge: bool) -> Vec<Step> {
        let mut steps: Vec<Step> = Vec::with_capacity(segments.len());
        let mut pending: Option<LoadSegment> = None;
        for seg in segments.iter().filter(|s| s.duration_s > 0.0) {
            match pending.as_mut() {
                Some(p)
                    if merge
                        && p.torque_nm.to_bits() == seg.torque_nm.to_bits()
                        && p.speed_rad_s.to_bits() == seg.speed_rad_s.to_bits() =>
                {
                    p.duration_s += seg.duration_s;
                }
                _ => {
                    if let Some(p) = pending.replace(*seg) {
                        steps.push(self.step(&p));
                    }
                }
            }
        }
        steps.extend(pending.map(|p| self.step(&p)));
        steps
    }

    fn step(&self, seg: &LoadSegment) -> Step {
        let system = self.segment(seg.torque_nm, seg.speed_rad_s);
        let (phi, gam) = system.transition(seg.duration_s);
        Step {
            system,
            h: seg.duration_s,
            phi,
            gam,
        }
    }

    fn segment(&self, torque_nm: f64, speed_rad_s: f64) -> Segment {
        let (a, b) = self.system(torque_nm, speed_rad_s);
        Segment::new(a, b)
    }

    /// Runs `steps` once from `start` (as [`Self::simulate`]).
    fn run_steps(
        &self,
        steps: &[Step],
        start: NodeTemps,
        keep_trace: bool,
        samples_per_segment: usize,
    ) -> Result<Trace, ThermalError> {
        let mut x = self.rise(&start);
        let mut time = 0.0;
        let mut peak = (x[0], 0.0);
        let mut samples = Vec::new();
        let push = |s: &mut Vec<TraceSample>, t: f64, x: &Vector2<f64>| {
            s.push(TraceSample {
                time_s: t,
                winding_c: self.params.sink_temp_c + x[0],
                housing_c: self.params.sink_temp_c + x[1],
            })
        };
        if keep_trace {
            push(&mut samples, 0.0, &x);
        }
        for st in steps {
            let h = st.h;
            if keep_trace {
                for k in 1..=samples_per_segment {
                    let t = h * k as f64 / (samples_per_segment + 1) as f64;
                    push(&mut samples, time + t, &st.system.state(&x, t));
                }
            }
            let x_end = st.phi * x + st.gam;
            let (t_pk, w_pk) = segment_peak(&st.system, &x, &x_end, h)?;
            if w_pk > peak.0 {
                peak = (w_pk, time + t_pk);
            }
            x = x_end;
            time += h;
            if x[0] > peak.0 {
                peak = (x[0], time);
            }
            if keep_trace {
                push(&mut samples, time, &x);
            }
        }
        Ok(Trace {
            end: self.temps(&x),
            peak_winding_c: self.params.sink_temp_c + peak.0,
            peak_time_s: peak.1,
            samples,
        })
    }

    /// The periodic steady state of `segments` repeated without end, found directly.
    ///
    /// *Model.* The cycle is the affine map x ↦ Φ·x + Γ (composition of each segment's exact
    /// transition); the periodic state solves (I − Φ)·x₀ = Γ. It exists and attracts every
    /// start iff the spectral radius of Φ is < 1; otherwise [`Periodic::Runaway`]. The copper
    /// temperature coupling is inside Φ (see the module doc), so no iteration is needed.
    pub fn periodic_steady_state(
        &self,
        segments: &[LoadSegment],
        keep_trace: bool,
        samples_per_segment: usize,
    ) -> Result<Periodic, ThermalError> {
        check_segments(segments)?;
        let steps = self.steps(segments, !keep_trace);
        let (phi, gam) = cycle_map(&steps);
        let rho = spectral_radius(&phi);
        if rho >= 1.0 {
            return Ok(Periodic::Runaway {
                spectral_radius: rho,
            });
        }
        let x0 = (Matrix2::identity() - phi)
            .lu()
            .solve(&gam)
            .ok_or(ThermalError::Optim(OptimError::Solver(
                "singular periodic-state system".into(),
            )))?;
        let start = self.temps(&x0);
        let cycle = self.run_steps(&steps, start, keep_trace, samples_per_segment)?;
        Ok(Periodic::Settled(PeriodicState {
            start,
            cycle,
            spectral_radius: rho,
        }))
    }

    /// The periodic state by brute force: repeat the cycle from `start` until no node's
    /// cycle-start temperature changes by more than `tol_k` over a cycle, or `max_cycles`.
    ///
    /// *Assumptions.* A small change per cycle is not a small distance to the periodic state:
    /// with a cycle contraction ρ the remaining error is about change·ρ/(1 − ρ), large when the
    /// cycle is short against the slowest time constant. Prefer [`Self::periodic_steady_state`].
    pub fn periodic_by_repetition(
        &self,
        segments: &[LoadSegment],
        start: NodeTemps,
        tol_k: f64,
        max_cycles: usize,
    ) -> Result<Repetition, ThermalError> {
        check_segments(segments)?;
        valid::positive("tol_k", tol_k)?;
        let mut s = start;
        let mut last_change_k = f64::INFINITY;
        let mut cycles = 0;
        while cycles < max_cycles {
            let run = self.simulate(segments, s, false, 0)?;
            cycles += 1;
            last_change_k = (run.end.winding_c - s.winding_c)
                .abs()
                .max((run.end.housing_c - s.housing_c).abs());
            let done = last_change_k < tol_k;
            s = run.end;
            if done || !last_change_k.is_finite() {
                break;
            }
        }
        let last = self.simulate(segments, s, false, 0)?;
        let rho = spectral_radius(&cycle_map(&self.steps(segments, true)).0);
        let estimated_error_k = if rho < 1.0 {
            last_change_k * rho / (1.0 - rho)
        } else {
            f64::INFINITY
        };
        Ok(Repetition {
            cycles,
            converged: last_change_k < tol_k,
            last_change_k,
            estimated_error_k,
            start: s,
            peak_winding_c: last.peak_winding_c,
        })
    }

    /// The thermal verdict of `segments` repeated all shift long, judged at the periodic steady
    /// state: peak winding temperature over the cycle against the limit.
    pub fn check_cycle(&self, segments: &[LoadSegment]) -> Result<ThermalCheck, ThermalError> {
        let limit_c = self.params.limit_c;
        Ok(match self.periodic_steady_state(segments, false, 0)? {
            Periodic::Settled(p) => {
                let peak = p.cycle.peak_winding_c;
                ThermalCheck {
                    peak_winding_c: peak,
                    limit_c,
                    margin_k: limit_c - peak,
                    passed: peak <= limit_c + PASS_TOLERANCE_K,
                    runaway: false,
                }
            }
            Periodic::Runaway { .. } => ThermalCheck {
                peak_winding_c: f64::INFINITY,
                limit_c,
                margin_k: f64::NEG_INFINITY,
                passed: false,
                runaway: true,
            },
        })
    }
}

fn check_segments(segments: &[LoadSegment]) -> Result<(), ThermalError> {
    let mut total = 0.0;
    for (i, s) in segments.iter().enumerate() {
        // Every design's thermal check runs this: the segment is named only on failure.
        let of = |e: valid::InvalidValue| e.of(&format!("segment {i}"));
        valid::non_negative("duration_s", s.duration_s).map_err(of)?;
        valid::finite("torque_nm", s.torque_nm).map_err(of)?;
        valid::finite("speed_rad_s", s.speed_rad_s).map_err(of)?;
        total += s.duration_s;
    }
    if total > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            "total cycle duration_s",
            total,
            "a positive total duration",
        ))
    }
}

/// One segment's transition, computed once for the cycle map and the run.
struct Step {
    system: Segment,
    h: f64,
    phi: Matrix2<f64>,
    gam: Vector2<f64>,
}

/// The cycle's affine map x ↦ Φ·x + Γ, the composition of `steps`.
fn cycle_map(steps: &[Step]) -> (Matrix2<f64>, Vector2<f64>) {
    let mut phi_c = Matrix2::identity();
    let mut gam_c = Vector2::zeros();
    for st in steps {
        phi_c = st.phi * phi_c;
        gam_c = st.phi * gam_c + st.gam;
    }
    (phi_c, gam_c)
}

/// Largest |λ| of a 2×2 matrix.
fn spectral_radius(m: &Matrix2<f64>) -> f64 {
    let tr = m.trace();
    let det = m.determinant();
    let disc = tr * tr / 4.0 - det;
    if disc >= 0.0 {
        let r = disc.sqrt();
        (tr / 2.0 + r).abs().max((tr / 2.0 - r).abs())
    } else {
        det.abs().sqrt()
    }
}

/// Highest winding rise within one segment of length `h` from `x0`: (time, rise).
///
/// The winding rise is c₀ + c₁e^{λ₁t} + c₂e^{λ₂t} (A has real eigenvalues: it is similar to a
/// symmetric matrix), so its derivative has at most one zero; an interior maximum exists iff
/// the derivative is > 0 at the start and < 0 at the end, and is then found by Brent's method.
fn segment_peak(
    system: &Segment,
    x0: &Vector2<f64>,
    x_end: &Vector2<f64>,
    h: f64,
) -> Result<(f64, f64), ThermalError> {
    let slope = |t: f64| system.slope(&system.state(x0, t))[0];
    let (d0, d1) = (system.slope(x0)[0], system.slope(x_end)[0]);
    let mut best = if x0[0] >= x_end[0] {
        (0.0, x0[0])
    } else {
        (h, x_end[0])
    };
    if d0 > 0.0 && d1 < 0.0 {
        let t = scalar::find_root(&slope, 0.0, h, 1e-12)?;
        let w = system.state(x0, t)[0];
        if w > best.1 {
            best = (t, w);
        }
    }
    Ok(best)
}

crate::valid::into_invalid_variant!(ThermalError);

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ThermalModel {
        ThermalModel::new(
            ThermalParams {
                c_winding_j_per_k: 2000.0,
                c_housing_j_per_k: 10_000.0,
                g_wh_w_per_k: 20.0,
                g_hs_w_per_k: 40.0,
                sink_temp_c: 50.0,
                limit_c: 120.0,
            },
            LossModel {
                k_cu_w_per_nm2: 0.02,
                cu_alpha_per_k: 0.00393,
                k_lin_w_s: 0.5,
                k_eddy_w_s2: 1e-3,
                k_wind_w_s3: 0.0,
                k_inv_w_per_nm: 0.0,
                p_inv0_w: 0.0,
                field_weakening: None,
            },
        )
        .unwrap()
    }

    #[test]
    fn zoh_of_zero_time_is_identity() {
        let m = model();
        let (phi, gam) = m.segment(100.0, 300.0).transition(0.0);
        assert!((phi - Matrix2::identity()).norm() < 1e-15 && gam.norm() < 1e-15);
    }

    #[test]
    fn zoh_composes() {
        // Φ(2h) = Φ(h)², Γ(2h) = Φ(h)Γ(h) + Γ(h).
        let m = model();
        let s = m.segment(150.0, 300.0);
        let (p1, g1) = s.transition(37.0);
        let (p2, g2) = s.transition(74.0);
        assert!((p2 - p1 * p1).norm() < 1e-13);
        assert!((g2 - (p1 * g1 + g1)).norm() < 1e-10 * g2.norm());
    }

    #[test]
    fn interior_peak_is_found() {
        // Hot housing, cool winding, no load: the winding first warms from the housing, then
        // both cool; the peak lies inside the segment and above both ends.
        let m = model();
        let start = NodeTemps {
            winding_c: 60.0,
            housing_c: 110.0,
        };
        let run = m
            .simulate(&[LoadSegment::new(2000.0, 0.0, 0.0)], start, true, 200)
            .unwrap();
        let sampled = run
            .samples
            .iter()
            .map(|s| s.winding_c)
            .fold(f64::MIN, f64::max);
        assert!(run.peak_time_s > 0.0 && run.peak_time_s < 2000.0);
        assert!(run.peak_winding_c >= sampled - 1e-12 && run.peak_winding_c - sampled < 0.05);
        assert!(run.peak_winding_c > 60.0 && run.peak_winding_c > run.end.winding_c);
    }

    #[test]
    fn equal_adjacent_segments_are_one() {
        // A cycle binned into 5 s windows of the same load is the cycle of its merged
        // segments; a trace keeps every segment's samples.
        let m = model();
        let split: Vec<_> = (0..40)
            .map(|_| LoadSegment::new(5.0, 120.0, 300.0))
            .chain((0..10).map(|_| LoadSegment::new(5.0, 20.0, 100.0)))
            .collect();
        let whole = [
            LoadSegment::new(200.0, 120.0, 300.0),
            LoadSegment::new(50.0, 20.0, 100.0),
        ];
        let (c1, c2) = (
            m.check_cycle(&split).unwrap(),
            m.check_cycle(&whole).unwrap(),
        );
        assert!(
            (c1.peak_winding_c - c2.peak_winding_c).abs() < 1e-9,
            "{c1:?} {c2:?}"
        );
        let trace = m.simulate(&split, m.cold(), true, 0).unwrap();
        assert_eq!(trace.samples.len(), 51);
        let once = m.simulate(&whole, m.cold(), false, 0).unwrap();
        assert!((trace.end.winding_c - once.end.winding_c).abs() < 1e-9);
    }

    #[test]
    fn bad_segments_are_errors() {
        let m = model();
        assert!(m.check_cycle(&[]).is_err());
        assert!(m.check_cycle(&[LoadSegment::new(-1.0, 1.0, 1.0)]).is_err());
        assert!(
            m.check_cycle(&[LoadSegment::new(1.0, f64::NAN, 1.0)])
                .is_err()
        );
        assert!(m.check_cycle(&[LoadSegment::new(0.0, 1.0, 1.0)]).is_err());
        assert!(m.propagate(m.cold(), 1.0, 1.0, -1.0).is_err());
    }

    #[test]
    fn runaway_is_a_verdict() {
        // k·α·T² > G: the winding heats faster with temperature than it can shed heat.
        let m = model();
        let t = (3.0_f64 * 20.0 / (0.02 * 0.00393)).sqrt();
        let c = m.check_cycle(&[LoadSegment::new(100.0, t, 0.0)]).unwrap();
        assert!(c.runaway && !c.passed);
        assert!(m.steady_state(t, 0.0).unwrap().is_none());
    }
}
