mod common;
#[test]
#[ignore]
fn preview() {
    let t = std::time::Instant::now();
    let _r = common::fan_run();
    eprintln!("fan run {:?}", t.elapsed());
    std::fs::create_dir_all("target/preview").unwrap();
    for f in common::all_figures().into_iter().chain(common::design_figures()) {
        std::fs::write(format!("target/preview/{}.svg", f.id), &f.svg).unwrap();
    }
    eprintln!("all {:?}", t.elapsed());
}
