//! SVG figures: every figure of the paper (Figs. 1–9) and the design plots (Pareto front,
//! operating points on a motor's envelope, winding temperature), drawn with plotters (the
//! Pareto front by hand, [`pareto_figure`], so that its parts carry classes).
//!
//! Two layers:
//! - **plot functions** (`*_svg`) take plain data (slices of `(x, y)` points, names, limits)
//!   and return an SVG document as a `String`; they do no I/O and no physics;
//! - **figure builders** in [`figures`] compute the paper's data from the library
//!   ([`crate::traction`], [`crate::fan`], [`crate::sim`], [`crate::hydraulic`]) and return a
//!   [`Figure`].
//!
//! One style for all ([`style`]): 800 × 500 px, a title naming the paper figure, axis labels
//! with units, a legend. Line series longer than [`style::MAX_LINE_POINTS`] are thinned by
//! [`decimate_min_max`] (per pixel column, keeping the minimum and maximum), so a 200 000-row
//! trace draws as at most 4000 points and its peaks stay.
//!
//! *Errors.* Empty or non-finite data and impossible ranges give a [`PlotError`]; nothing
//! panics and nothing is printed. The output layer (`output::pictures`) writes the files.

mod chart;
mod decimate;
mod design;
mod fan;
pub mod figures;
mod hydraulic;
mod map;
mod pareto;
pub mod style;
mod traction;

pub use decimate::decimate_min_max;
pub use design::{EnvelopePoints, envelope_points_svg, winding_temperature_svg};
pub use fan::{
    FanCurveModel, fan_characteristics_svg, fan_speed_response_svg, fan_torque_curves_svg,
    fan_torque_response_svg,
};
pub use figures::Figure;
pub use hydraulic::{HydraulicPowers, hydraulic_powers_svg};
pub use map::map_fit_svg;
pub use pareto::{ObjectiveAxis, pareto_figure};
pub use traction::{
    RouteTrace, TractionTrace, gradeability_svg, required_torque_svg, route_svg,
    traction_speed_svg, traction_torque_svg,
};

/// Why a figure could not be drawn or written.
#[derive(Debug, Clone, thiserror::Error)]
pub enum PlotError {
    /// A series or input that must have data has none.
    #[error("nothing to plot: {what} is empty")]
    Empty {
        /// What was empty.
        what: String,
    },
    /// A value is NaN or infinite.
    #[error("cannot plot {what}: value {value} at index {index} is not finite")]
    NonFinite {
        /// Which series or input.
        what: String,
        /// Index of the point in its series.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// An input is inconsistent (unequal column lengths, an empty range, …).
    #[error("cannot plot {what}: {reason}")]
    Invalid {
        /// Which input.
        what: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The library computing a figure's data failed.
    #[error("computing the data of {figure} failed: {message}")]
    Data {
        /// Figure id.
        figure: String,
        /// The library's error.
        message: String,
    },
    /// plotters failed while drawing.
    #[error("drawing the figure failed: {0}")]
    Render(String),
}

/// A curve with a legend name: points `(x, y)` in the units of the axes it is drawn on.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend entry.
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
}

impl Curve {
    /// A curve named `name` through `points`.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            name: name.into(),
            points,
        }
    }
}

/// A labelled point drawn over a figure (e.g. a gradeability limit, a chosen design).
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// x, in the axis unit.
    pub x: f64,
    /// y, in the axis unit.
    pub y: f64,
    /// Label text (escaped by the SVG writer).
    pub label: String,
}

/// A motor's rated torques for a torque–speed plot, N·m.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueRatings {
    /// Motor name for the legend.
    pub motor: String,
    /// Continuous (S1) torque, N·m.
    pub cont_torque_nm: f64,
    /// Peak torque, N·m.
    pub peak_torque_nm: f64,
}
