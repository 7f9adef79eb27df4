//! `sweep grid` and the start distributions: a grid of one cell is the study it names, results
//! do not depend on threads, lanes or shards, bad axes are refused before any run with the key
//! named, and a ball's starts lie in the ball.

use synseek::app::sweep::grid::{self, Axis, CellRuns};
use synseek::app::sweep::monte_carlo::{self, Shard};
use synseek::simulation::lanes::LaneChoice;
use synseek::simulation::scenario::{self, Selection};

use super::{stderr_of, synseek_in};

fn circle(sets: &[&str]) -> Selection {
    Selection { sets: sets.iter().map(|s| s.to_string()).collect(), controllers: Some(vec!["hybrid".into(), "nonhybrid".into()]), ..Selection::builtin("circle") }
}

fn axis(text: &str) -> Axis {
    Axis::parse(text).unwrap()
}

fn run_grid(selection: &Selection, axes: &[Axis], runs: &CellRuns, lanes: LaneChoice, shard: Shard) -> grid::Grid {
    grid::grid(selection, axes, runs, lanes, shard, &|| ()).unwrap()
}

/// A grid of one Monte Carlo cell gives the statistics of `sweep monte-carlo` of that scenario
/// (the cell's value set with `--set`), to the bit.
#[test]
fn a_grid_of_one_monte_carlo_cell_is_that_monte_carlo() {
    let g = run_grid(&circle(&[]), &[axis("perturbation.amplitude=4")], &CellRuns::MonteCarlo(40), LaneChoice::auto(), Shard::WHOLE);
    let source = circle(&["perturbation.amplitude=4"]).load_one("test").unwrap();
    let mc = monte_carlo::monte_carlo(&source, 40, Shard::WHOLE, &|| ()).unwrap();
    assert_eq!(g.rows.len(), 2);
    for (row, c) in g.rows.iter().zip(&mc.controllers) {
        assert_eq!(serde_json::to_string(&row.stats).unwrap(), serde_json::to_string(c).unwrap());
    }
}

/// A grid of one seeds cell gives, per controller, the verdicts of `synseek run --seed S` of
/// each seed (the scenario's own start).
#[test]
fn a_grid_of_one_seeds_cell_counts_the_runs_of_those_seeds() {
    let seeds: Vec<u64> = (1..=6).collect();
    let g = run_grid(&circle(&[]), &[axis("kappa=8")], &CellRuns::Seeds(seeds.clone()), LaneChoice::auto(), Shard::WHOLE);
    for row in &g.rows {
        let law = synseek::math::controller::Law::parse(&row.stats.controller).unwrap();
        let mut successes = 0;
        let mut distances = Vec::new();
        for &s in &seeds {
            let p = scenario::prepare(Selection { seed: Some(s), ..circle(&["kappa=8"]) }.load_one("test").unwrap()).unwrap();
            let out = p.run(law);
            let summary = synseek::simulation::summary::summarize(&out.trace, p.config.t_end, p.config.tolerance, out.wall_seconds);
            successes += summary.success as usize;
            distances.push(summary.final_distance);
        }
        assert_eq!(row.stats.runs, seeds.len());
        assert_eq!(row.stats.successes, successes, "{}", row.stats.controller);
        assert_eq!(row.final_distance_max, distances.iter().copied().fold(f64::MIN, f64::max));
    }
}

/// Threads, lanes and a split into shards change nothing.
#[test]
fn a_grid_does_not_depend_on_threads_lanes_or_shards() {
    let axes = [axis("perturbation.amplitude=2,6"), axis("perturbation.radius=0.2:0.4:0.2")];
    let runs = CellRuns::MonteCarlo(12);
    let sel = circle(&[]);
    let whole = run_grid(&sel, &axes, &runs, LaneChoice::auto(), Shard::WHOLE);
    assert_eq!(whole.cells, 4);
    assert_eq!(whole.rows.len(), 8);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let alone = one.install(|| run_grid(&sel, &axes, &runs, LaneChoice::scalar(), Shard::WHOLE));
    assert_eq!(alone, whole);
    let parts: Vec<grid::Grid> = (1..=3).map(|k| run_grid(&sel, &axes, &runs, LaneChoice::auto(), Shard { index: k, count: 3 })).collect();
    assert_eq!(grid::merge(&parts).unwrap(), whole);
    // A shard missing, or given twice, is named.
    assert!(grid::merge(&parts[..2]).unwrap_err().to_string().contains("missing"));
    assert!(grid::merge(&[parts[0].clone(), parts[0].clone(), parts[1].clone(), parts[2].clone()]).unwrap_err().to_string().contains("two parts"));
    // Parts of another grid are refused with the key that differs.
    let other = run_grid(&circle(&["kappa=9"]), &axes, &runs, LaneChoice::auto(), Shard { index: 3, count: 3 });
    let e = grid::merge(&[parts[0].clone(), parts[1].clone(), other]).unwrap_err().to_string();
    assert!(e.contains("scenario.kappa"), "{e}");
}

/// Bad axes are refused before any run, naming the key (and the value).
#[test]
fn bad_axes_are_refused_before_any_run_with_the_key_named() {
    let refused = |axes: &[&str], runs: CellRuns| {
        let axes: Vec<Axis> = axes.iter().map(|a| axis(a)).collect();
        grid::grid(&circle(&["perturbation.radius=0.3"]), &axes, &runs, LaneChoice::auto(), Shard::WHOLE, &|| ()).unwrap_err().to_string()
    };
    let seeds = || CellRuns::Seeds(vec![1]);
    let e = refused(&["perturbation.amplitud=1,2"], seeds());
    assert!(e.contains("perturbation.amplitud"), "{e}");
    let e = refused(&["kappa=4,-1"], seeds());
    assert!(e.contains("--vary kappa=-1"), "{e}");
    let e = refused(&["perturbation.radius=0.2,0.3"], seeds());
    assert!(e.contains("also given by --set"), "{e}");
    let e = refused(&["kappa=1:101:1", "epsilon=0.01:1:0.01"], seeds());
    assert!(e.contains("cells, more than"), "{e}");
    let e = refused(&["kappa=4"], CellRuns::MonteCarlo(0));
    assert!(e.contains("--runs"), "{e}");
}

/// A Monte Carlo from a ball of radius 0.2 around p# on the circle: every start lies in the ball,
/// and the pull holds the baseline there more often than from uniform starts.
#[test]
fn monte_carlo_from_a_ball_around_the_bad_point_starts_in_the_ball() {
    let ball = Selection { sets: vec!["start={kind = \"ball\", center = \"bad\", radius = 0.2}".into()], ..circle(&[]) };
    let source = ball.load_one("test").unwrap();
    let p = scenario::prepare(source.clone()).unwrap();
    let bad = p.example.start_of(&p.example.bad_state());
    let mc = monte_carlo::monte_carlo(&source, 60, Shard::WHOLE, &|| ()).unwrap();
    for r in &mc.runs {
        let d: f64 = r.p0.iter().zip(&bad).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
        assert!(d <= 0.2 + 1e-12, "start {:?} is {d} from p#", r.p0);
    }
    let uniform = monte_carlo::monte_carlo(&circle(&[]).load_one("test").unwrap(), 60, Shard::WHOLE, &|| ()).unwrap();
    let rate = |m: &monte_carlo::MonteCarlo, c: &str| m.controllers.iter().find(|x| x.controller == c).unwrap().success_rate;
    assert!(rate(&mc, "nonhybrid") <= rate(&uniform, "nonhybrid"), "ball {} vs uniform {}", rate(&mc, "nonhybrid"), rate(&uniform, "nonhybrid"));
}

/// The command: files whole (JSON, CSV, Parquet, a figure per controller), shards merged by
/// `sweep merge` into the same JSON, bad input refused with nothing written.
#[test]
fn the_grid_command_writes_its_set_and_its_shards_merge_to_it() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["sweep", "grid", "circle", "--vary", "perturbation.amplitude=2,4", "--vary", "perturbation.radius=0.2,0.4", "--seeds", "1..3", "--controllers", "nonhybrid,hybrid"];
    let whole = dir.path().join("whole");
    let o = synseek_in(&[&args[..], &["--out", whole.to_str().unwrap()]].concat(), dir.path());
    assert!(o.status.success(), "{}", stderr_of(&o));
    assert_eq!(super::names_in(&whole), ["circle.grid.csv", "circle.grid.hybrid.svg", "circle.grid.json", "circle.grid.nonhybrid.svg", "circle.grid.parquet"]);
    let svg = std::fs::read_to_string(whole.join("circle.grid.hybrid.svg")).unwrap();
    roxmltree::Document::parse(&svg).expect("the figure is SVG");
    let csv = std::fs::read_to_string(whole.join("circle.grid.csv")).unwrap();
    assert!(csv.starts_with("cell,perturbation.amplitude,perturbation.radius,controller,runs,"), "{csv}");
    assert_eq!(csv.lines().count(), 1 + 4 * 2);
    let parts = dir.path().join("parts");
    for k in 1..=2 {
        let shard = format!("{k}/2");
        let o = synseek_in(&[&args[..], &["--out", parts.to_str().unwrap(), "--shard", &shard]].concat(), dir.path());
        assert!(o.status.success(), "{}", stderr_of(&o));
    }
    let merged = dir.path().join("merged");
    let o = synseek_in(&["sweep", "merge", "parts/circle.grid.shard-1-of-2.json", "parts/circle.grid.shard-2-of-2.json", "--out", merged.to_str().unwrap()], dir.path());
    assert!(o.status.success(), "{}", stderr_of(&o));
    for f in ["circle.grid.json", "circle.grid.csv"] {
        assert_eq!(std::fs::read(merged.join(f)).unwrap(), std::fs::read(whole.join(f)).unwrap(), "{f}");
    }
    let bad = dir.path().join("bad");
    let o = synseek_in(&["sweep", "grid", "circle", "--vary", "kappa=1:4:0", "--seeds", "1..2", "--out", bad.to_str().unwrap()], dir.path());
    assert!(!o.status.success());
    assert!(stderr_of(&o).contains("--vary kappa"), "{}", stderr_of(&o));
    assert!(!bad.exists(), "nothing written");
}
