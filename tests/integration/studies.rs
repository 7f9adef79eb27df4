//! The studies of the evidence issue: the eps-sweep against the averaged flow, Monte Carlo
//! determinism and sharding, the report; and determinism of `run` for any thread count.

use std::path::Path;
use std::process::Command;

use synseek::app::sweep::eps::eps_sweep;
use synseek::simulation::scenario;

fn synseek(args: &[&str], cwd: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_synseek")).args(args).current_dir(cwd).output().expect("runs")
}

/// Theorem 2 with first-order Lie-bracket averaging: the ES solution stays within O(ε) of the
/// averaged one on compact intervals, so the error should shrink with ε, with a log-log slope
/// near 1 (measured: about 1.1 on the circle). A slope in [0.5, 2] rules out both "does not
/// converge" (slope near 0) and a mismatched averaged gain (the error then stalls at O(1)).
#[test]
fn circle_eps_sweep_error_decreases_with_a_slope_near_one() {
    let source = scenario::load(Some("circle"), None, &[]).unwrap();
    let (sweep, curves) = eps_sweep(&source, &[1.0, 0.5, 0.25]).unwrap();
    let e: Vec<f64> = sweep.rows.iter().map(|r| r.error).collect();
    assert!(e[0] > e[1] && e[1] > e[2], "errors {e:?} must decrease with eps");
    assert!(sweep.slope > 0.5 && sweep.slope < 2.0, "slope {} (errors {e:?})", sweep.slope);
    for r in &sweep.rows {
        assert!(r.interval > 0.5 * source.config.t_end, "a long common-q interval: {}", r.interval);
    }
    assert_eq!(curves.len(), 3);
}

/// The ablation joins the scenario's controllers by default; `--controllers` is taken as given.
#[test]
fn monte_carlo_adds_fixed_mode_only_when_the_controllers_are_not_named() {
    let dir = tempfile::tempdir().unwrap();
    let names = |extra: &[&str], out: &str| -> Vec<String> {
        let mut args = vec!["sweep", "monte-carlo", "circle", "--runs", "2", "--t-end", "2", "--no-record", "--out", out];
        args.extend(extra);
        let o = synseek(&args, dir.path());
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join(out).join("circle.monte-carlo.json")).unwrap()).unwrap();
        json["controllers"].as_array().unwrap().iter().map(|c| c["controller"].as_str().unwrap().to_string()).collect()
    };
    assert_eq!(names(&[], "default"), ["hybrid", "nonhybrid", "averaged", "fixed-mode"]);
    assert_eq!(names(&["--controllers", "hybrid,nonhybrid"], "named"), ["hybrid", "nonhybrid"]);
}

#[test]
fn monte_carlo_is_identical_for_one_and_two_threads_and_shards_merge_to_the_whole() {
    let dir = tempfile::tempdir().unwrap();
    let common = ["sweep", "monte-carlo", "circle", "--runs", "9", "--t-end", "8", "--no-record"];
    let run = |extra: &[&str], out: &str| {
        let mut args: Vec<&str> = common.to_vec();
        args.extend(extra);
        args.extend(["--out", out]);
        let o = synseek(&args, dir.path());
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run(&["--threads", "1"], "one");
    run(&["--threads", "2"], "two");
    let read = |p: &str| std::fs::read_to_string(dir.path().join(p)).unwrap();
    let whole = read("one/circle.monte-carlo.json");
    assert_eq!(whole, read("two/circle.monte-carlo.json"), "JSON identical for 1 and 2 threads");
    assert_eq!(read("one/circle.monte-carlo.csv"), read("two/circle.monte-carlo.csv"));

    run(&["--shard", "1/2"], "parts");
    run(&["--shard", "2/2"], "parts");
    let o = synseek(&["sweep", "merge", "parts/circle.monte-carlo.shard-1-of-2.json", "parts/circle.monte-carlo.shard-2-of-2.json", "--out", "merged"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read("merged/circle.monte-carlo.json"), whole, "merged shards equal the unsharded study");
    // A shard merged twice is refused.
    let o = synseek(&["sweep", "merge", "parts/circle.monte-carlo.shard-1-of-2.json", "parts/circle.monte-carlo.shard-1-of-2.json", "--out", "bad"], dir.path());
    assert_eq!(o.status.code(), Some(2));
}

/// The same seed gives the same traces (every recorded sample) whatever the thread count, and on
/// a repeated run.
#[test]
fn runs_are_deterministic_across_thread_counts_and_repeats() {
    let selection = synseek::simulation::scenario::Selection { seed: Some(3), t_end: Some(6.0), ..synseek::simulation::scenario::Selection::builtin("all") };
    let prepared = synseek::app::run::prepare_all(&selection).unwrap();
    let traces = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| synseek::app::run::simulate_all(&prepared)).into_iter().map(|runs| runs.into_iter().map(|o| o.trace).collect::<Vec<_>>()).collect::<Vec<_>>()
    };
    let one = traces(1);
    assert_eq!(one, traces(2), "1 vs 2 threads");
    assert_eq!(one, traces(2), "a repeated run");
}

#[test]
fn report_writes_a_table_row_per_example_and_controller_and_an_svg_per_example() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek(&["report", "--seeds", "1..1", "--out", "rep"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(dir.path().join("rep/REPORT.md")).unwrap();
    for name in scenario::builtin_names() {
        let p = scenario::prepare(scenario::load(Some(name), None, &[]).unwrap()).unwrap();
        for law in &p.config.controllers {
            let row = format!("| {name} | {law} |");
            assert!(md.contains(&row), "REPORT.md lacks the row {row}");
        }
        let svg = std::fs::read_to_string(dir.path().join(format!("rep/figures/{name}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{name}.svg is not XML: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        for law in &p.config.controllers {
            let [r, g, b, _] = synseek::example::scene::controller_color(law.name());
            let stroke = format!("#{r:02X}{g:02X}{b:02X}");
            let paths = doc.descendants().filter(|n| n.tag_name().name() == "polyline" && n.attribute("stroke").is_some_and(|s| s.eq_ignore_ascii_case(&stroke))).count();
            assert!(paths >= 1, "{name}.svg: no path of {law} (stroke {stroke})");
        }
        paper_figure_has_its_structure(&dir.path().join(format!("rep/figures/{name}.paper.svg")), &p, &md);
    }
}

/// The figure "as in the paper" of `p`: its number in the title and in REPORT.md, the hybrid law
/// red and its baseline blue, the wireframes or the dashed level sets of its layout, the θ series
/// in their colours, and time on an axis.
fn paper_figure_has_its_structure(path: &std::path::Path, p: &scenario::Prepared, md: &str) {
    use synseek::app::report::paper_figure::{BLUE, GREY, Layout, RED, THETA, hex, layout};
    let svg = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    let name = p.name();
    let lines = |c| doc.descendants().filter(|n| n.tag_name().name() == "polyline" && n.attribute("stroke").is_some_and(|s| s.eq_ignore_ascii_case(&hex(c)))).count();
    let texts: Vec<String> = doc.descendants().filter(|n| n.tag_name().name() == "text").filter_map(|n| n.text().map(|t| t.trim().to_string())).collect();
    let (number, kind, _) = layout(p);
    let n = number.expect("a paper example");
    assert!(texts.iter().any(|t| t.starts_with(&format!("As Fig. {n} of the paper: {name}"))), "{name}: title {texts:?}");
    assert!(md.contains(&format!("As Fig. {n} of the paper draws it")) && md.contains(&format!("figures/{name}.paper.svg")), "{name}: REPORT.md");
    assert!(lines(RED) >= 1, "{name}: no red (hybrid) path");
    assert!(lines(BLUE) >= 1, "{name}: no blue (baseline) path");
    assert!(texts.iter().any(|t| t == "t (s)"), "{name}: no time axis");
    let thetas = if matches!(kind, Layout::Sphere | Layout::Columns) { 3 } else { 1 };
    for (i, c) in THETA.iter().enumerate().take(thetas) {
        assert!(lines(*c) >= 1, "{name}: no θ{} series", i + 1);
    }
    let grey = lines(GREY);
    match kind {
        // Dashes of the level sets: many short pieces.
        Layout::Plane => assert!(grey > 100, "{name}: {grey} grey pieces; the level sets of V are missing"),
        // 5 latitudes and 6 meridians per sphere.
        Layout::Sphere => assert!(grey >= 11, "{name}: {grey} wireframe lines"),
        Layout::Columns => {
            assert!(grey >= 33, "{name}: {grey} wireframe lines for three spheres");
            for k in 1..=3 {
                assert!(texts.iter().any(|t| t.starts_with(&format!("column {k} of R"))), "{name}: column {k}");
            }
        }
        // The cylinder's 5 rings and 8 rulings.
        Layout::Cylinder => assert!(grey >= 13, "{name}: {grey} cylinder lines"),
    }
}

/// The studies' Arrow tables (what the Python front hands over) have the columns of their CSV
/// files, in the same order, and one row per CSV row; a scenario given as TOML text runs as the
/// file it came from.
#[test]
fn study_tables_have_the_columns_and_rows_of_their_csv() {
    use synseek::app::sweep::{monte_carlo, noise};
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/circle.toml")).unwrap();
    let selection = synseek::simulation::scenario::Selection { config_text: Some(text), t_end: Some(3.0), controllers: Some(vec!["hybrid".into()]), ..Default::default() };
    let (mc, _) = synseek::app::study::monte_carlo_study(&selection, 6, Some(1), synseek::simulation::lanes::LaneChoice::auto(), monte_carlo::Shard::WHOLE, &|| {}).unwrap();
    let csv = monte_carlo::csv(&mc);
    let batch = monte_carlo::batch(&mc);
    let names: Vec<String> = batch.schema().fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(names.join(","), csv.lines().next().unwrap());
    assert_eq!(batch.num_rows(), csv.lines().count() - 1);
    let source = scenario::load(Some("circle"), None, &["t_end=3.0".into()]).unwrap();
    let request = noise::NoiseRequest { levels: vec![0.0, 0.05], deltas: vec![0.25], runs: 2, kind: synseek::math::uncertainty::noise::NoiseKind::Uniform, hold: None };
    let (sweep, _) = noise::noise_sweep(&source, &request).unwrap();
    let csv = noise::csv(&sweep);
    let cells = noise::cells_batch(&sweep);
    let names: Vec<String> = cells.schema().fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(names.join(","), csv.lines().next().unwrap());
    assert_eq!(cells.num_rows(), csv.lines().count() - 1);
    assert_eq!(noise::runs_batch(&sweep).num_rows(), sweep.runs.len());
    // The same study from the built-in name gives the same rows.
    let named = synseek::simulation::scenario::Selection { t_end: Some(3.0), controllers: Some(vec!["hybrid".into()]), ..synseek::simulation::scenario::Selection::builtin("circle") };
    let (again, _) = synseek::app::study::monte_carlo_study(&named, 6, Some(1), synseek::simulation::lanes::LaneChoice::auto(), monte_carlo::Shard::WHOLE, &|| {}).unwrap();
    assert_eq!(mc.runs, again.runs);
}
