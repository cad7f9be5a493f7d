//! The SVG figures: each parses as XML, carries its title, axis labels with units and legend
//! entries, has drawn lines, and bad data give errors rather than panics.

mod common;

use motorsizer::plots::figures::{self, Figure};
use motorsizer::plots::{
    ObjectiveAxis, PlotError, TractionTrace, decimate_min_max, gradeability_svg, pareto_figure,
    winding_temperature_svg,
};
use motorsizer::sim::{FanLoopParams, FanRunOptions, run_fan};

/// Every `<text>` of the SVG, and the number of points of each polyline.
fn parse(fig: &Figure) -> (Vec<String>, Vec<usize>) {
    let doc =
        roxmltree::Document::parse(&fig.svg).unwrap_or_else(|e| panic!("{}: not XML: {e}", fig.id));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "{}", fig.id);
    for attr in ["width", "height"] {
        let v: f64 = root.attribute(attr).expect(attr).parse().expect("number");
        assert!(v > 0.0, "{} {attr}", fig.id);
    }
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_owned())
        .collect();
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") || n.has_tag_name("path"))
        .map(|n| {
            n.attribute("points")
                .map_or(1, |p| p.split_whitespace().count())
        })
        .collect();
    (texts, lines)
}

fn expect(figs: &[Figure], id: &str, wanted: &[&str]) {
    let fig = figs
        .iter()
        .find(|f| f.id == id)
        .unwrap_or_else(|| panic!("figure {id}"));
    let (texts, lines) = parse(fig);
    assert!(
        texts.iter().any(|t| t == &fig.title),
        "{id}: title {:?} not in {texts:?}",
        fig.title
    );
    for w in wanted {
        assert!(
            texts.iter().any(|t| t.contains(w)),
            "{id}: {w:?} not in {texts:?}"
        );
    }
    assert!(!lines.is_empty(), "{id}: no polyline or path");
    assert!(
        lines.iter().all(|&n| n <= 4000),
        "{id}: a polyline has more than 4000 points"
    );
}

#[test]
fn paper_figures_have_titles_units_and_legends() {
    let figs = common::all_figures();
    let ids: Vec<&str> = figs.iter().map(|f| f.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9"
        ]
    );
    expect(
        &figs,
        "fig1",
        &[
            "road grade [%]",
            "motor torque [N·m]",
            "required torque",
            "EMRAX 268 continuous 250 N·m",
            "EMRAX 268 peak 500 N·m",
            "% continuous",
            "% peak",
            "5.0 km/h",
        ],
    );
    expect(
        &figs,
        "fig2",
        &[
            "vehicle speed [km/h]",
            "motor torque [N·m]",
            "0 % grade",
            "30 % grade",
            "EMRAX 268 continuous",
            "EMRAX 268 peak",
            "1.0 m/s²",
        ],
    );
    expect(
        &figs,
        "fig3",
        &[
            "time [s]",
            "vehicle speed [km/h]",
            "road grade [%]",
            "speed",
            "speed reference",
            "road grade",
        ],
    );
    expect(
        &figs,
        "fig4",
        &[
            "time [s]",
            "motor torque [N·m]",
            "road grade [%]",
            "motor torque",
            "EMRAX 268 peak 500 N·m",
        ],
    );
    expect(
        &figs,
        "fig5",
        &[
            "volume flow Q [m³/s]",
            "pressure rise Δp [kPa]",
            "Illustrative: the paper gives no fan data",
            "Δp₀ = 4.0 kPa",
            "η_fan = 0.70",
            "fan Δp_f(Q) at 3500 min⁻¹",
            "system Δp_s(Q), damper open",
            "system Δp_s(Q), damped",
            "open: 14.5 kW shaft",
            "damped: 10.1 kW shaft",
        ],
    );
    expect(
        &figs,
        "fig6",
        &[
            "speed n [min⁻¹]",
            "torque [N·m]",
            "undamped k₁ = 2.94·10⁻⁴",
            "damped k₂ = 2.06·10⁻⁴",
            "EMRAX 208 continuous",
            "EMRAX 208 peak",
            "39.6 N·m, 14.5 kW at 3500 min⁻¹",
        ],
    );
    expect(
        &figs,
        "fig7",
        &[
            "time [s]",
            "fan speed [min⁻¹]",
            "motor speed",
            "speed reference",
            "damper open (k₁)",
        ],
    );
    expect(
        &figs,
        "fig8",
        &[
            "time [s]",
            "torque [N·m]",
            "motor torque",
            "torque command",
            "load torque k·ω²",
            "damper open (k₁)",
        ],
    );
    expect(
        &figs,
        "fig9",
        &[
            "time in the cycle [s]",
            "hydraulic power [kW]",
            "hopper lift",
            "suction mouth lift",
            "sum of intermittent drives",
            "P_RMS,I = 0.63 kW",
            "P_MAX,I = 4.59 kW",
        ],
    );
}

#[test]
fn design_figures_have_titles_units_and_legends() {
    let figs = common::design_figures();
    expect(
        &figs,
        "pareto",
        &[
            "set mass [kg]",
            "energy per shift [kWh]",
            "feasible sets (density)",
            "Pareto front (rank)",
        ],
    );
    expect(
        &figs,
        "envelope-traction",
        &[
            "motor speed [min⁻¹]",
            "motor torque [N·m]",
            "operating points",
            "continuous envelope",
            "peak envelope",
        ],
    );
    expect(
        &figs,
        "temperature-traction",
        &[
            "time in the cycle [s]",
            "winding temperature [°C]",
            "limit 150 °C",
            "winding temperature",
        ],
    );
}

#[test]
fn long_traces_are_decimated_without_losing_peaks() {
    // A 200 000-row trace with one spike: drawn with at most 4000 points, spike kept.
    let n = 200_000;
    let mut tr = TractionTrace::default();
    for i in 0..n {
        let t = i as f64 * 0.01;
        tr.time_s.push(t);
        tr.grade_pct.push(10.0);
        tr.speed_ref_kmh.push(5.0);
        tr.speed_kmh.push(5.0);
        tr.torque_nm.push(200.0 + 10.0 * (t * 3.0).sin());
    }
    tr.torque_nm[150_001] = 480.0;
    let pts: Vec<(f64, f64)> = tr
        .time_s
        .iter()
        .copied()
        .zip(tr.torque_nm.iter().copied())
        .collect();
    let d = decimate_min_max(&pts, 4000);
    assert!(d.len() <= 4000);
    let max = d.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let min = d.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let true_min = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    assert!((max - 480.0).abs() < 1e-12 && (min - true_min).abs() < 1e-12);

    let (f3, f4) = figures::fig3_4(&tr, None).unwrap();
    for f in [&f3, &f4] {
        let (_, lines) = parse(f);
        assert!(lines.iter().all(|&k| k <= 4000), "{}", f.id);
        assert!(f.svg.len() < 2_000_000, "{}: {} bytes", f.id, f.svg.len());
    }
}

#[test]
fn bad_data_give_errors_not_panics() {
    assert!(matches!(
        gradeability_svg(&[], 5.0, None, &[]),
        Err(PlotError::Empty { .. })
    ));
    assert!(matches!(
        gradeability_svg(&[(0.0, 1.0), (1.0, f64::NAN)], 5.0, None, &[]),
        Err(PlotError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        gradeability_svg(&[(0.0, 1.0)], f64::INFINITY, None, &[]),
        Err(PlotError::NonFinite { .. })
    ));
    // A single point still draws.
    assert!(gradeability_svg(&[(1.0, 1.0)], 5.0, None, &[]).is_ok());

    let bad = TractionTrace {
        time_s: vec![0.0, 1.0],
        grade_pct: vec![0.0],
        speed_ref_kmh: vec![5.0, 5.0],
        speed_kmh: vec![5.0, 5.0],
        torque_nm: vec![1.0, 2.0],
        mission: String::new(),
    };
    assert!(matches!(
        figures::fig3_4(&bad, None),
        Err(PlotError::Invalid { .. })
    ));
    assert!(matches!(
        figures::fig3_4(&TractionTrace::default(), None),
        Err(PlotError::Empty { .. })
    ));

    let no_trace = run_fan(&FanLoopParams::paper(), &FanRunOptions::default()).unwrap();
    assert!(matches!(
        figures::fig7_8(&no_trace),
        Err(PlotError::Invalid { .. })
    ));

    let axes = [
        ObjectiveAxis::new("a", "kg"),
        ObjectiveAxis::new("b", "kWh"),
    ];
    assert!(matches!(
        pareto_figure(&axes, &[vec![1.0, 2.0]], &[vec![1.0]]),
        Err(PlotError::Invalid { .. })
    ));
    assert!(matches!(
        pareto_figure(&axes, &[], &[]),
        Err(PlotError::Empty { .. })
    ));
    assert!(matches!(
        pareto_figure(&axes[..1], &[vec![1.0]], &[]),
        Err(PlotError::Invalid { .. })
    ));
    assert!(winding_temperature_svg("m", &[(0.0, 20.0)], f64::NAN).is_err());
    let mut load = FanLoopParams::paper().load;
    load.k_open = -1.0;
    assert!(matches!(
        figures::fig5_6(&load, 3500.0, None),
        Err(PlotError::Data { .. })
    ));
}

#[test]
fn text_is_escaped_in_the_svg() {
    let svg = gradeability_svg(
        &[(0.0, 1.0), (10.0, 2.0)],
        5.0,
        None,
        &[motorsizer::plots::Mark {
            x: 5.0,
            y: 1.5,
            label: "a < b & \"c\"".into(),
        }],
    )
    .unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    assert!(
        doc.descendants()
            .any(|n| n.text().map(str::trim) == Some("a < b & \"c\""))
    );
    assert!(svg.contains("a &lt; b &amp; &quot;c&quot;"));
}

/// A rank label's box `(x0, y0, x1, y1)` from its `<rect>`.
fn label_box(g: roxmltree::Node) -> (f64, f64, f64, f64) {
    let r = g
        .children()
        .find(|n| n.has_tag_name("rect"))
        .expect("label rect");
    let a = |k: &str| -> f64 { r.attribute(k).unwrap().parse().unwrap() };
    (a("x"), a("y"), a("x") + a("width"), a("y") + a("height"))
}

fn has_class(n: &roxmltree::Node, class: &str) -> bool {
    n.attribute("class") == Some(class)
}

/// The front is a path through its sets sorted by the x objective, with one numbered marker
/// and one label per set, labels apart, the feasible sets a density behind; three
/// objectives give the three pairwise panels.
#[test]
fn the_pareto_figure_draws_the_front_with_numbered_apart_labels() {
    let (axes, front, feasible) = common::pareto_input();
    assert!(front.len() >= 8, "{}", front.len());
    for (axes, panels) in [(axes.clone(), 1), (three(&axes), 3)] {
        let n = axes.len();
        let f3: Vec<Vec<f64>> = front.iter().map(|v| with_cost(v, n)).collect();
        let e3: Vec<Vec<f64>> = feasible.iter().map(|v| with_cost(v, n)).collect();
        let fig = pareto_figure(&axes, &f3, &e3).unwrap();
        let doc = roxmltree::Document::parse(&fig.svg).unwrap();
        let all = || doc.descendants();
        let paths: Vec<_> = all().filter(|x| has_class(x, "pareto-front")).collect();
        assert_eq!(paths.len(), panels);
        for p in &paths {
            let d = p.attribute("d").unwrap();
            assert_eq!(d.matches(['M', 'L']).count(), front.len(), "{d}");
            let xs: Vec<f64> = d
                .split(['M', 'L'])
                .filter(|t| !t.trim().is_empty())
                .map(|t| t.trim().split(',').next().unwrap().parse().unwrap())
                .collect();
            assert!(xs.windows(2).all(|w| w[0] <= w[1]), "sorted by x: {xs:?}");
        }
        let markers: Vec<_> = all().filter(|x| has_class(x, "front-marker")).collect();
        assert_eq!(markers.len(), panels * front.len());
        let labels: Vec<_> = all().filter(|x| has_class(x, "front-label")).collect();
        assert_eq!(labels.len(), panels * front.len());
        let ranks: Vec<usize> = (labels.iter().take(front.len()))
            .map(|l| l.attribute("data-rank").unwrap().parse().unwrap())
            .collect();
        assert_eq!(ranks, (1..=front.len()).collect::<Vec<_>>());
        let boxes: Vec<_> = labels.iter().map(|g| label_box(*g)).collect();
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                let apart = a.2 <= b.0 || b.2 <= a.0 || a.3 <= b.1 || b.3 <= a.1;
                assert!(apart, "labels overlap: {a:?} {b:?}");
            }
        }
        let density = all().filter(|x| has_class(x, "feasible-density")).count();
        assert_eq!(density, panels);
        let texts: Vec<String> = all()
            .filter(|x| x.has_tag_name("text"))
            .filter_map(|x| x.text().map(str::to_owned))
            .collect();
        for a in &axes {
            assert!(texts.contains(&a.description()), "{texts:?}");
        }
    }
}

fn three(axes: &[ObjectiveAxis]) -> Vec<ObjectiveAxis> {
    let mut a = axes.to_vec();
    a.push(ObjectiveAxis::new("cost", "€"));
    a
}

/// `v` with a third objective when `n` is 3.
fn with_cost(v: &[f64], n: usize) -> Vec<f64> {
    let mut v = v.to_vec();
    if n == 3 {
        v.push(1000.0 + 10.0 * v[0] - 20.0 * v[1]);
    }
    v
}
