//! `synseek report`: every scenario of a registry for a range of seeds plus the ε-sweep of each,
//! written to `<out>/REPORT.md` with the paper's claim, the measured numbers and the command behind
//! each, and one SVG figure per example in `<out>/figures/`. The README's "Results" table is a
//! copy of the report's, replaced between two markers by `--readme`.

pub mod figures;
pub mod grid_figure;
pub mod noise_figure;
pub mod paper_figure;

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;
use rayon::prelude::*;

use crate::app::sweep::eps::{EpsSweep, eps_sweep_with};
use crate::error::InputError;
use crate::io::files::{OutputSet, write_atomically};
use crate::simulation::scenario::{self, Registry};
use crate::simulation::summary::{RunSummary, summarize};

/// The ε factors of the report's sweeps.
pub const FACTORS: [f64; 3] = [1.0, 0.5, 0.25];

/// The claim of the escape scenarios (`*-escape`): the q-logic's part of the paper's argument.
const ESCAPE_CLAIM: &str = "the synergy at work (Sec. 3, Definition 6): from a critical point of V_1 other than the target, held there by the pull, the hybrid law jumps to q = 2 at once and reaches the target; the same law on V_1 without the q-logic (fixed-mode) stays trapped.";

/// Per (scenario, controller): the runs of every seed.
struct Row {
    scenario: String,
    controller: String,
    runs: Vec<RunSummary>,
}

/// Parses `A..B` (inclusive) or a single seed.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, InputError> {
    let bad = || InputError::new("--seeds", format!("expected A..B (inclusive) or N, got {text:?}"));
    let (a, b) = match text.split_once("..") {
        Some((a, b)) => (a.trim().parse::<u64>().map_err(|_| bad())?, b.trim().parse::<u64>().map_err(|_| bad())?),
        None => {
            let s = text.trim().parse::<u64>().map_err(|_| bad())?;
            (s, s)
        }
    };
    if a > b {
        return Err(bad());
    }
    let count = (b - a).saturating_add(1);
    if count > MAX_SEEDS as u64 {
        return Err(InputError::new("--seeds", format!("{text} is {count} seeds; at most {MAX_SEEDS} are allowed (each is a run of every scenario)")));
    }
    if b > i64::MAX as u64 {
        return Err(InputError::new("--seeds", format!("seeds are integers in 0..=2^63 - 1 (a TOML integer), got {b}")));
    }
    Ok((a..=b).collect())
}

/// The most seeds `--seeds A..B` may name.
pub const MAX_SEEDS: usize = 100_000;

/// Runs the report into `out`; returns REPORT.md's text.
pub fn report(registry: &Registry, out: &Path, seeds: &[u64], readme: Option<&Path>) -> anyhow::Result<String> {
    report_with(registry, out, seeds, readme, &|_| {})
}

/// [`report`], telling `progress` how many runs there are (once, with `Some(total)`) and then
/// after each run (`None`), for a progress bar.
pub fn report_with(registry: &Registry, out: &Path, seeds: &[u64], readme: Option<&Path>, progress: &(dyn Fn(Option<u64>) + Sync)) -> anyhow::Result<String> {
    if let Some(readme) = readme {
        check_block(readme, BEGIN, END)?;
    }
    let figures = out.join("figures");
    // Before the work: folders that cannot be written are refused at once.
    crate::io::files::create_dir(out)?;
    crate::io::files::create_dir(&figures)?;
    let names = registry.scenario_names();
    let sources: Vec<_> = names.iter().map(|n| registry.load(Some(n), None, &[])).collect::<Result<_, _>>()?;
    // Every (scenario, seed) prepared up front: bad input fails before any run.
    let jobs: Vec<(usize, u64, scenario::Prepared)> = sources
        .iter()
        .enumerate()
        .flat_map(|(i, s)| seeds.iter().map(move |&seed| (i, seed, s)))
        .map(|(i, seed, s)| {
            let mut src = s.clone();
            src.config.seed = seed;
            scenario::prepare(src).map(|p| (i, seed, p))
        })
        .collect::<Result<_, _>>()?;
    let runs: usize = jobs.iter().map(|(_, _, p)| p.config.controllers.len()).sum();
    progress(Some((runs + 2 * FACTORS.len() * sources.len()) as u64));
    let run = |p: &scenario::Prepared, l| {
        let out = p.run(l);
        progress(None);
        out
    };
    let outputs: Vec<(usize, u64, Vec<crate::simulation::RunOutput>)> = jobs.par_iter().map(|(i, seed, p)| (*i, *seed, p.config.controllers.par_iter().map(|&l| run(p, l)).collect())).collect();
    let sweeps: Vec<EpsSweep> = sources.par_iter().map(|s| eps_sweep_with(s, &FACTORS, &|| progress(None)).map(|r| r.0)).collect::<Result<_, _>>()?;

    if crate::simulation::interrupt::requested() {
        return Err(crate::simulation::interrupt::Interrupted("the report's runs were stopped early, so nothing was written".into()).into());
    }
    // REPORT.md and its figures are one set: replaced together, an earlier report's figures of
    // scenarios no longer there removed with it.
    let mut set = OutputSet::new(out, |name: &str| name == "REPORT.md" || (name.starts_with("figures/") && name.ends_with(".svg")));
    let mut rows: Vec<Row> = Vec::new();
    for (i, seed, outs) in &outputs {
        let p = &jobs.iter().find(|(j, s, _)| j == i && s == seed).expect("prepared").2;
        if *seed == seeds[0] {
            let traces: Vec<_> = outs.iter().map(|o| o.trace.clone()).collect();
            let title = format!("{} (seed {seed}): {}", p.name(), p.config.description);
            set.write_with(&format!("figures/{}.svg", p.name()), |tmp| figures::render(tmp, &title, p.example.projection(), &p.scene(), &traces))?;
            set.write_with(&format!("figures/{}.paper.svg", p.name()), |tmp| paper_figure::render(tmp, &title, p, &traces))?;
        }
        for o in outs {
            let s = summarize(&o.trace, p.config.t_end, p.config.tolerance, o.wall_seconds);
            match rows.iter_mut().find(|r| r.scenario == p.name() && r.controller == s.controller) {
                Some(r) => r.runs.push(s),
                None => rows.push(Row { scenario: p.name().to_string(), controller: s.controller.clone(), runs: vec![s] }),
            }
        }
    }
    let seeds_text = if seeds.len() == 1 { seeds[0].to_string() } else { format!("{}..{}", seeds[0], seeds[seeds.len() - 1]) };
    let table = results_table(&rows, &sweeps, &seeds_text);
    let mut md = String::new();
    let program = registry.program();
    writeln!(md, "# {program} results\n\nGenerated by `{program} report --seeds {seeds_text}`; every number below comes from the command shown with it.\n")?;
    writeln!(md, "## Summary\n\n{table}")?;
    for (s, sweep) in sources.iter().zip(&sweeps) {
        let c = &s.config;
        let claim = if c.name.ends_with("-escape") { ESCAPE_CLAIM } else { registry.find(&c.example).map(|r| r.claim).unwrap_or("(the example is not registered)") };
        writeln!(md, "## {}\n\n**Claim.** {}\n", c.name, claim)?;
        writeln!(md, "Per-seed verdicts (`{program} run {} --seed S`; tolerance {}, horizon {} s):\n", c.name, c.tolerance, c.t_end)?;
        writeln!(md, "| controller | seed | final distance | time to target | success | q jumps | theta switches | min clearance |\n|---|---|---|---|---|---|---|---|")?;
        for r in rows.iter().filter(|r| r.scenario == c.name) {
            for (seed, run) in seeds.iter().zip(&r.runs) {
                let ttt = run.time_to_target.map_or("never".into(), |t| format!("{t:.2}"));
                let clear = run.min_clearance.map_or("-".into(), |v| format!("{v:.3}"));
                writeln!(md, "| {} | {seed} | {:.4} | {ttt} | {} | {} | {} | {clear} |", r.controller, run.final_distance, if run.success { "yes" } else { "no" }, run.q_jumps, run.theta_switches)?;
            }
        }
        writeln!(
            md,
            "\nThe eps-sweep (`{program} sweep eps {} --factors 1,0.5,0.25`, seed {}): {}; slope of log e against log eps = {:.3}.\n",
            c.name,
            sweep.seed,
            sweep.rows.iter().map(|r| format!("e({}) = {:.4} over {:.1} s", r.factor, r.error, r.interval)).collect::<Vec<_>>().join(", "),
            sweep.slope
        )?;
        writeln!(md, "Every controller side by side:\n\n![{}](figures/{}.svg)\n", c.name, c.name)?;
        if let Some((_, _, p)) = jobs.iter().find(|(_, seed, p)| p.name() == c.name && *seed == seeds[0]) {
            let (number, _, caption) = paper_figure::layout(p);
            let what = number.map_or("As the paper would draw it".to_string(), |n| format!("As Fig. {n} of the paper draws it"));
            writeln!(md, "{what} (hybrid law red, its baseline blue): {caption}\n\n![{} as in the paper](figures/{}.paper.svg)\n", c.name, c.name)?;
        }
    }
    md += &crate::app::sweep::noise::report_section(out);
    set.write_bytes("REPORT.md", md.as_bytes())?;
    set.commit()?;
    if let Some(readme) = readme {
        replace_results(readme, &table, &seeds_text)?;
    }
    Ok(md)
}

/// The summary table: a row per example and controller.
fn results_table(rows: &[Row], sweeps: &[EpsSweep], seeds: &str) -> String {
    let mut t = String::from(
        "| example | controller | success (seeds ".to_string() + seeds + ") | mean final distance | worst final distance | min clearance | eps-sweep slope |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let n = r.runs.len();
        let ok = r.runs.iter().filter(|x| x.success).count();
        // An abnormal run (non-finite state, Zeno guard, left C ∪ D) has no final distance (NaN):
        // it is left out of the mean and the worst value, said in the cell, and counted a failure.
        let finished: Vec<f64> = r.runs.iter().filter(|x| x.termination_detail.is_normal()).map(|x| x.final_distance).collect();
        let left_out = match n - finished.len() {
            0 => String::new(),
            1 => " (1 abnormal run left out)".into(),
            k => format!(" ({k} abnormal runs left out)"),
        };
        let (mean, worst) = if finished.is_empty() {
            ("-".to_string(), "-".to_string())
        } else {
            (format!("{:.4}{left_out}", finished.iter().sum::<f64>() / finished.len() as f64), format!("{:.4}", finished.iter().copied().fold(f64::MIN, f64::max)))
        };
        let clear = r.runs.iter().filter_map(|x| x.min_clearance).reduce(f64::min).map_or("-".into(), |v| format!("{v:.3}"));
        let slope = if r.controller == "hybrid" { sweeps.iter().find(|s| s.scenario == r.scenario).map_or("-".into(), |s| format!("{:.2}", s.slope)) } else { "-".into() };
        t += &format!("| {} | {} | {ok}/{n} | {mean} | {worst} | {clear} | {slope} |\n", r.scenario, r.controller);
    }
    t += "\nMean and worst final distances are over the runs that reached their horizon; a run that ended abnormally has no final distance, is left out of both (the cell says how many) and counts as a failure.\n";
    t
}

const BEGIN: &str = "<!-- results:begin (generated by synseek report --readme README.md; do not edit) -->";
const END: &str = "<!-- results:end -->";

/// Replaces the README's generated results block.
fn replace_results(readme: &Path, table: &str, seeds: &str) -> anyhow::Result<()> {
    let body = format!("Measured by `synseek report --seeds {seeds} --readme README.md` (per-seed numbers and figures in `REPORT.md`):\n\n{table}");
    replace_block(readme, BEGIN, END, &body)
}

/// Replaces the text between the lines `begin` and `end` of a generated block in `readme`.
/// Checks, before any work, that `readme` can be read and has the block between `begin` and
/// `end` that the work will replace: a bad `--readme` is bad input (exit 2), found at once.
pub fn check_block(readme: &Path, begin: &str, end: &str) -> Result<(), InputError> {
    let field = format!("--readme {}", readme.display());
    let text = std::fs::read_to_string(readme).map_err(|e| InputError::new(&field, format!("cannot be read: {e}")))?;
    block(&text, begin, end).map(|_| ()).map_err(|why| InputError::new(&field, why))
}

/// Where the generated block of `text` is: the byte offsets of its `begin` line and of its `end`
/// line, which must each appear once, `end` after `begin` (anything else would replace the wrong
/// text, or duplicate the file's).
fn block(text: &str, begin: &str, end: &str) -> Result<(usize, usize), String> {
    let (Some(a), Some(b)) = (text.find(begin), text.find(end)) else {
        return Err(format!("has no generated block to replace (a line `{begin}`, then `{end}`)"));
    };
    if text.matches(begin).count() > 1 || text.matches(end).count() > 1 {
        return Err(format!("has its block's markers more than once (`{begin}`, `{end}`); keep one of each"));
    }
    if b < a + begin.len() {
        return Err(format!("has the end of its block (`{end}`) before its beginning (`{begin}`)"));
    }
    Ok((a, b))
}

/// Replaces the block between `begin` and `end` of `readme` by `body`.
pub fn replace_block(readme: &Path, begin: &str, end: &str, body: &str) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(readme).with_context(|| format!("cannot read {}", readme.display()))?;
    let (a, b) = block(&text, begin, end).map_err(|why| InputError::new(format!("--readme {}", readme.display()), why))?;
    let new = format!("{}{begin}\n{body}{}", &text[..a], &text[b..]);
    write_atomically(readme, new.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::hybrid::Termination;

    fn run(final_distance: f64, termination: Termination) -> RunSummary {
        RunSummary {
            controller: "synergistic".into(),
            final_distance,
            time_to_target: None,
            success: false,
            q_jumps: 0,
            theta_switches: 0,
            steps: 1,
            wall_seconds: 0.0,
            max_perturbation: 0.0,
            termination: "t".into(),
            min_clearance: None,
            collisions: None,
            termination_detail: termination,
        }
    }

    /// An abnormal run's NaN final distance does not make the mean NaN: it is left out, and the
    /// cell says how many were.
    #[test]
    fn an_abnormal_run_is_left_out_of_the_means_and_counted() {
        let abnormal = Termination::NonFinite { t: 1.0 };
        let rows =
            [Row { scenario: "holonomic".into(), controller: "synergistic".into(), runs: vec![run(2.0, Termination::TimeReached), run(f64::NAN, abnormal), run(4.0, Termination::TimeReached)] }];
        let table = results_table(&rows, &[], "1..3");
        let line = table.lines().find(|l| l.starts_with("| holonomic")).unwrap();
        assert!(!line.contains("NaN"), "{line}");
        assert!(line.contains("| 0/3 | 3.0000 (1 abnormal run left out) | 4.0000 |"), "{line}");
    }
}
