//! Figure builders: compute each paper figure's data from the library and draw it.
//!
//! Each builder returns a [`Figure`] (`id` such as `"fig1"`, the title, the SVG). Library
//! errors come back as [`PlotError::Data`] naming the figure.

use super::design::{EnvelopePoints, envelope_points_svg, winding_temperature_svg};
use super::fan::{
    FanCurveModel, fan_characteristics_svg, fan_speed_response_svg, fan_torque_curves_svg,
    fan_torque_response_svg, load_curve,
};
use super::hydraulic::{HydraulicPowers, hydraulic_powers_svg};
use super::traction::{
    TractionTrace, gradeability_svg, required_torque_svg, traction_speed_svg, traction_torque_svg,
};
use super::{Curve, Mark, PlotError, TorqueRatings};
use crate::catalog::Motor;
use crate::envelope::Envelope;
use crate::fan::FanLoad;
use crate::hydraulic::{self, ConsumerLoad, HydraulicScenario, Selection};
use crate::sim::FanRun;
use crate::traction::{self, Gearbox, Vehicle};
use crate::units::{kmh_to_m_s, m_s_to_kmh, rad_s_to_rpm, rpm_to_rad_s, w_to_kw};

/// One drawn figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Short id, e.g. `"fig1"`, `"pareto"` (used as an HTML anchor).
    pub id: String,
    /// Title, e.g. "Fig. 1 — Sweeper gradeability".
    pub title: String,
    /// The SVG document.
    pub svg: String,
}

impl Figure {
    pub(crate) fn new(id: &str, title: &str, svg: String) -> Figure {
        Figure {
            id: id.to_owned(),
            title: title.to_owned(),
            svg,
        }
    }
}

fn data_err(figure: &str) -> impl Fn(crate::PhysicsError) -> PlotError + '_ {
    move |e| PlotError::Data {
        figure: figure.to_owned(),
        message: e.to_string(),
    }
}

fn ratings(motor: &Motor) -> TorqueRatings {
    TorqueRatings {
        motor: motor.model.clone(),
        cont_torque_nm: motor.cont_torque_nm,
        peak_torque_nm: motor.peak_torque_nm,
    }
}

/// Highest grade drawn in Fig. 1, %.
const FIG1_MAX_GRADE_PCT: f64 = 40.0;

/// Fig. 1: required motor torque against grade (0–40 %) at `speed_kmh`, with the motor's
/// continuous and peak torque and the grades it climbs with each (eq. 3).
pub fn fig1(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    motor: Option<&Motor>,
    speed_kmh: f64,
) -> Result<Figure, PlotError> {
    let err = data_err("fig1");
    let v = kmh_to_m_s(speed_kmh);
    let pts: Vec<(f64, f64)> =
        traction::torque_vs_grade(vehicle, gearbox, v, FIG1_MAX_GRADE_PCT, 0.5)
            .map_err(&err)?
            .into_iter()
            .map(|p| (p.grade_pct, p.torque_nm))
            .collect();
    let mut marks = Vec::new();
    if let Some(m) = motor {
        for (what, t) in [("continuous", m.cont_torque_nm), ("peak", m.peak_torque_nm)] {
            // A torque beyond every grade is not drawable; skip its mark.
            if let Ok(g) = traction::gradeability_pct(vehicle, gearbox, t, v)
                && g.is_finite()
                && g <= FIG1_MAX_GRADE_PCT
            {
                marks.push(Mark {
                    x: g,
                    y: t,
                    label: format!("{g:.1} % {what}"),
                });
            }
        }
    }
    let r = motor.map(ratings);
    let svg = gradeability_svg(&pts, speed_kmh, r.as_ref(), &marks)?;
    Ok(Figure::new("fig1", "Fig. 1 — Sweeper gradeability", svg))
}

/// A motor envelope referred to vehicle speed through the gearbox, `(km/h, N·m)`, up to
/// `max_kmh` or the motor's maximum speed.
fn envelope_vs_vehicle_speed(
    env: &Envelope,
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    max_kmh: f64,
) -> Vec<(f64, f64)> {
    const N: usize = 200;
    let to_kmh = |w: f64| m_s_to_kmh(w * vehicle.wheel_radius_m / gearbox.ratio);
    let top = to_kmh(env.max_speed_rad_s).min(max_kmh);
    let mut pts: Vec<(f64, f64)> = (0..=N)
        .map(|i| {
            let kmh = top * i as f64 / N as f64;
            let w = kmh_to_m_s(kmh) * gearbox.ratio / vehicle.wheel_radius_m;
            (kmh, env.torque_at(w))
        })
        .collect();
    let corner = to_kmh(env.corner_speed_rad_s);
    if corner < top {
        pts.push((corner, env.torque_nm));
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    pts
}

/// Fig. 2: required motor torque against vehicle speed `0 … max_speed_kmh` at `accel_m_s2`,
/// one curve per grade in `grades_pct`, with the motor's envelopes (rotor inertia included).
pub fn fig2(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    motor: Option<&Motor>,
    grades_pct: &[f64],
    accel_m_s2: f64,
    max_speed_kmh: f64,
) -> Result<Figure, PlotError> {
    let err = data_err("fig2");
    let inertia = motor.map_or(0.0, |m| m.rotor_inertia_kgm2);
    let curves: Vec<Curve> = traction::torque_vs_speed(
        vehicle,
        gearbox,
        inertia,
        grades_pct,
        accel_m_s2,
        max_speed_kmh,
        0.5,
    )
    .map_err(&err)?
    .into_iter()
    .map(|c| {
        Curve::new(
            format!("{:.0} % grade", c.grade_pct),
            c.points
                .iter()
                .map(|p| (p.speed_kmh, p.torque_nm))
                .collect(),
        )
    })
    .collect();
    let envelopes = match motor {
        Some(m) => vec![
            Curve::new(
                format!("{} continuous", m.model),
                envelope_vs_vehicle_speed(
                    &m.continuous_envelope(),
                    vehicle,
                    gearbox,
                    max_speed_kmh,
                ),
            ),
            Curve::new(
                format!("{} peak", m.model),
                envelope_vs_vehicle_speed(&m.peak_envelope(), vehicle, gearbox, max_speed_kmh),
            ),
        ],
        None => Vec::new(),
    };
    let svg = required_torque_svg(&curves, accel_m_s2, &envelopes)?;
    Ok(Figure::new("fig2", "Fig. 2 — Required motor torque", svg))
}

/// Figs. 3 and 4 from a traction mission trace, with the motor's ratings on Fig. 4.
pub fn fig3_4(trace: &TractionTrace, motor: Option<&Motor>) -> Result<(Figure, Figure), PlotError> {
    let r = motor.map(ratings);
    Ok((
        Figure::new(
            "fig3",
            "Fig. 3 — Sweeper speed response",
            traction_speed_svg(trace)?,
        ),
        Figure::new(
            "fig4",
            "Fig. 4 — Motor torque response",
            traction_torque_svg(trace, r.as_ref())?,
        ),
    ))
}

/// Figs. 5 and 6 for the fan of `load` rated at `rated_speed_rpm`: the illustrative
/// characteristic curves ([`FanCurveModel::illustrative`], matched to the shaft power
/// `k₁·ω_r³` and the damped fraction `k₂/k₁`) at 70, 85 and 100 % of the rated speed, and
/// the load torque curves with the motor's envelopes.
pub fn fig5_6(
    load: &FanLoad,
    rated_speed_rpm: f64,
    motor: Option<&Motor>,
) -> Result<(Figure, Figure), PlotError> {
    load.validate().map_err(data_err("fig5"))?;
    let w_r = rpm_to_rad_s(rated_speed_rpm);
    let power_w = load.k_open * w_r.powi(3);
    let model = FanCurveModel::illustrative(power_w, rated_speed_rpm, load.k_damped / load.k_open)?;
    let speeds: Vec<f64> = [0.7, 0.85, 1.0]
        .iter()
        .map(|f| f * rated_speed_rpm)
        .collect();
    let fig5 = fan_characteristics_svg(&model, &speeds)?;

    let max_rpm = motor.map_or(1.2 * rated_speed_rpm, |m| {
        rad_s_to_rpm(m.max_speed_rad_s).max(1.05 * rated_speed_rpm)
    });
    let k_fmt = |k: f64| format!("{:.2}·10⁻⁴ N·m·s²/rad²", k * 1e4);
    let load_curves = vec![
        Curve::new(
            format!("undamped k₁ = {}", k_fmt(load.k_open)),
            load_curve(load.k_open, max_rpm),
        ),
        Curve::new(
            format!("damped k₂ = {}", k_fmt(load.k_damped)),
            load_curve(load.k_damped, max_rpm),
        ),
    ];
    let mut motor_curves = Vec::new();
    if let Some(m) = motor {
        for (what, env) in [
            ("continuous", m.continuous_envelope()),
            ("peak", m.peak_envelope()),
        ] {
            let mut pts: Vec<(f64, f64)> = (0..=200)
                .map(|i| {
                    let n = max_rpm * i as f64 / 200.0;
                    (n, env.torque_at(rpm_to_rad_s(n)))
                })
                .collect();
            let corner = rad_s_to_rpm(env.corner_speed_rad_s);
            if corner < max_rpm {
                pts.push((corner, env.torque_nm));
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
            motor_curves.push(Curve::new(format!("{} {what}", m.model), pts));
        }
    }
    let t_rated = crate::fan::load_torque_nm(load.k_open, w_r);
    let marks = vec![Mark {
        x: rated_speed_rpm,
        y: t_rated,
        label: format!(
            "{:.1} N·m, {:.1} kW at {rated_speed_rpm:.0} min⁻¹",
            t_rated,
            w_to_kw(power_w)
        ),
    }];
    let fig6 = fan_torque_curves_svg(&load_curves, &motor_curves, &marks)?;
    Ok((
        Figure::new("fig5", "Fig. 5 — Characteristic curves", fig5),
        Figure::new("fig6", "Fig. 6 — Torque (load) curves", fig6),
    ))
}

/// Figs. 7 and 8 from a fan run kept with `keep_trace: true`.
pub fn fig7_8(run: &FanRun) -> Result<(Figure, Figure), PlotError> {
    let rows = run.trace.as_deref().ok_or_else(|| PlotError::Invalid {
        what: "fan run".into(),
        reason: "it has no trace (run it with FanRunOptions { keep_trace: true, .. })".into(),
    })?;
    Ok((
        Figure::new(
            "fig7",
            "Fig. 7 — Speed response",
            fan_speed_response_svg(rows)?,
        ),
        Figure::new(
            "fig8",
            "Fig. 8 — Torque response",
            fan_torque_response_svg(rows)?,
        ),
    ))
}

/// Fig. 9: the intermittent consumers' power over the cycle and their sum, zoomed to the
/// interval with pulses; the subtitle gives P_RMS,I (eq. 12) and the peak of the sum.
pub fn fig9(scenario: &HydraulicScenario) -> Result<Figure, PlotError> {
    let err = data_err("fig9");
    let sizing = hydraulic::size(scenario).map_err(&err)?;
    let mut consumers = Vec::new();
    let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in &scenario.consumers {
        if let ConsumerLoad::Intermittent { pulses } = &c.load {
            for p in pulses {
                t0 = t0.min(p.start_s);
                t1 = t1.max(p.end_s());
            }
            consumers.push((
                c.name.clone(),
                hydraulic::consumer_segments(c, scenario.period_s).map_err(&err)?,
            ));
        }
    }
    if consumers.is_empty() {
        return Err(PlotError::Empty {
            what: "intermittent hydraulic consumers".into(),
        });
    }
    let total = hydraulic::summed_profile(scenario, Selection::Intermittent).map_err(&err)?;
    let window_s = if t1 > t0 {
        let pad = 0.25 * (t1 - t0);
        Some(((t0 - pad).max(0.0), (t1 + pad).min(scenario.period_s)))
    } else {
        None
    };
    let data = HydraulicPowers {
        consumers,
        total: Some(("sum of intermittent drives".into(), total)),
        window_s,
        subtitle: format!(
            "P_RMS,I = {:.2} kW (eq. 12), peak of the sum P_MAX,I = {:.2} kW; {:.0}–{:.0} s of the {:.0} s cycle (zero elsewhere)",
            w_to_kw(sizing.p_rms_intermittent_w),
            w_to_kw(sizing.p_peak_intermittent_w),
            window_s.map_or(0.0, |w| w.0),
            window_s.map_or(scenario.period_s, |w| w.1),
            scenario.period_s
        ),
    };
    Ok(Figure::new(
        "fig9",
        "Fig. 9 — Peak powers of intermittent hydraulic drives",
        hydraulic_powers_svg(&data)?,
    ))
}

/// A motor's operating-point figure ([`envelope_points_svg`]); `id` such as
/// `"envelope-traction"`.
pub fn operating_points(id: &str, data: &EnvelopePoints) -> Result<Figure, PlotError> {
    Ok(Figure::new(
        id,
        &format!(
            "{} — {}: operating points on the envelope",
            data.drive, data.motor
        ),
        envelope_points_svg(data)?,
    ))
}

/// A motor's winding-temperature figure ([`winding_temperature_svg`]).
pub fn winding_temperature(
    id: &str,
    motor: &str,
    points: &[(f64, f64)],
    limit_c: f64,
) -> Result<Figure, PlotError> {
    Ok(Figure::new(
        id,
        &format!("Winding temperature — {motor}"),
        winding_temperature_svg(motor, points, limit_c)?,
    ))
}
