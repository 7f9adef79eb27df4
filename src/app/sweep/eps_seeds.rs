//! `sweep eps --seeds A..B`: the eps-sweep of `sweep::eps` repeated for several θ schedules. A
//! single schedule can hide how the tracking error scales: a schedule with a long θ = 0 stretch or
//! an early q-jump can dominate one factor's error. Per factor this reports the median, the
//! smallest and the largest error over the seeds, and fits the slope of log e against log ε to the
//! medians (Theorem 2, first-order averaging: about 1).

use serde::Serialize;

use super::eps::{EpsSweep, eps_sweeps};
use super::stats::{quantile, slope};
use crate::error::InputError;
use crate::simulation::lanes::LaneChoice;
use crate::simulation::scenario::Source;

/// One factor over the seeds.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EpsSeedsRow {
    /// The factor f of ε = f ε_paper.
    pub factor: f64,
    /// ε.
    pub epsilon: f64,
    /// The median of the seeds' errors.
    pub median: f64,
    /// The smallest error over the seeds.
    pub min: f64,
    /// The largest error over the seeds.
    pub max: f64,
    /// The error of each seed, in the seeds' order.
    pub errors: Vec<f64>,
}

/// The multi-seed sweep, `<out>/<scenario>.eps-sweep-seeds.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EpsSeeds {
    /// The scenario's name.
    pub scenario: String,
    /// The seeds of the θ schedules.
    pub seeds: Vec<u64>,
    /// One row per factor.
    pub rows: Vec<EpsSeedsRow>,
    /// Least-squares slope of log(median e) against log ε.
    pub slope_of_medians: f64,
    /// The slope of each seed's own sweep.
    pub slopes: Vec<f64>,
}

/// Runs the eps-sweep of `source` with each seed, a factor's runs of several seeds stepped
/// together in the CPU's widest SIMD lanes ([`eps_sweep_seeds_in`] chooses them).
pub fn eps_sweep_seeds(source: &Source, factors: &[f64], seeds: &[u64]) -> Result<EpsSeeds, InputError> {
    eps_sweep_seeds_in(source, factors, seeds, LaneChoice::auto(), &|| {})
}

/// [`eps_sweep_seeds`] in the given lanes (the result is the same for every choice), calling
/// `progress` after each run.
pub fn eps_sweep_seeds_in(source: &Source, factors: &[f64], seeds: &[u64], lanes: LaneChoice, progress: &(dyn Fn() + Sync)) -> Result<EpsSeeds, InputError> {
    if seeds.is_empty() {
        return Err(InputError::new("--seeds", "give at least one seed"));
    }
    let sweeps: Vec<EpsSweep> = eps_sweeps(source, factors, seeds, lanes, progress)?.into_iter().map(|r| r.0).collect();
    let rows: Vec<EpsSeedsRow> = factors
        .iter()
        .enumerate()
        .map(|(k, &factor)| {
            let errors: Vec<f64> = sweeps.iter().map(|s| s.rows[k].error).collect();
            EpsSeedsRow {
                factor,
                epsilon: sweeps[0].rows[k].epsilon,
                median: quantile(&errors, 0.5).unwrap_or(f64::NAN),
                min: errors.iter().copied().fold(f64::INFINITY, f64::min),
                max: errors.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                errors,
            }
        })
        .collect();
    let x: Vec<f64> = rows.iter().map(|r| r.epsilon.ln()).collect();
    let y: Vec<f64> = rows.iter().map(|r| r.median.max(1e-300).ln()).collect();
    Ok(EpsSeeds {
        scenario: source.config.name.clone(),
        seeds: seeds.to_vec(),
        slope_of_medians: if rows.len() >= 2 { slope(&x, &y) } else { f64::NAN },
        slopes: sweeps.iter().map(|s| s.slope).collect(),
        rows,
    })
}

/// The table printed by `sweep eps --seeds`.
pub fn table(s: &EpsSeeds) -> String {
    let mut out = format!(
        "eps-sweep {} over seeds {:?} (error = max |x_ES - x_avg| while the q sequences agree)\n{:>8} {:>10} {:>10} {:>10} {:>10}  per seed\n",
        s.scenario, s.seeds, "factor", "epsilon", "median", "min", "max"
    );
    for r in &s.rows {
        let each: Vec<String> = r.errors.iter().map(|e| format!("{e:.3}")).collect();
        out += &format!("{:>8.4} {:>10.5} {:>10.4} {:>10.4} {:>10.4}  {}\n", r.factor, r.epsilon, r.median, r.min, r.max, each.join(" "));
    }
    let each: Vec<String> = s.slopes.iter().map(|v| format!("{v:.2}")).collect();
    out += &format!("slope of log(median e) against log eps: {:.3}; per seed: {}\n", s.slope_of_medians, each.join(" "));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::sweep::eps::eps_sweep;

    /// Each seed's column is that seed's own sweep, and the median, min and max are those of the
    /// column (three seeds: the median is the middle one).
    #[test]
    fn the_rows_summarise_each_seeds_own_sweep() {
        let source = crate::simulation::scenario::load(Some("circle"), None, &["t_end=4".to_string()]).unwrap();
        let seeds = [1, 2, 3];
        let s = eps_sweep_seeds(&source, &[1.0, 0.5], &seeds).unwrap();
        for (i, &seed) in seeds.iter().enumerate() {
            let mut one = source.clone();
            one.config.seed = seed;
            let single = eps_sweep(&one, &[1.0, 0.5]).unwrap().0;
            for (k, row) in s.rows.iter().enumerate() {
                assert_eq!(row.errors[i], single.rows[k].error, "seed {seed}, factor {}", row.factor);
            }
            assert_eq!(s.slopes[i], single.slope);
        }
        for row in &s.rows {
            let mut e = row.errors.clone();
            e.sort_by(f64::total_cmp);
            assert_eq!((row.min, row.median, row.max), (e[0], e[1], e[2]));
        }
    }

    /// A factor's runs of several seeds in lanes of any width give the sweep of each run alone
    /// (width 1): five seeds in ensembles of 2, 4 and 16 (groups of 2, 2 and 1; 4 and 1; 5).
    #[test]
    fn every_lane_width_gives_the_runs_alone() {
        let source = crate::simulation::scenario::load(Some("circle"), None, &["t_end=4".to_string()]).unwrap();
        let seeds = [1, 2, 3, 4, 5];
        let alone = eps_sweep_seeds_in(&source, &[1.0, 0.5], &seeds, LaneChoice::scalar(), &|| {}).unwrap();
        for width in [2, 4, 16] {
            let lanes = LaneChoice::with_width(width).unwrap();
            assert_eq!(eps_sweep_seeds_in(&source, &[1.0, 0.5], &seeds, lanes, &|| {}).unwrap(), alone, "{lanes:?}");
        }
    }
}
