//! The Pareto figure: the front of the drive sets as a picture an engineer reads.
//!
//! A pure function of generic data ([`pareto_figure`]): the chosen objectives (2 or 3, each a
//! name and a unit), the front's objective vectors in rank order and the feasible sets'
//! vectors. Two objectives give one panel, three a matrix of the three pairwise panels. In
//! each panel the feasible sets are a density behind (a binned 2-D histogram with graded
//! fill), the front a polyline through its sets sorted by the x objective, and each front set
//! a marker numbered by its rank, the number in a box placed so that no two boxes overlap
//! (nearest free place, with a leader line when it is not beside its marker).
//!
//! The SVG is written by hand so that its parts carry stable classes for the report's browser
//! test: `path.pareto-front`, `circle.front-marker[data-rank]`, `g.front-label[data-rank]`,
//! `g.feasible-density`.

use std::fmt::Write as _;

use super::PlotError;
use super::figures::Figure;

/// One objective of the front: what it is and its unit, e.g. "set mass" and "kg".
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjectiveAxis {
    /// What is minimised, e.g. "motor mass".
    pub label: String,
    /// Its unit, typeset, e.g. "kg".
    pub unit: String,
}

impl ObjectiveAxis {
    /// An axis named `label` in `unit`.
    pub fn new(label: &str, unit: &str) -> ObjectiveAxis {
        ObjectiveAxis {
            label: label.to_owned(),
            unit: unit.to_owned(),
        }
    }

    /// The axis description, "label [unit]".
    pub fn description(&self) -> String {
        format!("{} [{}]", self.label, self.unit)
    }
}

/// Font size of the rank numbers, px.
const LABEL_PX: f64 = 11.0;
/// Height of a rank number's box, px.
const LABEL_H: f64 = 15.0;
/// Free space kept between two boxes, px.
const LABEL_GAP: f64 = 2.0;
/// Radius of a front marker, px.
const MARKER_R: f64 = 4.0;
/// Density cells of a panel (x, y).
const CELLS: (usize, usize) = (48, 30);

/// A panel: its plot area in px and the objectives on its axes.
#[derive(Debug, Clone, Copy)]
struct Panel {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    /// Objective on x.
    xi: usize,
    /// Objective on y.
    yi: usize,
    /// Value range of x.
    xr: (f64, f64),
    /// Value range of y.
    yr: (f64, f64),
}

impl Panel {
    fn px(&self, v: f64) -> f64 {
        self.left + (v - self.xr.0) / (self.xr.1 - self.xr.0) * self.width
    }

    fn py(&self, v: f64) -> f64 {
        self.top + self.height - (v - self.yr.0) / (self.yr.1 - self.yr.0) * self.height
    }

    /// A point's position in px.
    fn at(&self, p: &[f64]) -> (f64, f64) {
        (self.px(p[self.xi]), self.py(p[self.yi]))
    }
}

/// An axis-aligned box in px.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Rect {
    fn overlaps(&self, o: &Rect, gap: f64) -> bool {
        self.x0 < o.x1 + gap && o.x0 < self.x1 + gap && self.y0 < o.y1 + gap && o.y0 < self.y1 + gap
    }

    fn inside(&self, p: &Panel) -> bool {
        self.x0 >= p.left
            && self.y0 >= p.top
            && self.x1 <= p.left + p.width
            && self.y1 <= p.top + p.height
    }

    fn centre(&self) -> (f64, f64) {
        (0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))
    }
}

/// XML-escapes text for element content and attribute values.
fn esc(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

/// The Pareto figure (id `pareto`) of `front` (objective vectors in rank order, numbered
/// 1…n) over the `feasible` sets (same dimension) on `axes` (2 or 3 objectives).
pub fn pareto_figure(
    axes: &[ObjectiveAxis],
    front: &[Vec<f64>],
    feasible: &[Vec<f64>],
) -> Result<Figure, PlotError> {
    check_input(axes, front, feasible)?;
    let names: Vec<&str> = axes.iter().map(|a| a.label.as_str()).collect();
    let title = match names.as_slice() {
        [a, b] => format!("Pareto front — {a} against {b}"),
        _ => format!("Pareto front — {}", names.join(", ")),
    };
    let (w, h, mut panels) = layout(axes.len());
    for p in &mut panels {
        p.xr = range_of(front, feasible, p.xi);
        p.yr = range_of(front, feasible, p.yi);
    }
    let mut o = String::with_capacity(64 * 1024);
    let _ = write!(
        o,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" class=\"pareto-figure\">\n\
         <rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n\
         <text x=\"16\" y=\"26\" font-size=\"19\" font-weight=\"bold\">{}</text>\n\
         <text x=\"16\" y=\"46\" font-size=\"13\" fill=\"#5a5a5a\">{}</text>\n",
        esc(&title),
        esc(&format!(
            "{} sets on the front, numbered by rank (the table beside); {} feasible sets as density",
            front.len(),
            feasible.len()
        ))
    );
    for p in &panels {
        panel(&mut o, p, axes, front, feasible);
    }
    legend(&mut o, w, axes.len());
    o.push_str("</svg>\n");
    Ok(Figure::new("pareto", &title, o))
}

/// 2 or 3 axes, a non-empty front, and vectors of the axes' dimension with finite values.
fn check_input(
    axes: &[ObjectiveAxis],
    front: &[Vec<f64>],
    feasible: &[Vec<f64>],
) -> Result<(), PlotError> {
    if !(2..=3).contains(&axes.len()) {
        return Err(PlotError::Invalid {
            what: "Pareto objectives".into(),
            reason: format!("{} objectives given, 2 or 3 are drawn", axes.len()),
        });
    }
    if front.is_empty() {
        return Err(PlotError::Empty {
            what: "Pareto front".into(),
        });
    }
    for (what, set) in [("Pareto front", front), ("feasible sets", feasible)] {
        for (index, v) in set.iter().enumerate() {
            if v.len() != axes.len() {
                return Err(PlotError::Invalid {
                    what: what.into(),
                    reason: format!(
                        "set {index} has {} values for {} objectives",
                        v.len(),
                        axes.len()
                    ),
                });
            }
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(PlotError::NonFinite {
                    what: what.into(),
                    index,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// The figure size and its panels: one for 2 objectives, the lower triangle of a 2 × 2
/// matrix for 3 (x: objective of the column, y: objective of the row + 1).
fn layout(n: usize) -> (f64, f64, Vec<Panel>) {
    let blank = |left, top, width, height, xi, yi| Panel {
        left,
        top,
        width,
        height,
        xi,
        yi,
        xr: (0.0, 1.0),
        yr: (0.0, 1.0),
    };
    if n == 2 {
        return (800.0, 540.0, vec![blank(84.0, 84.0, 690.0, 390.0, 0, 1)]);
    }
    let (w, h) = (380.0, 300.0);
    (
        900.0,
        860.0,
        vec![
            blank(84.0, 84.0, w, h, 0, 1),
            blank(84.0, 84.0 + h + 80.0, w, h, 0, 2),
            blank(84.0 + w + 84.0, 84.0 + h + 80.0, w, h, 1, 2),
        ],
    )
}

/// The value range of objective `i` over every set, padded by 6 %.
fn range_of(front: &[Vec<f64>], feasible: &[Vec<f64>], i: usize) -> (f64, f64) {
    let (lo, hi) = front
        .iter()
        .chain(feasible)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v[i]), h.max(v[i]))
        });
    let span = hi - lo;
    if span <= 1e-12 * hi.abs().max(1.0) {
        let d = (0.05 * hi.abs()).max(1e-3);
        return (lo - d, hi + d);
    }
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// Ticks of a 1-2-5 step inside `r` (about six), with the decimals their labels need.
fn ticks(r: (f64, f64)) -> (Vec<f64>, usize) {
    let raw = (r.1 - r.0) / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let first = (r.0 / step).ceil() as i64;
    let last = (r.1 / step).floor() as i64;
    let values = (first..=last).map(|k| k as f64 * step).collect();
    (values, decimals)
}

/// One panel: frame, grid, ticks and axis names, the density, the front and its labels.
fn panel(o: &mut String, p: &Panel, axes: &[ObjectiveAxis], front: &[Vec<f64>], fe: &[Vec<f64>]) {
    let _ = writeln!(
        o,
        "<g class=\"pareto-panel\" data-x=\"{}\" data-y=\"{}\">",
        p.xi, p.yi
    );
    grid(o, p, axes);
    density(o, p, fe);
    front_path(o, p, front);
    labels(o, p, front);
    o.push_str("</g>\n");
}

/// The frame, grid lines, tick labels and the axis descriptions.
fn grid(o: &mut String, p: &Panel, axes: &[ObjectiveAxis]) {
    let (right, bottom) = (p.left + p.width, p.top + p.height);
    let (xt, xd) = ticks(p.xr);
    for v in xt {
        let x = p.px(v);
        let _ = writeln!(
            o,
            "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{bottom:.1}\" stroke=\"#e3e3e3\"/>\
             <text x=\"{x:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{v:.xd$}</text>",
            p.top,
            bottom + 16.0
        );
    }
    let (yt, yd) = ticks(p.yr);
    for v in yt {
        let y = p.py(v);
        let _ = writeln!(
            o,
            "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{right:.1}\" y2=\"{y:.1}\" stroke=\"#e3e3e3\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"end\">{v:.yd$}</text>",
            p.left,
            p.left - 6.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        o,
        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#555\"/>\n\
         <text class=\"axis-x\" x=\"{:.1}\" y=\"{:.1}\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n\
         <text class=\"axis-y\" transform=\"translate({:.1},{:.1}) rotate(-90)\" font-size=\"14\" \
         text-anchor=\"middle\">{}</text>",
        p.left,
        p.top,
        p.width,
        p.height,
        p.left + 0.5 * p.width,
        bottom + 38.0,
        esc(&axes[p.xi].description()),
        p.left - 58.0,
        p.top + 0.5 * p.height,
        esc(&axes[p.yi].description())
    );
}

/// The feasible sets as a 2-D histogram over the panel, log-graded fill.
fn density(o: &mut String, p: &Panel, fe: &[Vec<f64>]) {
    let (nx, ny) = CELLS;
    let mut counts = vec![0u32; nx * ny];
    for v in fe {
        let (x, y) = p.at(v);
        let i = ((x - p.left) / p.width * nx as f64).floor();
        let j = ((y - p.top) / p.height * ny as f64).floor();
        if i >= 0.0 && j >= 0.0 && (i as usize) < nx && (j as usize) < ny {
            counts[j as usize * nx + i as usize] += 1;
        }
    }
    let max = f64::from(counts.iter().copied().max().unwrap_or(0).max(1));
    let (cw, ch) = (p.width / nx as f64, p.height / ny as f64);
    o.push_str("<g class=\"feasible-density\" fill=\"#5b6b7f\">\n");
    for (k, &c) in counts.iter().enumerate().filter(|(_, c)| **c > 0) {
        let share = (1.0 + f64::from(c)).ln() / (1.0 + max).ln();
        let _ = writeln!(
            o,
            "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{cw:.2}\" height=\"{ch:.2}\" fill-opacity=\"{:.3}\"/>",
            p.left + (k % nx) as f64 * cw,
            p.top + (k / nx) as f64 * ch,
            0.10 + 0.55 * share
        );
    }
    o.push_str("</g>\n");
}

/// The front as a path sorted by the x objective, and a marker per set.
fn front_path(o: &mut String, p: &Panel, front: &[Vec<f64>]) {
    let mut pts: Vec<(f64, f64)> = front.iter().map(|v| p.at(v)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let d: Vec<String> = pts
        .iter()
        .enumerate()
        .map(|(k, (x, y))| format!("{}{x:.2},{y:.2}", if k == 0 { 'M' } else { 'L' }))
        .collect();
    let _ = writeln!(
        o,
        "<path class=\"pareto-front\" d=\"{}\" fill=\"none\" stroke=\"#d55e00\" stroke-width=\"2\"/>",
        d.join(" ")
    );
    for (k, v) in front.iter().enumerate() {
        let (x, y) = p.at(v);
        let _ = writeln!(
            o,
            "<circle class=\"front-marker\" data-rank=\"{}\" cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{MARKER_R}\" \
             fill=\"#d55e00\" stroke=\"white\" stroke-width=\"1\"/>",
            k + 1
        );
    }
}

/// The rank numbers in boxes, placed without overlap, with leader lines where they are not
/// beside their markers.
fn labels(o: &mut String, p: &Panel, front: &[Vec<f64>]) {
    let markers: Vec<(f64, f64)> = front.iter().map(|v| p.at(v)).collect();
    let boxes = place_labels(p, &markers);
    for (k, (b, m)) in boxes.iter().zip(&markers).enumerate() {
        let Some(b) = b else { continue };
        let (cx, cy) = b.centre();
        if (cx - m.0).hypot(cy - m.1) > 22.0 {
            let _ = writeln!(
                o,
                "<line class=\"front-leader\" x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{cx:.2}\" y2=\"{cy:.2}\" \
                 stroke=\"#8a8a8a\" stroke-width=\"0.8\"/>",
                m.0, m.1
            );
        }
        let _ = writeln!(
            o,
            "<g class=\"front-label\" data-rank=\"{r}\"><rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" \
             height=\"{:.2}\" rx=\"3\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#d55e00\" \
             stroke-width=\"0.8\"/><text x=\"{cx:.2}\" y=\"{:.2}\" font-size=\"{LABEL_PX}\" \
             text-anchor=\"middle\">{r}</text></g>",
            b.x0,
            b.y0,
            b.x1 - b.x0,
            b.y1 - b.y0,
            cy + 0.36 * LABEL_PX,
            r = k + 1
        );
    }
}

/// The box of rank number `text` (its width from the digits) with its centre at `(x, y)`.
fn label_box(rank: usize, x: f64, y: f64) -> Rect {
    let w = 0.68 * LABEL_PX * rank.to_string().len() as f64 + 8.0;
    Rect {
        x0: x - 0.5 * w,
        y0: y - 0.5 * LABEL_H,
        x1: x + 0.5 * w,
        y1: y + 0.5 * LABEL_H,
    }
}

/// Where each marker's number goes: in rank order, the first free place of the eight around
/// the marker, else the free place nearest to it on a 4 px grid over the panel; free means
/// inside the panel, clear of every placed box and of every marker. `None`: the panel is full.
fn place_labels(p: &Panel, markers: &[(f64, f64)]) -> Vec<Option<Rect>> {
    let dots: Vec<Rect> = markers
        .iter()
        .map(|&(x, y)| Rect {
            x0: x - MARKER_R,
            y0: y - MARKER_R,
            x1: x + MARKER_R,
            y1: y + MARKER_R,
        })
        .collect();
    let mut placed: Vec<Rect> = Vec::new();
    let mut out = Vec::with_capacity(markers.len());
    for (k, &(mx, my)) in markers.iter().enumerate() {
        let free = |b: &Rect| {
            b.inside(p)
                && placed.iter().all(|q| !b.overlaps(q, LABEL_GAP))
                && dots.iter().all(|d| !b.overlaps(d, 1.0))
        };
        let near = label_box(k + 1, 0.0, 0.0);
        let (hw, hh) = (0.5 * (near.x1 - near.x0), 0.5 * LABEL_H);
        let around = [
            (1.0, -1.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (-1.0, 1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, -1.0),
            (0.0, 1.0),
        ]
        .map(|(sx, sy)| {
            label_box(
                k + 1,
                mx + sx * (hw + MARKER_R + 2.0),
                my + sy * (hh + MARKER_R + 1.0),
            )
        });
        let found = around
            .into_iter()
            .find(|b| free(b))
            .or_else(|| nearest_free(p, k + 1, (mx, my), &free));
        if let Some(b) = found {
            placed.push(b);
        }
        out.push(found);
    }
    out
}

/// The free box of rank `rank` whose centre is nearest `(mx, my)`, on a 4 px grid.
fn nearest_free(
    p: &Panel,
    rank: usize,
    (mx, my): (f64, f64),
    free: &dyn Fn(&Rect) -> bool,
) -> Option<Rect> {
    let (nx, ny) = ((p.width / 4.0) as usize, (p.height / 4.0) as usize);
    let mut best: Option<(f64, Rect)> = None;
    for j in 0..=ny {
        for i in 0..=nx {
            let b = label_box(rank, p.left + 4.0 * i as f64, p.top + 4.0 * j as f64);
            let d = (b.centre().0 - mx).hypot(b.centre().1 - my);
            if best.is_none_or(|(bd, _)| d < bd) && free(&b) {
                best = Some((d, b));
            }
        }
    }
    best.map(|(_, b)| b)
}

/// The legend: what the density, the line and the numbered markers are.
fn legend(o: &mut String, width: f64, n: usize) {
    let (x, y) = if n == 2 {
        (width - 330.0, 66.0)
    } else {
        (560.0, 140.0)
    };
    let _ = writeln!(
        o,
        "<g class=\"pareto-legend\" font-size=\"13\">\
         <rect x=\"{x:.1}\" y=\"{:.1}\" width=\"14\" height=\"10\" fill=\"#5b6b7f\" fill-opacity=\"0.45\"/>\
         <text x=\"{:.1}\" y=\"{:.1}\">feasible sets (density)</text>\
         <line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#d55e00\" stroke-width=\"2\"/>\
         <circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{MARKER_R}\" fill=\"#d55e00\"/>\
         <text x=\"{:.1}\" y=\"{:.1}\">Pareto front (rank)</text></g>",
        y - 9.0,
        x + 20.0,
        y,
        x + 170.0,
        y - 4.0,
        x + 192.0,
        y - 4.0,
        x + 181.0,
        y - 4.0,
        x + 198.0,
        y
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel() -> Panel {
        Panel {
            left: 0.0,
            top: 0.0,
            width: 400.0,
            height: 300.0,
            xi: 0,
            yi: 1,
            xr: (0.0, 1.0),
            yr: (0.0, 1.0),
        }
    }

    #[test]
    fn labels_of_crowded_markers_do_not_overlap() {
        // Forty markers on top of one another and along a line.
        let mut markers: Vec<(f64, f64)> = (0..20).map(|_| (200.0, 150.0)).collect();
        markers.extend((0..20).map(|k| (100.0 + 2.0 * f64::from(k), 50.0)));
        let boxes = place_labels(&panel(), &markers);
        let boxes: Vec<Rect> = boxes.into_iter().map(|b| b.expect("placed")).collect();
        for (i, a) in boxes.iter().enumerate() {
            assert!(a.inside(&panel()));
            for b in &boxes[i + 1..] {
                assert!(!a.overlaps(b, 0.0), "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn ticks_are_round() {
        let (t, d) = ticks((930.0, 1480.0));
        assert_eq!(t.first().copied(), Some(1000.0));
        assert_eq!(d, 0);
        let (t, d) = ticks((0.12, 0.19));
        assert!(t.len() >= 3 && d == 2, "{t:?} {d}");
    }

    #[test]
    fn bad_input_is_an_error() {
        let ax = [
            ObjectiveAxis::new("a", "kg"),
            ObjectiveAxis::new("b", "kWh"),
        ];
        assert!(pareto_figure(&ax[..1], &[vec![1.0]], &[]).is_err());
        assert!(pareto_figure(&ax, &[], &[]).is_err());
        assert!(pareto_figure(&ax, &[vec![1.0]], &[]).is_err());
        assert!(pareto_figure(&ax, &[vec![1.0, f64::NAN]], &[]).is_err());
    }
}
