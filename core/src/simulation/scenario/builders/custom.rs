//! `example = "custom"`: a system typed in the scenario file (`example::custom`). Its `[system]`
//! names a manifold of the catalogue, the start, the target and the bad point as values, the
//! plant's b_i and the potentials as expressions; everything is checked here, before any run:
//! the points on M, every expression (names, syntax, finite at the start and the target), each
//! b_i tangent to M, the target a critical point of W, and the family δ-gap synergistic for the
//! scenario's δ by the check `synergy::verify` makes of a Rust family (Definition 6, item 4).

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use nalgebra::{SVector, Vector3};
use serde::Deserialize;

use crate::error::{InputError, refuse};
use crate::example::custom::{Custom, FamilyForm, Fields, MAX_AMBIENT, Spec};
use crate::math::expression::{Names, Set};
use crate::math::manifold::Manifold;
use crate::math::manifold::catalogue::{Catalogued, Factor};
use crate::math::plant::Plant;
use crate::math::synergy::{PotentialFamily, grad_w, verify};
use crate::math::uncertainty::Rng;
use crate::simulation::scenario::{Built, Checker, Registration, ScenarioConfig, system_params};

/// The `[system]` of a typed system.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    /// A manifold of the catalogue: "R3", "S2", "SO3", "T2", "S2 x R1", ...
    manifold: String,
    /// p(0), in the state's coordinates p1..pN (SO(3): vec(R), column by column).
    p0: Vec<f64>,
    /// p*.
    target: Vec<f64>,
    /// p#, where the pull points (default: the antipode of the target on a sphere).
    bad_point: Option<Vec<f64>>,
    /// "tangent", "body" (SO(3)), or a list of r vectors of N expressions.
    b: toml::Value,
    /// W(p).
    #[serde(rename = "W")]
    w: String,
    /// V_1, ..., V_m (or `family`).
    #[serde(rename = "V")]
    v: Option<Vec<String>>,
    /// The rotation family of the catalogue (instead of `V`).
    family: Option<RotationParams>,
    /// Named expressions the others may use.
    #[serde(default)]
    define: BTreeMap<String, String>,
    /// Named numbers the expressions may use.
    #[serde(default)]
    constants: BTreeMap<String, f64>,
    /// The coordinates drawn (1-based: two for the plane, three for space).
    display: Option<Vec<usize>>,
    /// Half the side of the box a Monte Carlo start is drawn in on an R^n factor (default 1).
    spread: Option<f64>,
}

/// `family = { kind = "rotation", gains = [...], axis = [...] }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RotationParams {
    kind: String,
    gains: Vec<f64>,
    axis: Option<Vec<f64>>,
}

/// The most characters of all of a system's expressions together.
const MAX_TEXT: usize = 16_384;
/// The most inputs b_i a typed system may list.
const MAX_FIELDS: usize = 64;
/// The most potentials V_q (logic modes) a typed family may list.
const MAX_MODES: usize = 8;

/// The registration of typed systems (no built-in scenario: the scenario is the user's file).
pub fn registration() -> Registration {
    Registration::new("custom", "A system typed in the scenario file (its manifold, b_i, W and V_q as expressions), checked δ-gap synergistic as Sec. 3 (Definition 6) asks.", build)
}

/// The manifold's name kept for the lifetime of the program (the registry's names are
/// `&'static str`): each distinct name once.
fn intern(name: String) -> &'static str {
    static NAMES: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(n) = names.iter().find(|n| **n == name) {
        return n;
    }
    let leaked: &'static str = Box::leak(name.into_boxed_str());
    names.push(leaked);
    leaked
}

/// Δ* of the system `key` (its text, target, bad point and spread), found by `find` the first
/// time; at most 256 systems are kept (then the table starts again), so a server fed many
/// systems holds a bounded table.
fn gap_of(key: &str, find: impl FnOnce() -> (f64, String)) -> (f64, String) {
    static GAPS: Mutex<BTreeMap<String, (f64, String)>> = Mutex::new(BTreeMap::new());
    if let Some(g) = GAPS.lock().unwrap_or_else(|e| e.into_inner()).get(key) {
        return g.clone();
    }
    let found = find();
    let mut gaps = GAPS.lock().unwrap_or_else(|e| e.into_inner());
    if gaps.len() >= 256 {
        gaps.clear();
    }
    gaps.insert(key.to_string(), found.clone());
    found
}

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let params: Params = system_params(c, ck)?;
    let manifold = Catalogued::parse(&params.manifold).map_err(|e| InputError::new(format!("{}: system.manifold", ck.origin), e))?;
    let n = manifold.ambient();
    if n > MAX_AMBIENT {
        return refuse(ck.origin, "system.manifold", format!("{} lives in R^{n}; a typed system may have at most {MAX_AMBIENT} ambient coordinates", manifold.name()));
    }
    macro_rules! dispatch {
        ($($k:literal)*) => {
            match n {
                $($k => build_in::<$k>(c, ck, params, manifold),)*
                _ => unreachable!("checked above"),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9)
}

/// A point of M given in R^N, within 1e-6 of M, then retracted onto it.
fn point<const N: usize>(ck: &Checker, field: &str, v: &[f64], m: &Catalogued) -> Result<SVector<f64, N>, InputError> {
    let p = SVector::<f64, N>::from_column_slice(&ck.vector(field, v, N)?);
    ck.on_manifold(field, Manifold::<N>::distance_to(m, &p), &m.name())?;
    Ok(Manifold::<N>::retract(m, &p))
}

fn build_in<const N: usize>(c: &ScenarioConfig, ck: &Checker, params: Params, manifold: Catalogued) -> Result<Built, InputError> {
    let p0 = point::<N>(ck, "system.p0", &params.p0, &manifold)?;
    let target = point::<N>(ck, "system.target", &params.target, &manifold)?;
    let spheres = manifold.factors().iter().all(|f| matches!(f, Factor::Sphere(_)));
    let bad = match &params.bad_point {
        Some(b) => point::<N>(ck, "system.bad_point", b, &manifold)?,
        None if spheres => -target,
        None => return refuse(ck.origin, "system.bad_point", format!("{} is not a sphere: give p#, the point the pull points to", manifold.name())),
    };
    let text: usize = params.w.len() + params.v.iter().flatten().map(String::len).sum::<usize>() + params.define.values().map(String::len).sum::<usize>() + params.b.to_string().len();
    if text > MAX_TEXT {
        return refuse(
            ck.origin,
            "system",
            format!("its expressions have {text} characters in all, more than {MAX_TEXT} (each is evaluated at every solver stage, and the synergy check's cost grows with them)"),
        );
    }
    if let Some(rows) = params.b.as_array()
        && rows.len() > MAX_FIELDS
    {
        return refuse(ck.origin, "system.b", format!("has {} inputs, more than {MAX_FIELDS}", rows.len()));
    }
    if params.v.as_ref().is_some_and(|v| v.len() > MAX_MODES) {
        return refuse(ck.origin, "system.V", format!("has {} potentials, more than {MAX_MODES} logic modes", params.v.as_ref().map_or(0, Vec::len)));
    }
    let definitions_key = format!("{}: system.define", ck.origin);
    // The points as vectors an expression may name (`sum((p - target)^2)`).
    let points: BTreeMap<String, Vec<f64>> = [("p0", &p0), ("target", &target), ("bad_point", &bad)].into_iter().map(|(k, v)| (k.to_string(), v.as_slice().to_vec())).collect();
    let names = Names { coordinates: N, constants: &params.constants, definitions: &params.define, points: &points, definitions_key: &definitions_key };
    for (k, x) in &params.constants {
        ck.finite(&format!("system.constants.{k}"), *x)?;
    }

    let fields = match &params.b {
        toml::Value::String(s) if s == "tangent" => Fields::Tangent,
        toml::Value::String(s) if s == "body" => {
            if manifold.factors() != [Factor::Rotations] {
                return refuse(ck.origin, "system.b", format!("\"body\" is SO(3)'s b_i(R) = vec(R ê_i); the manifold is {}", manifold.name()));
            }
            Fields::Body
        }
        toml::Value::Array(rows) => {
            let mut items = Vec::new();
            for (i, row) in rows.iter().enumerate() {
                let key = format!("system.b[{i}]");
                let Some(row) = row.as_array().filter(|r| r.len() == N) else {
                    return refuse(ck.origin, &key, format!("must be b_{}(p), a list of {N} expressions (one per coordinate of R^{N}), got {row}", i + 1));
                };
                for (j, e) in row.iter().enumerate() {
                    let Some(text) = e.as_str() else {
                        return refuse(ck.origin, &format!("{key}[{j}]"), format!("must be an expression in quotes, got {e}"));
                    };
                    items.push((format!("{}: {key}[{j}]", ck.origin), text.to_string()));
                }
            }
            if rows.is_empty() {
                return refuse(ck.origin, "system.b", "has no inputs; give at least one b_i");
            }
            Fields::Expressions { set: Set::compile(names, &items)?, inputs: rows.len() }
        }
        other => return refuse(ck.origin, "system.b", format!("must be \"tangent\", \"body\" (SO(3)) or a list of b_i, each a list of {N} expressions; got {other}")),
    };
    let w = Set::compile(names, &[(format!("{}: system.W", ck.origin), params.w.clone())])?;
    let family = match (&params.v, &params.family) {
        (Some(_), Some(_)) => return refuse(ck.origin, "system.family", "give the family either as expressions (V) or from the catalogue (family), not both"),
        (Some(v), None) => {
            if v.len() < 2 {
                return refuse(ck.origin, "system.V", format!("a synergistic family has at least two potentials V_1, V_2, got {}; without synergy leave V out (W alone)", v.len()));
            }
            let items: Vec<(String, String)> = v.iter().enumerate().map(|(q, t)| (format!("{}: system.V[{q}]", ck.origin), t.clone())).collect();
            FamilyForm::Expressions(Set::compile(names, &items)?)
        }
        (None, Some(r)) => rotation_family(ck, r, &manifold)?,
        (None, None) => FamilyForm::Single,
    };
    let display = match &params.display {
        Some(d) => {
            if !(2..=3).contains(&d.len()) || d.iter().any(|&k| k == 0 || k > N) {
                return refuse(ck.origin, "system.display", format!("must be two or three coordinates among 1..={N} (the plane or space), got {d:?}"));
            }
            d.iter().map(|k| k - 1).collect()
        }
        None => match manifold.factors() {
            [Factor::Rotations] => vec![6, 7, 8],
            _ if N <= 2 => vec![0, 1.min(N - 1)],
            _ => vec![0, 1, 2],
        },
    };
    let spread = ck.positive("system.spread", params.spread.unwrap_or(1.0))?;
    let spec = Spec { manifold: manifold.clone(), manifold_name: intern(params.manifold.trim().to_string()), fields, w, family, delta_range: (0.0, f64::INFINITY), display, spread };
    let mut system = Custom::<N> { spec: Arc::new(spec), p0, target, bad };

    // Every expression finite where the runs start and end.
    for (p, at) in [(&p0, "p0"), (&target, "the target")] {
        if let Fields::Expressions { set, .. } = &system.spec.fields {
            set.check_finite_at(p.as_slice(), at)?;
        }
        system.spec.w.check_finite_at(p.as_slice(), at)?;
        if let FamilyForm::Expressions(v) = &system.spec.family {
            v.check_finite_at(p.as_slice(), at)?;
        }
    }
    // Each b_i tangent to M at the start and the target.
    for p in [&p0, &target] {
        for i in 0..system.inputs() {
            let b = system.b(p, i);
            let normal = (b - Manifold::<N>::project_tangent(&manifold, p, &b)).norm();
            if normal > 1e-9 * b.norm().max(1.0) {
                return refuse(
                    ck.origin,
                    &format!("system.b[{i}]"),
                    format!("b_{}(p) at {:?} is not tangent to {}: its part normal to M is {normal:.3e} (b_i(p) must lie in T_pM)", i + 1, p.as_slice(), manifold.name()),
                );
            }
        }
    }
    // The target a critical point of W on M (Definition 6, item 1: W positive definite about p*).
    let slope = Manifold::<N>::project_tangent(&manifold, &target, &grad_w(&system, &target)).norm();
    if slope > 1e-6 {
        return refuse(ck.origin, "system.W", format!("has slope {slope:.3e} along M at the target {:?}: the target must be W's minimum (Definition 6)", target.as_slice()));
    }
    // W least at the target among points drawn on M (a maximum is a critical point too).
    let mut rng = Rng::new(0x5EED);
    let mut starts: Vec<SVector<f64, N>> = (0..256).map(|_| SVector::from_column_slice(&manifold.draw(&mut rng, target.as_slice(), system.spec.spread))).collect();
    starts.push(bad);
    let w_star = system.w(&target);
    if let Some(p) = starts.iter().find(|p| system.w(*p) < w_star - 1e-9) {
        return refuse(ck.origin, "system.W", format!("is {:.6} at {:?}, smaller than at the target ({w_star:.6}): the target must be W's minimum (Definition 6)", system.w(p), p.as_slice()));
    }
    // δ below the synergy gap found (Definition 6, item 4), from those starts and p#: found once
    // per system (a Monte Carlo prepares its scenario again for each start, with only p0 new).
    if system.modes() >= 2 {
        let key = format!("{:?}", (&params.manifold, &params.b, &params.w, &params.v, &params.family, &params.define, &params.constants, target.as_slice(), bad.as_slice(), system.spec.spread));
        let (delta_star, worst) = gap_of(&key, || {
            let gap = verify::synergy_gap_on(&system, &manifold, &target, &starts);
            let worst = gap.points.iter().min_by(|a, b| a.mu.total_cmp(&b.mu)).map_or(String::new(), |p| format!(", at the critical point {:?} of V_{}", p.p.as_slice(), p.q));
            (gap.delta_star, worst)
        });
        if !(c.delta > 0.0 && c.delta < delta_star) {
            return refuse(
                ck.origin,
                "delta",
                format!("the family is δ-gap synergistic for δ in (0, Δ*) with Δ* = {delta_star:.4} found from {} starts{worst}; δ = {} is not below it", starts.len(), c.delta),
            );
        }
        Arc::get_mut(&mut system.spec).expect("not shared yet").delta_range = (0.0, delta_star);
    }
    Built::new::<N, _>(system, intern(manifold.name()))
}

/// The rotation family of the catalogue on S1, S2 or SO(3).
fn rotation_family(ck: &Checker, r: &RotationParams, m: &Catalogued) -> Result<FamilyForm, InputError> {
    if r.kind != "rotation" {
        return refuse(ck.origin, "system.family.kind", format!("the catalogue has \"rotation\" (V_q = W ∘ exp(c_q W K)), got \"{}\"", r.kind));
    }
    if r.gains.len() < 2 {
        return refuse(ck.origin, "system.family.gains", format!("a synergistic family has at least two modes (one gain c_q each), got {}", r.gains.len()));
    }
    for (q, g) in r.gains.iter().enumerate() {
        ck.finite(&format!("system.family.gains[{q}]"), *g)?;
    }
    let axis = match (m.factors(), &r.axis) {
        ([Factor::Sphere(1)], None) => Vector3::zeros(),
        ([Factor::Sphere(1)], Some(_)) => return refuse(ck.origin, "system.family.axis", "S1 turns by its own S (eq. (22)); leave the axis out"),
        ([Factor::Sphere(2)] | [Factor::Rotations], Some(a)) => {
            let a = Vector3::from_column_slice(&ck.vector("system.family.axis", a, 3)?);
            if a.norm() == 0.0 {
                return refuse(ck.origin, "system.family.axis", "is zero; give the rotation axis, a nonzero vector of R^3");
            }
            a / a.norm()
        }
        ([Factor::Sphere(2)] | [Factor::Rotations], None) => return refuse(ck.origin, "system.family.axis", "the rotation family on S2 and SO(3) turns about an axis; give it (a vector of R^3)"),
        _ => return refuse(ck.origin, "system.family", format!("the rotation family is defined on S1, S2 and SO(3); on {} write the family as expressions (V)", m.name())),
    };
    Ok(FamilyForm::Rotation { gains: r.gains.clone(), axis })
}
