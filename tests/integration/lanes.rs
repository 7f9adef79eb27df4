//! Ensembles in SIMD lanes against the scalar solver: the same runs, stepped together in lanes of
//! any width or alone, give the same traces bit for bit (samples, jumps, events, steps,
//! termination), and a whole Monte Carlo study the same rows for any lane width and thread count.

use synseek::app::sweep::monte_carlo::{self, Shard};
use synseek::simulation::lanes::LaneChoice;
use synseek::simulation::scenario::{self, Prepared};
use synseek::simulation::{RunSettings, Runnable};

/// `n` Monte Carlo variants of `name` (drawn starts, q(0) and θ seeds, as the study draws them).
fn variants(name: &str, n: usize, overrides: &[&str]) -> Vec<Prepared> {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    // A name ending in .toml is a file of assets/scenarios.
    let file = name.ends_with(".toml").then(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenarios").join(name));
    let source = match &file {
        Some(path) => scenario::load(None, Some(path), &overrides).unwrap(),
        None => scenario::load(Some(name), None, &overrides).unwrap(),
    };
    let base = scenario::prepare(source.clone()).unwrap();
    (0..n)
        .map(|i| {
            let seed = monte_carlo::run_seed(source.config.seed, i);
            let (init, q0) = monte_carlo::draw_initial(&base, &mut synseek::math::rng::Rng::new(seed));
            synseek::app::sweep::variant(&source, |c| {
                c.set_system_vector("p0", &init.p0);
                c.q0 = q0;
                c.seed = seed;
            })
            .unwrap()
        })
        .collect()
}

/// Where two traces differ, bit for bit (their debug forms: a NaN equals a NaN there, as a run
/// that ends non-finite must in both paths, and -0 differs from 0), with the text around it.
fn difference(a: &synseek::simulation::trace::Trace, b: &synseek::simulation::trace::Trace) -> Option<String> {
    let (a, b) = (format!("{a:?}"), format!("{b:?}"));
    let at = a.bytes().zip(b.bytes()).position(|(x, y)| x != y).or((a.len() != b.len()).then(|| a.len().min(b.len())))?;
    let from = at.saturating_sub(300);
    let around = |s: &str| s.get(from..(at + 100).min(s.len())).unwrap_or("(not on a character boundary)").to_string();
    Some(format!("at byte {at}:\n  lanes: ...{}\n  alone: ...{}", around(&a), around(&b)))
}

/// Every law of the scenario from every variant in `lanes`, against each run alone.
fn assert_lanes_match_alone(prepared: &[Prepared], lanes: LaneChoice) -> usize {
    let jobs: Vec<(&dyn Runnable, &RunSettings)> = prepared.iter().map(|p| (p.example.as_ref(), &p.settings)).collect();
    let mut compared = 0;
    for &law in &prepared[0].config.controllers {
        let together = prepared[0].example.run_many(law, &jobs, lanes);
        assert_eq!(together.len(), prepared.len());
        for (i, (p, t)) in prepared.iter().zip(&together).enumerate() {
            let alone = p.run(law);
            if let Some(at) = difference(&t.trace, &alone.trace) {
                panic!("run {i} of {}, {}: lanes {lanes:?} differ from the run alone: {at}", p.name(), law.name());
            }
            compared += 1;
        }
    }
    compared
}

/// The circle's 1000 Monte Carlo states, hybrid and non-hybrid, in the CPU's widest lanes:
/// each run's whole trace is the scalar solver's, bit for bit (with its q-jumps, θ switches and
/// step count), and so is the study's table.
#[test]
fn a_thousand_circle_runs_in_lanes_are_the_scalar_runs_bit_for_bit() {
    let prepared = variants("circle", 1000, &["controllers=[\"hybrid\", \"nonhybrid\"]"]);
    assert!(prepared[0].example.has_lanes(), "the circle has a lane model");
    let lanes = LaneChoice::auto();
    assert!(lanes.width > 1, "this CPU runs lanes ({lanes:?})");
    assert_eq!(assert_lanes_match_alone(&prepared, lanes), 2000);
}

/// 100 Monte Carlo states of every other paper example, all its laws (the averaged and
/// model-based ones run alone, in their place): each trace is the scalar solver's, the vehicles'
/// clearances, smallest clearances and collisions included (their lanes skip the exact clearance
/// where a bound shows it changes nothing, the scalar solver likewise).
#[test]
fn a_hundred_runs_of_every_other_example_with_lanes_are_the_scalar_runs() {
    for name in ["sphere", "so3", "holonomic", "nonholonomic"] {
        let prepared = variants(name, 100, &[]);
        assert!(prepared[0].example.has_lanes(), "{name} has a lane model");
        assert_eq!(assert_lanes_match_alone(&prepared, LaneChoice::auto()), 100 * prepared[0].config.controllers.len());
    }
}

/// The vehicles with the pull (the escape scenarios) and around the compound L of
/// `l-shape.toml`, in lanes of several widths: the scalar runs, with their collisions.
#[test]
fn the_vehicle_escapes_in_lanes_are_the_scalar_runs() {
    for name in ["holonomic-escape", "nonholonomic-escape", "l-shape.toml"] {
        let prepared = variants(name, 24, &[]);
        for width in [2, 8, 16] {
            assert!(assert_lanes_match_alone(&prepared, LaneChoice::with_width(width).unwrap()) > 0, "{name}");
        }
    }
}

/// Widths 2 to 16, on every instruction set each is compiled for and the CPU has, give the
/// scalar runs (the escape scenario adds fixed-mode, and the first variants start inside the
/// pull's ball).
#[test]
fn every_lane_width_and_instruction_set_gives_the_scalar_runs() {
    use synseek::math::lanes::isa::{self, Isa};
    let prepared = variants("circle-escape", 40, &[]);
    let have = Isa::detect();
    let mut tried = 0;
    for width in [2, 4, 8, 16] {
        for &set in isa::compiled_for(width).iter().filter(|i| i.register_doubles() <= have.register_doubles()) {
            assert_eq!(isa::effective(width, set), set, "{width} lanes on {set:?}");
            assert!(assert_lanes_match_alone(&prepared, LaneChoice { isa: set, width }) > 0);
            tried += 1;
        }
    }
    assert!(tried >= 4, "every width ran at least on the baseline");
}

/// Runs with measurement noise beside runs without it (the lanes take noise only if the
/// ensemble's first run has it) run alone, in their place among the others.
#[test]
fn runs_with_noise_beside_runs_without_run_alone_in_their_place() {
    let mut prepared = variants("circle", 6, &["controllers=[\"hybrid\"]"]);
    let noisy = variants("circle", 2, &["controllers=[\"hybrid\"]", "noise.kind=uniform", "noise.logic=0.05", "noise.measurement=0.01", "noise.hold=0.02"]);
    prepared.insert(2, noisy[0].clone());
    prepared.push(noisy[1].clone());
    assert_eq!(assert_lanes_match_alone(&prepared, LaneChoice::auto()), 8);
}

/// Runs with measurement noise in lanes, on S1, S2 and SO(3), uniform and adversarial, with the
/// logic and the measured point displaced apart (budgets 0.05 and 0.02) or alike, held for one
/// step or for several: each trace is the run's alone, its q-jumps under noise included, and the
/// lanes took every run (their results alone cannot tell).
#[test]
fn runs_with_noise_in_lanes_are_the_scalar_runs() {
    for name in ["circle", "sphere", "so3"] {
        // Holds of 1, 7 and 20 solver steps (a hold is a whole number of them).
        let step = variants(name, 1, &[])[0].settings.solver.step;
        for kind in ["uniform", "adversarial"] {
            for (logic, measurement, steps) in [(0.05, 0.02, 7.0), (0.1, 0.1, 1.0), (0.0, 0.05, 20.0)] {
                let hold = steps * step;
                let overrides = [
                    "controllers=[\"hybrid\", \"nonhybrid\"]".to_string(),
                    "t_end=8".to_string(),
                    format!("noise.kind={kind}"),
                    format!("noise.logic={logic}"),
                    format!("noise.measurement={measurement}"),
                    format!("noise.hold={hold}"),
                ];
                let overrides: Vec<&str> = overrides.iter().map(String::as_str).collect();
                let prepared = variants(name, 10, &overrides);
                // Widths 8 and 2, alternately (the lanes refill as runs end).
                for width in [if steps == 1.0 { 2 } else { 8 }] {
                    let before = synseek::simulation::lanes::entered_here();
                    let compared = assert_lanes_match_alone(&prepared, LaneChoice::with_width(width).unwrap());
                    assert_eq!(compared, 20);
                    assert_eq!(synseek::simulation::lanes::entered_here() - before, 20, "{name} {kind} {logic}/{measurement}: every run went into the lanes");
                }
            }
        }
    }
}

/// The noise sweep (a cell's runs in one ensemble) is the same in lanes and alone.
#[test]
fn the_noise_sweep_in_lanes_is_its_runs_alone() {
    use synseek::app::sweep::noise::{NoiseRequest, noise_sweep_in};
    use synseek::math::uncertainty::noise::NoiseKind;
    for (name, kind) in [("circle", NoiseKind::Adversarial), ("sphere", NoiseKind::Uniform), ("so3", NoiseKind::Uniform)] {
        let source = scenario::load(Some(name), None, &["t_end=6".to_string()]).unwrap();
        let request = NoiseRequest { levels: vec![0.0, 0.1], deltas: vec![0.25, 0.01], runs: 6, kind, hold: None };
        let alone = noise_sweep_in(&source, &request, LaneChoice::scalar(), &|| {}).unwrap();
        // On one thread, so that it counts the runs its ensembles took (cells of 6 runs: 4 + 2).
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let (together, entered) = pool.install(|| {
            let before = synseek::simulation::lanes::entered_here();
            let sweep = noise_sweep_in(&source, &request, LaneChoice::with_width(4).unwrap(), &|| {}).unwrap();
            (sweep, synseek::simulation::lanes::entered_here() - before)
        });
        assert_eq!(together.0, alone.0, "{name}");
        assert_eq!(format!("{:?}", together.1), format!("{:?}", alone.1), "{name}: the recorded traces");
        assert_eq!(entered, 24, "{name}: every run went into the lanes");
        assert!(alone.0.cells.iter().any(|c| c.jumps_median > 0.0), "{name}: the logic jumps somewhere: {:?}", alone.0.cells);
    }
}

/// The study's rows are the same for one lane (each run alone) and the widest, on one thread
/// and on two.
#[test]
fn a_study_is_the_same_for_any_lanes_and_threads() {
    let source = scenario::load(Some("circle"), None, &[]).unwrap();
    let source = monte_carlo::with_ablation(&source);
    let study = |lanes: LaneChoice, threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut mc = pool.install(|| monte_carlo::monte_carlo_in(&source, 96, Shard::WHOLE, lanes, &|| ())).unwrap();
        mc.runs.iter_mut().for_each(|r| r.start = [0.0; 3]);
        mc
    };
    let alone = study(LaneChoice::scalar(), 1);
    assert!(alone.controllers.iter().any(|c| c.controller == "fixed-mode") && alone.controllers.len() >= 3);
    assert_eq!(alone.runs.len(), 96 * alone.controllers.len());
    for (lanes, threads) in [(LaneChoice::auto(), 1), (LaneChoice::auto(), 2), (LaneChoice::with_width(4).unwrap(), 2)] {
        assert_eq!(study(lanes, threads), alone, "lanes {lanes:?}, {threads} threads");
    }
}

/// The eps-sweep over seeds of the sphere and the rigid body (a factor's ES runs of the seeds in
/// one ensemble, their ε and step length other than the Monte Carlo's) gives in lanes the sweep
/// of each run alone: every seed's error at every factor, bit for bit.
#[test]
fn the_eps_sweep_over_seeds_in_lanes_is_its_runs_alone() {
    use synseek::app::sweep::eps_seeds::eps_sweep_seeds_in;
    for name in ["sphere", "so3"] {
        let source = scenario::load(Some(name), None, &["t_end=6".to_string()]).unwrap();
        let seeds = [1, 2, 3, 4, 5, 6];
        let alone = eps_sweep_seeds_in(&source, &[1.0, 0.5, 0.25], &seeds, LaneChoice::scalar(), &|| {}).unwrap();
        let together = eps_sweep_seeds_in(&source, &[1.0, 0.5, 0.25], &seeds, LaneChoice::auto(), &|| {}).unwrap();
        assert_eq!(together, alone, "{name}");
        assert!(alone.rows.iter().all(|r| r.errors.iter().all(|e| e.is_finite() && *e > 0.0)), "{name}: every run tracked: {alone:?}");
    }
}

/// `--lanes` names its allowed values.
#[test]
fn a_lane_width_out_of_range_is_refused_with_the_allowed_ones() {
    let err = LaneChoice::with_width(3).unwrap_err().to_string();
    assert!(err.contains("--lanes") && err.contains("[1, 2, 4, 8, 16]"), "{err}");
}
