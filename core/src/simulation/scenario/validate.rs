//! The checks every scenario passes before anything runs. Each refusal names the file, the field
//! and the allowed range.

use super::ScenarioConfig;
use crate::error::{InputError, refuse};
use crate::math::uncertainty::{AutomatonParams, Schedule, check_bounds, generate};
use crate::simulation::checks;
pub use crate::simulation::checks::{Checker, num};

/// What an example needs the common checks to know.
#[derive(Debug, Clone, PartialEq)]
pub struct Dimensions {
    /// Number of unknown directions r.
    pub directions: usize,
    /// Which directions the automaton may switch.
    pub switching: Vec<bool>,
    /// Number of oscillators (length of `periods`).
    pub oscillators: usize,
    /// The family's admissible open interval for δ.
    pub delta_range: (f64, f64),
    /// |Q|.
    pub modes: usize,
    /// The manifold's name, for messages.
    pub manifold: &'static str,
    /// Whether the example displaces its points for measurement noise (`Example::displacement`):
    /// without, `[noise]` is refused.
    pub displaces: bool,
}

/// Checks the fields every example shares and returns the θ schedule (generated or given).
pub fn validate_common(c: &ScenarioConfig, origin: &str, shape: &Dimensions) -> Result<Schedule, InputError> {
    if c.noise.is_some() && !shape.displaces {
        return refuse(
            origin,
            "noise",
            format!("example `{}` on {} gives no displacement for measurement noise (Example::displacement), so it takes no [noise] and no `sweep noise`", c.example, shape.manifold),
        );
    }
    let ck = Checker { origin };
    ck.positive("gamma", c.gamma)?;
    ck.positive("kappa", c.kappa)?;
    ck.positive("epsilon", c.epsilon)?;
    let (lo, hi) = shape.delta_range;
    ck.open("delta", c.delta, lo, hi)?;
    ck.positive("chi_1", c.chi_1)?;
    ck.open("chi_2", c.chi_2, 0.0, 1.0)?;
    ck.positive("t_0", c.t_0)?;
    ck.positive("t_end", c.t_end)?;
    ck.positive("tolerance", c.tolerance)?;
    if c.controllers.is_empty() {
        return refuse(origin, "controllers", "name at least one controller");
    }
    for (i, law) in c.controllers.iter().enumerate() {
        if c.controllers[..i].contains(law) {
            return refuse(origin, "controllers", format!("each controller runs once; {law} appears twice"));
        }
    }
    if c.periods.len() != shape.oscillators {
        return refuse(origin, "periods", format!("this example has {} oscillator(s); got {} period(s)", shape.oscillators, c.periods.len()));
    }
    for (i, t) in c.periods.iter().enumerate() {
        ck.positive(&format!("periods[{i}]"), *t)?;
        if c.periods[..i].contains(t) {
            return refuse(origin, "periods", format!("the periods T_i must be distinct; {t} appears twice"));
        }
    }
    if let Some(eta0) = &c.eta0 {
        if eta0.len() != shape.oscillators {
            return refuse(origin, "eta0", format!("must have {} entries, one per oscillator", shape.oscillators));
        }
        for (i, e) in eta0.iter().enumerate() {
            ck.finite(&format!("eta0[{i}]"), e[0])?;
            ck.finite(&format!("eta0[{i}]"), e[1])?;
            ck.on_manifold(&format!("eta0[{i}]"), ((e[0] * e[0] + e[1] * e[1]).sqrt() - 1.0).abs(), "the unit circle")?;
        }
    }
    if c.q0 < 1 || c.q0 > shape.modes {
        return refuse(origin, "q0", format!("must be a logic mode in 1..={}, got {}", shape.modes, c.q0));
    }
    ck.non_negative("perturbation.amplitude", c.perturbation.amplitude)?;
    ck.positive("perturbation.radius", c.perturbation.radius)?;
    let s = &c.solver;
    if !(s.steps_per_period.is_finite() && s.steps_per_period >= 16.0) {
        return refuse(origin, "solver.steps_per_period", format!("must be >= 16 (RK4 needs it to resolve the dither), got {}", num(s.steps_per_period)));
    }
    ck.positive("solver.smooth_step", s.smooth_step)?;
    ck.positive("solver.samples_per_second", s.samples_per_second)?;
    if !(1.0 / s.samples_per_second).is_finite() {
        return refuse(origin, "solver.samples_per_second", format!("is too small: its sample period 1 / {} s is not a finite number", num(s.samples_per_second)));
    }
    checks::samples(origin, "solver.samples_per_second", c.t_end, s.samples_per_second)?;
    ck.positive("solver.zeno_window", s.zeno_window)?;
    checks::zeno_jumps(origin, "solver.zeno_jumps", s.zeno_jumps)?;
    if s.priority != "jump" && s.priority != "flow" {
        return refuse(origin, "solver.priority", format!("must be \"jump\" or \"flow\", got {:?}", s.priority));
    }
    let r = shape.directions;
    let theta0 = ck.theta0(c.theta0.as_deref(), r)?;
    let schedule = match &c.schedule {
        Some(rows) => user_schedule(&ck, rows, r, &shape.switching, &theta0, c.t_end)?,
        None => {
            ck.switches(c.chi_1, c.t_end)?;
            let params = AutomatonParams { chi_1: c.chi_1, chi_2: c.chi_2, t_0: c.t_0, theta0, switching: shape.switching.clone() };
            generate(&params, c.t_end, c.seed)
        }
    };
    check_bounds(&schedule, c.chi_1, c.chi_2, c.t_0, c.t_end).map_err(|e| InputError::new(format!("{origin}: schedule"), e.to_string()))?;
    Ok(schedule)
}

/// A schedule given as rows [t, θ_1, ..., θ_r].
fn user_schedule(ck: &Checker, rows: &[Vec<f64>], r: usize, switching: &[bool], theta0: &[i8], t_end: f64) -> Result<Schedule, InputError> {
    let field = "schedule";
    if rows.is_empty() {
        return refuse(ck.origin, field, "needs at least the row at t = 0");
    }
    let mut s = Schedule { times: Vec::new(), values: Vec::new() };
    for (k, row) in rows.iter().enumerate() {
        let name = format!("schedule[{k}]");
        if row.len() != r + 1 {
            return refuse(ck.origin, &name, format!("a row is [t, theta_1, ..., theta_{r}] ({} numbers), got {}", r + 1, row.len()));
        }
        let t = ck.finite(&name, row[0])?;
        let theta: Vec<i8> = row[1..]
            .iter()
            .map(|&x| if x == -1.0 || x == 0.0 || x == 1.0 { Ok(x as i8) } else { refuse(ck.origin, &name, format!("theta values must be -1, 0 or 1, got {}", num(x))) })
            .collect::<Result<_, _>>()?;
        for i in 0..r {
            if !switching[i] && theta[i] != theta0[i] {
                return refuse(ck.origin, &name, format!("theta_{} is held at {} in this example", i + 1, theta0[i]));
            }
        }
        if k == 0 {
            if t != 0.0 {
                return refuse(ck.origin, &name, format!("the first row must be at t = 0, got {}", num(t)));
            }
        } else {
            let prev = s.times.last().copied().unwrap_or(0.0);
            if t <= prev {
                return refuse(ck.origin, &name, format!("times must increase strictly; {} follows {}", num(t), num(prev)));
            }
            if s.values.last() == Some(&theta) {
                return refuse(ck.origin, &name, "a switch must change theta (theta+ in E minus {theta})");
            }
            if t >= t_end {
                return refuse(ck.origin, &name, format!("is at t = {}, not before t_end = {}: a schedule's switches lie within the horizon (remove the row or raise t_end)", num(t), num(t_end)));
            }
            s.times.push(t);
        }
        s.values.push(theta);
    }
    Ok(s)
}
