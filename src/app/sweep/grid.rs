//! `synseek sweep grid`: where a method breaks as its parameters vary. The cartesian product of
//! any scenario keys (each a list or a range of values, the keys of `--set`), and in each cell
//! either the runs of a list of seeds (the scenario's start, θ schedules of those seeds) or a Monte
//! Carlo study (starts from the scenario's distribution). Each cell is summarised per controller
//! as the Monte Carlo is (success rate with its Wilson interval, final distances, q-jumps,
//! terminations) and its runs dropped, so that memory does not grow with the runs.
//!
//! Cell c's runs are a pure function of (scenario, axes, c): cells run in parallel (their runs in
//! SIMD lanes where the example has a lane model), and a grid split into shards (cells c with
//! c mod N = K - 1) merges back to the same result.

use std::collections::BTreeMap;
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::monte_carlo::{self, McController, McRun, Names, Shard};
use super::stats::quantile;
use crate::error::InputError;
use crate::simulation::RunSettings;
use crate::simulation::Runnable;
use crate::simulation::lanes::LaneChoice;
use crate::simulation::scenario::{self, Prepared, Selection, Source};
use crate::simulation::summary::summarize;

/// The most cells a grid may have (each is a study of its own; a larger grid is split into
/// shards, or its axes made coarser).
pub const MAX_CELLS: usize = 10_000;

/// The most values one axis may have.
pub const MAX_VALUES: usize = super::MAX_LIST;

/// The most axes (keys varied at once).
pub const MAX_AXES: usize = 6;

/// One varied key and its values (TOML, as `--set` takes them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The scenario key, dotted for tables (`perturbation.amplitude`).
    pub key: String,
    /// Its values, in order.
    pub values: Vec<String>,
}

impl Axis {
    /// Parses `--vary KEY=V1,V2,...` or `--vary KEY=START:STOP:STEP` (inclusive of STOP where the
    /// steps reach it; a value is written with as many decimals as the range's numbers have).
    pub fn parse(text: &str) -> Result<Axis, InputError> {
        let (key, values) = text.split_once('=').ok_or_else(|| InputError::new("--vary", format!("expected KEY=V1,V2,... or KEY=START:STOP:STEP, got {text:?}")))?;
        let key = key.trim().to_string();
        let field = format!("--vary {key}");
        scenario::overrides::key_path(&key).map_err(|why| InputError::new(&field, why))?;
        let values = values.trim();
        let list: Vec<String> = if !values.starts_with('[') && !values.starts_with('{') && values.matches(':').count() == 2 { range(&field, values)? } else { split_list(values) };
        if list.is_empty() || list.len() > MAX_VALUES || list.iter().any(|v| v.is_empty()) {
            return Err(InputError::new(&field, format!("give 1 to {MAX_VALUES} values, none empty, got {values:?}")));
        }
        for (k, v) in list.iter().enumerate() {
            if list[..k].contains(v) {
                return Err(InputError::new(&field, format!("{v} is given twice; each cell is run once")));
            }
        }
        Ok(Axis { key, values: list })
    }
}

/// `START:STOP:STEP` as its values.
fn range(field: &str, text: &str) -> Result<Vec<String>, InputError> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let nums: Vec<f64> = parts.iter().map(|p| p.parse::<f64>()).collect::<Result<_, _>>().map_err(|_| InputError::new(field, format!("a range is START:STOP:STEP of numbers, got {text:?}")))?;
    let (start, stop, step) = (nums[0], nums[1], nums[2]);
    if !nums.iter().all(|x| x.is_finite()) {
        return Err(InputError::new(field, format!("a range's numbers are finite, got {text:?}")));
    }
    if step == 0.0 {
        return Err(InputError::new(field, format!("the step of {text:?} is 0")));
    }
    if (stop - start) * step < 0.0 {
        return Err(InputError::new(field, format!("the step of {text:?} goes away from STOP (its sign must be that of STOP - START)")));
    }
    // The count, with a margin for the rounding of STEP in binary (0.3:0.5:0.1 has 3 values).
    let count = ((stop - start) / step + 1e-9).floor() + 1.0;
    if count > MAX_VALUES as f64 {
        return Err(InputError::new(field, format!("{text:?} has {count} values, more than {MAX_VALUES}")));
    }
    let decimals = parts.iter().map(|p| p.split_once('.').map_or(0, |(_, d)| d.trim_end_matches(|c: char| !c.is_ascii_digit()).len())).max().unwrap_or(0);
    let integers = parts.iter().all(|p| !p.contains(['.', 'e', 'E']));
    Ok((0..count as usize)
        .map(|k| {
            let v = start + k as f64 * step;
            if integers { format!("{}", v.round() as i64) } else { format!("{v:.decimals$}") }
        })
        .collect())
}

/// `V1,V2,...` split at the commas outside brackets, braces and quotes (a value may be an array).
fn split_list(text: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let (mut depth, mut quoted) = (0i32, false);
    for c in text.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if depth == 0 && !quoted => {
                out.push(String::new());
                continue;
            }
            _ => {}
        }
        out.last_mut().expect("one value").push(c);
    }
    out.into_iter().map(|v| v.trim().to_string()).collect()
}

/// What each cell runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CellRuns {
    /// The scenario's start under the θ schedules of these seeds (`--seeds A..B`).
    Seeds(Vec<u64>),
    /// A Monte Carlo study of this many starts (`--runs N`), from the scenario's `[start]`.
    MonteCarlo(usize),
}

impl CellRuns {
    /// Runs per cell and controller.
    pub fn len(&self) -> usize {
        match self {
            CellRuns::Seeds(s) => s.len(),
            CellRuns::MonteCarlo(n) => *n,
        }
    }
}

/// One (cell, controller) of the grid.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GridRow {
    /// The cell's index (row-major over the axes, the last axis fastest).
    pub cell: usize,
    /// The cell's value of each axis, in the axes' order.
    pub values: Vec<String>,
    /// The controller's statistics over the cell's runs (as `sweep monte-carlo` gives them).
    #[serde(flatten)]
    pub stats: McController,
    /// The median, 90th percentile and largest final distance.
    pub final_distance_median: f64,
    /// The 90th percentile of the final distances.
    pub final_distance_p90: f64,
    /// The largest final distance.
    pub final_distance_max: f64,
}

/// A grid study, `<out>/<scenario>.grid.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Grid {
    /// The scenario's name.
    pub scenario: String,
    /// The varied keys.
    pub axes: Vec<Axis>,
    /// What each cell runs.
    pub runs: CellRuns,
    /// The controllers, in the scenario's order.
    pub controllers: Vec<String>,
    /// The number of cells of the whole grid (all shards).
    pub cells: usize,
    /// A row per (cell, controller), by cell then controller.
    pub rows: Vec<GridRow>,
    /// Which shard this is (absent for a whole or merged grid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// Everything that defines the study (the base scenario's values, the axes, the runs, the
    /// version), so that `sweep merge` refuses parts of different grids.
    pub study: BTreeMap<String, serde_json::Value>,
}

/// Every cell's values, row-major (the last axis fastest), refused beyond [`MAX_CELLS`].
pub fn cells(axes: &[Axis]) -> Result<Vec<Vec<String>>, InputError> {
    if axes.is_empty() || axes.len() > MAX_AXES {
        return Err(InputError::new("--vary", format!("vary 1 to {MAX_AXES} keys, got {}", axes.len())));
    }
    for (k, a) in axes.iter().enumerate() {
        if axes[..k].iter().any(|b| b.key == a.key) {
            return Err(InputError::new(format!("--vary {}", a.key), "is varied twice; give its values in one --vary"));
        }
    }
    let count = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len())).filter(|&n| n <= MAX_CELLS);
    let Some(count) = count else {
        let sizes: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
        return Err(InputError::new("--vary", format!("the grid has {} cells, more than {MAX_CELLS}; split it into shards or use fewer values", sizes.join(" x "))));
    };
    Ok((0..count)
        .map(|mut c| {
            let mut values = vec![String::new(); axes.len()];
            for (k, a) in axes.iter().enumerate().rev() {
                values[k] = a.values[c % a.values.len()].clone();
                c /= a.values.len();
            }
            values
        })
        .collect())
}

/// The scenario of one cell: `selection` with the cell's `key=value` after its own overrides.
fn cell_selection(selection: &Selection, axes: &[Axis], values: &[String]) -> Selection {
    let mut s = selection.clone();
    s.sets.extend(axes.iter().zip(values).map(|(a, v)| format!("{}={v}", a.key)));
    s
}

/// Checks the whole grid before any run: each axis's values alone (an error names the key and the
/// value), then every cell (values that are fine alone but not together, as δ beyond a family's
/// range). Returns each cell's scenario.
pub fn prepare_cells(selection: &Selection, axes: &[Axis], runs: &CellRuns) -> Result<Vec<Source>, InputError> {
    let all = cells(axes)?;
    match runs {
        CellRuns::Seeds(s) if s.is_empty() => return Err(InputError::new("--seeds", "give at least one seed")),
        CellRuns::MonteCarlo(n) => monte_carlo::check_runs(*n)?,
        _ => {}
    }
    if let Some(fixed) = selection.sets.iter().find_map(|s| s.split_once('=').map(|(k, _)| k.trim().to_string()).filter(|k| axes.iter().any(|a| a.key == *k))) {
        return Err(InputError::new(format!("--vary {fixed}"), "is also given by --set; give it in one of them"));
    }
    for a in axes {
        for v in &a.values {
            let mut one = selection.clone();
            one.sets.push(format!("{}={v}", a.key));
            one.load_one("sweep grid").and_then(scenario::prepare).map_err(|e| InputError::new(format!("--vary {}={v}", a.key), e.to_string()))?;
        }
    }
    all.iter()
        .map(|values| {
            let cell = cell_selection(selection, axes, values);
            let source = cell.load_one("sweep grid")?;
            scenario::prepare(source.clone()).map_err(|e| {
                let named: Vec<String> = axes.iter().zip(values).map(|(a, v)| format!("{}={v}", a.key)).collect();
                InputError::new(format!("--vary cell {}", named.join(" ")), e.to_string())
            })?;
            Ok(source)
        })
        .collect()
}

/// The fingerprint of a grid (see [`Grid::study`]): the base scenario's, the axes and the runs.
fn fingerprint(base: &Source, axes: &[Axis], runs: &CellRuns) -> BTreeMap<String, serde_json::Value> {
    let mut study = monte_carlo::fingerprint(&base.config, runs.len());
    study.insert("grid.axes".into(), serde_json::to_value(axes).unwrap_or_default());
    study.insert("grid.runs".into(), serde_json::to_value(runs).unwrap_or_default());
    study
}

/// Runs the grid's cells of `shard`; `progress` is called after each run of a cell (a start of a
/// Monte Carlo cell, a seed of a seeds cell). Every cell is checked first ([`prepare_cells`]).
pub fn grid(selection: &Selection, axes: &[Axis], runs: &CellRuns, lanes: LaneChoice, shard: Shard, progress: &(dyn Fn() + Sync)) -> Result<Grid, InputError> {
    let sources = prepare_cells(selection, axes, runs)?;
    shard.check(sources.len())?;
    let values = cells(axes)?;
    let base = selection.load_one("sweep grid")?;
    let controllers: Vec<String> = base.config.controllers.iter().map(|l| l.name().to_string()).collect();
    let names = Names::default();
    let rows: Vec<Vec<GridRow>> = sources
        .par_iter()
        .enumerate()
        .filter(|(c, _)| shard.contains(*c))
        .map(|(c, source)| {
            if source.stop.requested() {
                return Ok(Vec::new());
            }
            let cell_runs = match runs {
                CellRuns::MonteCarlo(n) => monte_carlo::monte_carlo_in(source, *n, Shard::WHOLE, lanes, progress)?.runs,
                CellRuns::Seeds(seeds) => seed_runs(source, seeds, lanes, &names, progress)?,
            };
            Ok(summarise_cell(c, &values[c], &controllers, cell_runs))
        })
        .collect::<Result<_, InputError>>()?;
    Ok(Grid {
        scenario: base.config.name.clone(),
        axes: axes.to_vec(),
        runs: runs.clone(),
        controllers,
        cells: sources.len(),
        rows: rows.into_iter().flatten().collect(),
        shard: (shard != Shard::WHOLE).then_some(shard),
        study: fingerprint(&base, axes, runs),
    })
}

/// The runs of `source` from its own start under each of `seeds`' θ schedules (what
/// `synseek run SCENARIO --seed S` runs), every controller, in SIMD lanes where the example has
/// them; as rows of a Monte Carlo (index k for seed k).
pub fn seed_runs(source: &Source, seeds: &[u64], lanes: LaneChoice, names: &Names, progress: &(dyn Fn() + Sync)) -> Result<Vec<McRun>, InputError> {
    let chunk = lanes.width.max(1);
    let indexed: Vec<(usize, u64)> = seeds.iter().copied().enumerate().collect();
    let rows: Vec<Vec<McRun>> = indexed
        .par_chunks(chunk)
        .map(|part| {
            if source.stop.requested() {
                return Ok(Vec::new());
            }
            let prepared: Vec<Prepared> = part.iter().map(|&(_, s)| super::variant(source, |c| c.seed = s)).collect::<Result<_, _>>()?;
            let jobs: Vec<(&dyn Runnable, &RunSettings)> = prepared.iter().map(|p| (p.example.as_ref(), &p.settings)).collect();
            let mut rows = Vec::new();
            for &law in &prepared[0].config.controllers {
                let outputs = prepared[0].example.run_many(law, &jobs, lanes);
                for ((&(k, s), p), o) in part.iter().zip(&prepared).zip(outputs) {
                    let r = summarize(&o.trace, p.config.t_end, p.config.tolerance, o.wall_seconds);
                    let x0 = p.example.initial_state();
                    rows.push(McRun::of(k, s, p.config.q0, Arc::from(p.example.start_of(&x0)), p.example.display(&x0), &r, names));
                }
            }
            part.iter().for_each(|_| progress());
            Ok(rows)
        })
        .collect::<Result<_, InputError>>()?;
    Ok(rows.into_iter().flatten().collect())
}

/// A cell's rows: its runs' statistics per controller (those of `monte_carlo::summarise`) and
/// final distance quantiles.
fn summarise_cell(cell: usize, values: &[String], controllers: &[String], runs: Vec<McRun>) -> Vec<GridRow> {
    let distances: Vec<Vec<f64>> = controllers.iter().map(|c| runs.iter().filter(|r| *r.controller == **c).map(|r| r.final_distance).collect()).collect();
    let mc = monte_carlo::summarise("", 0, 0, controllers, runs);
    mc.controllers
        .into_iter()
        .zip(distances)
        .map(|(stats, d)| GridRow {
            cell,
            values: values.to_vec(),
            final_distance_median: quantile(&d, 0.5).unwrap_or(f64::NAN),
            final_distance_p90: quantile(&d, 0.9).unwrap_or(f64::NAN),
            final_distance_max: d.iter().copied().reduce(f64::max).unwrap_or(f64::NAN),
            stats,
        })
        .collect()
}

/// Merges shards of one grid; refuses parts of different grids, a cell in two parts, and a grid
/// with cells missing (naming the first).
pub fn merge(parts: &[Grid]) -> Result<Grid, InputError> {
    let Some(first) = parts.first() else {
        return Err(InputError::new("sweep merge", "give at least one file"));
    };
    let mut rows: Vec<GridRow> = Vec::new();
    let mut seen = vec![false; first.cells];
    for p in parts {
        if let Some(key) = first.study.keys().chain(p.study.keys()).find(|k| first.study.get(*k) != p.study.get(*k)) {
            return Err(InputError::new("sweep merge", format!("the parts are of different grids: {key} is {} in one and {} in another", show(first.study.get(key)), show(p.study.get(key)))));
        }
        let mut cells_of_part: Vec<usize> = p.rows.iter().map(|r| r.cell).collect();
        cells_of_part.dedup();
        for c in cells_of_part {
            match seen.get_mut(c) {
                Some(s) if !*s => *s = true,
                Some(_) => return Err(InputError::new("sweep merge", format!("cell {c} appears in two parts"))),
                None => return Err(InputError::new("sweep merge", format!("cell {c} is beyond the grid's {} cells", first.cells))),
            }
        }
        rows.extend(p.rows.iter().cloned());
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        let count = seen.iter().filter(|s| !**s).count();
        return Err(InputError::new("sweep merge", format!("{count} of the grid's {} cells are missing (the first is cell {missing}): a shard was not given", first.cells)));
    }
    rows.sort_by_key(|r| (r.cell, first.controllers.iter().position(|c| *c == r.stats.controller)));
    Ok(Grid { rows, shard: None, ..first.clone() })
}

fn show(v: Option<&serde_json::Value>) -> String {
    v.map_or("absent".into(), |v| v.to_string())
}

/// One CSV row per (cell, controller): the varied keys as columns, then the statistics.
pub fn write_csv(g: &Grid, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let quote = |v: &str| if v.contains([',', '"']) { format!("\"{}\"", v.replace('"', "\"\"")) } else { v.to_string() };
    let keys: Vec<String> = g.axes.iter().map(|a| quote(&a.key)).collect();
    writeln!(
        w,
        "cell,{},controller,runs,successes,success_rate,wilson_low,wilson_high,final_distance_median,final_distance_p90,final_distance_max,median_time_to_target,q_jumps_median,q_jumps_p90,share_jumped,abnormal",
        keys.join(",")
    )?;
    for r in &g.rows {
        let s = &r.stats;
        let values: Vec<String> = r.values.iter().map(|v| quote(v)).collect();
        let abnormal: Vec<String> = s.abnormal.iter().map(|(k, n)| format!("{k}: {n}")).collect();
        writeln!(
            w,
            "{},{},{},{},{},{:.6},{:.6},{:.6},{:.6e},{:.6e},{:.6e},{},{},{},{:.6},{}",
            r.cell,
            values.join(","),
            s.controller,
            s.runs,
            s.successes,
            s.success_rate,
            s.wilson_95.0,
            s.wilson_95.1,
            r.final_distance_median,
            r.final_distance_p90,
            r.final_distance_max,
            s.median_time_to_target.map_or(String::new(), |t| format!("{t:.4}")),
            s.q_jumps_median,
            s.q_jumps_p90,
            s.share_jumped,
            quote(&abnormal.join("; "))
        )?;
    }
    Ok(())
}

/// The rows as an Arrow batch: the columns of the CSV, a varied key as Float64 where all its
/// values are numbers (else as text); the schema's metadata holds the study's fingerprint.
pub fn batch(g: &Grid) -> crate::io::export::arrow::RecordBatch {
    let r = &g.rows;
    let mut cols = crate::io::export::arrow::Columns::default().u64("cell", r.iter().map(|r| r.cell as u64));
    for (k, a) in g.axes.iter().enumerate() {
        let numbers: Option<Vec<f64>> = r.iter().map(|r| r.values[k].parse::<f64>().ok()).collect();
        cols = match numbers {
            Some(v) => cols.f64(&a.key, v),
            None => cols.str(&a.key, r.iter().map(|r| r.values[k].clone())),
        };
    }
    cols.str("controller", r.iter().map(|r| &r.stats.controller))
        .u64("runs", r.iter().map(|r| r.stats.runs as u64))
        .u64("successes", r.iter().map(|r| r.stats.successes as u64))
        .f64("success_rate", r.iter().map(|r| r.stats.success_rate))
        .f64("wilson_low", r.iter().map(|r| r.stats.wilson_95.0))
        .f64("wilson_high", r.iter().map(|r| r.stats.wilson_95.1))
        .f64("final_distance_median", r.iter().map(|r| r.final_distance_median))
        .f64("final_distance_p90", r.iter().map(|r| r.final_distance_p90))
        .f64("final_distance_max", r.iter().map(|r| r.final_distance_max))
        .opt_f64("median_time_to_target", r.iter().map(|r| r.stats.median_time_to_target))
        .f64("q_jumps_median", r.iter().map(|r| r.stats.q_jumps_median))
        .f64("q_jumps_p90", r.iter().map(|r| r.stats.q_jumps_p90))
        .f64("share_jumped", r.iter().map(|r| r.stats.share_jumped))
        .str("abnormal", r.iter().map(|r| r.stats.abnormal.iter().map(|(k, n)| format!("{k}: {n}")).collect::<Vec<_>>().join("; ")))
        .finish([("synseek.scenario".into(), g.scenario.clone()), ("synseek.study".into(), serde_json::to_string(&g.study).unwrap_or_default())].into())
}

/// The table printed by `sweep grid`.
pub fn table(g: &Grid) -> String {
    let per = match &g.runs {
        CellRuns::Seeds(s) => format!("seeds {}..{}", s.first().copied().unwrap_or(0), s.last().copied().unwrap_or(0)),
        CellRuns::MonteCarlo(n) => format!("{n} Monte Carlo starts"),
    };
    let keys: Vec<&str> = g.axes.iter().map(|a| a.key.as_str()).collect();
    let width = |k: usize| keys[k].len().max(g.rows.iter().map(|r| r.values[k].len()).max().unwrap_or(0));
    let mut out = format!("grid {} ({} cells, {per} per cell)\n", g.scenario, g.cells);
    for (k, key) in keys.iter().enumerate() {
        out += &format!("{key:<w$} ", w = width(k));
    }
    out += &format!("{:<12} {:>8} {:>17} {:>12} {:>12} {:>8}  {}\n", "controller", "success", "95% Wilson", "median dist", "p90 dist", "q-jumps", "abnormal");
    for r in &g.rows {
        for (k, v) in r.values.iter().enumerate() {
            out += &format!("{v:<w$} ", w = width(k));
        }
        let s = &r.stats;
        out += &format!(
            "{:<12} {:>7.1}% {:>17} {:>12.3e} {:>12.3e} {:>8.1}  {:?}\n",
            s.controller,
            100.0 * s.success_rate,
            format!("[{:.3}, {:.3}]", s.wilson_95.0, s.wilson_95.1),
            r.final_distance_median,
            r.final_distance_p90,
            s.q_jumps_median,
            s.abnormal
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_lists_and_ranges_and_refuse_bad_ones() {
        assert_eq!(Axis::parse("kappa=4,8").unwrap().values, ["4", "8"]);
        assert_eq!(Axis::parse("perturbation.radius=0.3:0.5:0.1").unwrap().values, ["0.3", "0.4", "0.5"]);
        assert_eq!(Axis::parse("kappa=8:2:-2").unwrap().values, ["8", "6", "4", "2"]);
        assert_eq!(Axis::parse("theta0=[1, 1],[1, -1]").unwrap().values, ["[1, 1]", "[1, -1]"]);
        for (text, why) in [("kappa=1:2:0", "is 0"), ("kappa=1:2:-1", "away from"), ("kappa=4,4", "twice"), ("kappa", "expected"), ("kappa=1:x:1", "numbers"), ("kappa=", "1 to")] {
            let e = Axis::parse(text).unwrap_err().to_string();
            assert!(e.contains(why), "{text}: {e}");
        }
    }

    #[test]
    fn cells_are_the_cartesian_product_last_axis_fastest_and_bounded() {
        let a = Axis { key: "a".into(), values: vec!["1".into(), "2".into()] };
        let b = Axis { key: "b".into(), values: vec!["x".into(), "y".into(), "z".into()] };
        let c = cells(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(c.len(), 6);
        assert_eq!(c[1], ["1", "y"]);
        assert_eq!(c[3], ["2", "x"]);
        let big = Axis { key: "c".into(), values: (0..1000).map(|k| k.to_string()).collect() };
        let d = Axis { key: "d".into(), values: (0..11).map(|k| k.to_string()).collect() };
        assert!(cells(&[big, d]).unwrap_err().to_string().contains("1000 x 11"));
        assert!(cells(&[a.clone(), a]).unwrap_err().to_string().contains("twice"));
    }
}
