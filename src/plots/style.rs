//! The one plot style of every figure: size, fonts, colours, margins.

use plotters::style::RGBColor;

/// Width of every figure, px.
pub const WIDTH_PX: u32 = 800;
/// Height of every figure, px.
pub const HEIGHT_PX: u32 = 500;
/// Font family (generic, so any viewer has it).
pub const FONT: &str = "sans-serif";
/// Title font size, px.
pub const TITLE_PX: u32 = 20;
/// Subtitle font size, px.
pub const SUBTITLE_PX: u32 = 13;
/// Axis-description font size, px.
pub const AXIS_LABEL_PX: u32 = 15;
/// Tick-label font size, px.
pub const TICK_PX: u32 = 12;
/// Legend font size, px.
pub const LEGEND_PX: u32 = 13;
/// Annotation font size, px.
pub const NOTE_PX: u32 = 12;
/// Outer margin, px.
pub const MARGIN_PX: u32 = 12;
/// Height of the x tick-label and description area, px.
pub const X_LABEL_AREA_PX: u32 = 48;
/// Width of the y tick-label and description area, px.
pub const Y_LABEL_AREA_PX: u32 = 64;
/// Line width of data series, px.
pub const LINE_PX: u32 = 2;
/// Most points drawn per line series; longer series are decimated
/// ([`super::decimate_min_max`]) so that peaks survive.
pub const MAX_LINE_POINTS: usize = 4000;
/// Most markers drawn in a scatter before it becomes a density plot.
pub const MAX_SCATTER_POINTS: usize = 5000;

/// Series colours, in order of use (a colour-blind-friendly qualitative palette).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermilion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(120, 120, 120), // grey
    RGBColor(0, 0, 0),       // black
];

/// Colour of limits and ratings (continuous, peak, temperature limit).
pub const LIMIT: RGBColor = RGBColor(200, 30, 30);
/// Colour of secondary context (road grade, background points).
pub const CONTEXT: RGBColor = RGBColor(150, 150, 150);
/// Colour of shaded bands (damper open).
pub const BAND: RGBColor = RGBColor(255, 200, 80);
/// Subtitle text colour.
pub const SUBTLE_TEXT: RGBColor = RGBColor(90, 90, 90);
/// Major grid line colour.
pub const GRID: RGBColor = RGBColor(215, 215, 215);
/// Minor grid line colour.
pub const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);

/// The `i`-th palette colour (wrapping).
pub fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}
