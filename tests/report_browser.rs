//! The HTML report in a real browser: headless Chromium renders a report built from the
//! paper's figures (Figs. 1–9), a synthetic Pareto front and the design plots; the DOM dump
//! must hold every figure as an `<svg>` with a size, and the screenshot must not be blank.
//!
//! Needs `chromium` on PATH (or `CHROMIUM=/path/to/binary`). Without it the test FAILS:
//! install it with `apt-get update && apt-get install -y chromium`.

mod common;

use std::collections::HashSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use motorsizer::report;

const INSTALL: &str = "run `apt-get update && apt-get install -y chromium` \
                       (or set CHROMIUM=/path/to/chromium)";

/// The Chromium binary: `$CHROMIUM`, else `chromium` or `chromium-browser` on PATH.
fn chromium() -> PathBuf {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        let p = PathBuf::from(p);
        assert!(
            p.is_file(),
            "CHROMIUM={} is not a file: {INSTALL}",
            p.display()
        );
        return p;
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser"] {
            let p = dir.join(name);
            if p.is_file() {
                return p;
            }
        }
    }
    panic!("chromium is not installed, so the report cannot be checked in a browser: {INSTALL}");
}

/// Runs headless Chromium on `url` with `extra` arguments in `dir`; returns its stdout.
/// Fails the test after two minutes.
fn run_chromium(dir: &Path, extra: &[String], url: &str) -> String {
    let profile = dir.join(format!("profile-{}", extra.len()));
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("chromium does not start ({e}): {INSTALL}"));
    let mut stdout = child.stdout.take().expect("stdout");
    let mut stderr = child.stderr.take().expect("stderr");
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stdout.read_to_string(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stderr.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 120 s: {extra:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let out = out.join().expect("stdout reader");
    let err = err.join().expect("stderr reader");
    assert!(status.success(), "chromium failed ({status}): {err}");
    out
}

/// Opening tags `<svg …>` in a DOM dump, with their width and height attributes.
fn svg_sizes(dom: &str) -> Vec<(f64, f64)> {
    let attr = |tag: &str, name: &str| -> f64 {
        let key = format!(" {name}=\"");
        tag.find(&key)
            .and_then(|i| {
                let rest = &tag[i + key.len()..];
                rest[..rest.find('"')?].parse().ok()
            })
            .unwrap_or(0.0)
    };
    dom.match_indices("<svg")
        .map(|(i, _)| {
            let tag = &dom[i..i + dom[i..].find('>').unwrap_or(0)];
            (attr(tag, "width"), attr(tag, "height"))
        })
        .collect()
}

#[test]
fn report_renders_in_headless_chromium() {
    let rep = common::sample_report();
    let expected_figures = rep.figures.len()
        + usize::from(rep.pareto.is_some())
        + rep
            .design_figures
            .iter()
            .map(|p| 1 + usize::from(p.reference.is_some()))
            .sum::<usize>();
    assert!(expected_figures >= 12, "{expected_figures}");
    let html = report::html(&rep);

    // Self-contained: no scripts, no external resources.
    for bad in ["<script", "<link", " src=", "url(http", "@import"] {
        assert!(!html.contains(bad), "the page contains {bad:?}");
    }
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));

    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-browser");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let page = dir.join("report.html");
    motorsizer::output::atomic_write(&page, html.as_bytes()).unwrap();
    let url = format!("file://{}", page.canonicalize().unwrap().display());

    // The DOM as the browser built it.
    let dom = run_chromium(&dir, &["--dump-dom".into()], &url);
    let sizes = svg_sizes(&dom);
    assert_eq!(
        sizes.len(),
        expected_figures,
        "the DOM has {} <svg> elements, the report {expected_figures} figures",
        sizes.len()
    );
    for (i, (w, h)) in sizes.iter().enumerate() {
        assert!(*w > 0.0 && *h > 0.0, "svg {i}: {w} × {h}");
    }
    for f in rep.figures.iter().chain(&rep.pareto) {
        assert!(
            dom.contains(&format!("id=\"fig-{}\"", f.id)),
            "figure {} missing",
            f.id
        );
    }
    for heading in [
        "Chosen sets",
        "Pareto front",
        "Study inputs",
        "Drive checks",
        "Figures",
        "The paper's values beside ours",
    ] {
        assert!(dom.contains(heading), "heading {heading:?} missing");
    }
    assert!(
        !dom.contains("<script>alert"),
        "unescaped text reached the DOM"
    );
    // The fan drive heading, its failing check and the disagreeing paper row.
    assert_eq!(dom.matches("class=\"fail\"").count(), 3, "fail badges");

    // The picture: decoded, not blank.
    let png_path = dir.join("report.png");
    run_chromium(
        &dir,
        &[
            format!("--screenshot={}", png_path.display()),
            "--window-size=1800,5200".into(),
        ],
        &url,
    );
    let decoder = png::Decoder::new(std::fs::File::open(&png_path).expect("screenshot written"));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG frame");
    assert_eq!((info.width, info.height), (1800, 5200));
    let channels = info.color_type.samples();
    assert!(channels >= 3, "{:?}", info.color_type);
    let px = &buf[..info.buffer_size()];
    let mut colours = HashSet::new();
    let (mut sum, mut sum2, mut n, mut non_white) = (0.0, 0.0, 0.0, 0usize);
    for p in px.chunks_exact(channels) {
        let (r, g, b) = (p[0], p[1], p[2]);
        colours.insert((r, g, b));
        let y = 0.299 * r as f64 + 0.587 * g as f64 + 0.114 * b as f64;
        sum += y;
        sum2 += y * y;
        n += 1.0;
        if y < 245.0 {
            non_white += 1;
        }
    }
    let var = sum2 / n - (sum / n).powi(2);
    let share = non_white as f64 / n;
    assert!(colours.len() > 50, "only {} colours", colours.len());
    assert!(var > 100.0, "luminance variance {var}");
    assert!(
        share > 0.05,
        "only {:.1} % of the pixels are not white",
        100.0 * share
    );
}

/// The text of a DOM dump as a reader sees it: the body without tags, the five escapes
/// decoded.
fn page_text(dom: &str) -> String {
    let body = &dom[dom.find("<body").unwrap_or(0)..];
    let mut text = String::with_capacity(body.len());
    let mut in_tag = false;
    for c in body.chars() {
        match c {
            '<' => in_tag = true,
            '>' if in_tag => {
                in_tag = false;
                text.push(' ');
            }
            c if !in_tag => text.push(c),
            _ => {}
        }
    }
    text.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// The words of `text` that are a unit written as a file suffix: `nm`, `kw`, `kmh`, `pct` in
/// any case, as whole words (a word is letters, digits and `_`, so the study's key
/// `grade_cont_pct` is one word), except the typeset `kW`.
fn suffix_units(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| ["nm", "kw", "kmh", "pct"].contains(&w.to_lowercase().as_str()) && *w != "kW")
        .map(str::to_owned)
        .collect()
}

/// The boxes `(left, top, right, bottom)` of the Pareto figure's rank labels as the browser
/// lays them out: a copy of the page with a probe script (the report itself has none) that
/// writes them into the DOM, read back from `--dump-dom`.
fn label_boxes(dir: &Path, html: &str) -> Vec<[f64; 4]> {
    const PROBE: &str = "<script>\
        const b = [...document.querySelectorAll('.front-label')].map(e => {\
          const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom].join(','); });\
        const p = document.createElement('pre'); p.id = 'label-boxes';\
        p.textContent = 'BOXES[' + b.join(';') + ']'; document.body.appendChild(p);\
        </script>";
    let probe = dir.join("probe.html");
    let page = html.replacen("</body>", &format!("{PROBE}</body>"), 1);
    std::fs::write(&probe, page).unwrap();
    let url = format!("file://{}", probe.canonicalize().unwrap().display());
    let dom = run_chromium(
        dir,
        &["--dump-dom".into(), "--window-size=1800,4000".into()],
        &url,
    );
    let start = dom.rfind("BOXES[").expect("the probe ran") + 6;
    let list = &dom[start..start + dom[start..].find(']').unwrap()];
    list.split(';')
        .filter(|b| !b.is_empty())
        .map(|b| {
            let v: Vec<f64> = b.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

/// The rows of the table in the section `id`.
fn section_rows(dom: &str, id: &str) -> usize {
    let start = dom
        .find(&format!("<section id=\"{id}\""))
        .unwrap_or_else(|| panic!("section {id}"));
    let section = &dom[start..start + dom[start..].find("</section>").unwrap()];
    let table = &section[section.find("<table").expect("a table")..];
    table.matches("<tr>").count() - 1
}

/// `motorsizer run` on the paper study leaves `report.html` and one SVG per figure under
/// `plots/`; every SVG parses as XML, and the browser draws every figure of the page. The
/// page is for a design review: the chosen sets first, the front a path with a marker per
/// front set and rank labels that do not overlap, and no unit written as a file suffix.
#[test]
fn a_run_leaves_a_report_whose_figures_render() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-run");
    let _ = std::fs::remove_dir_all(&dir);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_motorsizer"))
        .args(["run", "studies/paper-2018.toml", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("report.html"));
    let mut svgs = 0;
    let mut ids = Vec::new();
    for e in std::fs::read_dir(dir.join("plots")).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        ids.push(p.file_stem().unwrap().to_string_lossy().into_owned());
        svgs += 1;
    }
    // Figs. 1–9 (1–4 of the chosen traction design and of the reference motor), the Pareto
    // front, and per motor of the lightest set its envelope and winding.
    for id in [
        "fig1",
        "fig2",
        "fig3",
        "fig4",
        "fig1-reference",
        "fig4-reference",
        "fig5",
        "fig6",
        "fig7",
        "fig8",
        "fig9",
        "pareto",
    ] {
        assert!(
            ids.iter().any(|i| i == id),
            "{id} missing from plots/: {ids:?}"
        );
    }
    let page = dir.join("report.html").canonicalize().unwrap();
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(!html.contains("<script"), "the report has no script");
    let dom = run_chromium(
        &dir,
        &["--dump-dom".into()],
        &format!("file://{}", page.display()),
    );
    let sizes = svg_sizes(&dom);
    assert_eq!(sizes.len(), svgs, "every plot is on the page");
    assert!(sizes.iter().all(|(w, h)| *w > 0.0 && *h > 0.0));
    assert!(dom.contains("The paper's values beside ours"));

    // The first section is the chosen sets.
    let first = dom.find("<section").expect("a section");
    assert!(
        dom[first..].starts_with("<section id=\"chosen\"><h2>Chosen sets</h2>"),
        "{}",
        &dom[first..first + 80]
    );
    // The front: one path, one marker and one label per set of the table beside it.
    let sets = section_rows(&dom, "pareto");
    assert!(sets >= 1);
    assert_eq!(dom.matches("<path class=\"pareto-front\"").count(), 1);
    assert_eq!(dom.matches("class=\"front-marker\"").count(), sets);
    for k in 1..=sets {
        assert!(
            dom.contains(&format!("class=\"front-marker\" data-rank=\"{k}\"")),
            "marker {k}"
        );
    }
    // No two rank labels overlap as the browser lays them out.
    let boxes = label_boxes(&dir, &html);
    assert_eq!(boxes.len(), sets);
    for (i, a) in boxes.iter().enumerate() {
        assert!(
            a[2] > a[0] && a[3] > a[1],
            "label {} has no box: {a:?}",
            i + 1
        );
        for (j, b) in boxes.iter().enumerate().skip(i + 1) {
            let apart = a[2] <= b[0] || b[2] <= a[0] || a[3] <= b[1] || b[3] <= a[1];
            assert!(apart, "labels {} and {} overlap: {a:?} {b:?}", i + 1, j + 1);
        }
    }
    // Units are typeset: no "nm", "kw", "kmh" or "pct" as a word.
    let bad = suffix_units(&page_text(&dom));
    assert!(bad.is_empty(), "units written as file suffixes: {bad:?}");
}

#[test]
fn suffix_units_are_found_as_words_only() {
    let text = page_text(
        "<body><td>188.2 nm</td><td>9.7 kw, 50 KMH</td><td>15 pct</td>\
                          <td>grade_cont_pct = 15</td><td>9.7 kW 188 N·m</td></body>",
    );
    assert_eq!(suffix_units(&text), ["nm", "kw", "KMH", "pct"]);
}
