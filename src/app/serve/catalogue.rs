//! `GET /api/scenarios`: every scenario of the registry (a user's own registered systems too), its
//! defaults, the controllers it may run, and the common parameters with the ranges that the
//! scenario checks enforce, so that a form can offer them without knowing the examples.

use serde_json::{Value, json};

use crate::error::InputError;
use crate::math::controller::Law;
use crate::simulation::scenario::{self, Registry};

/// The catalogue as JSON: `{"scenarios": [...]}` in the registry's order.
pub fn catalogue(registry: &Registry) -> Result<Value, InputError> {
    let mut items = Vec::new();
    for name in registry.scenario_names() {
        let source = registry.load(Some(name), None, &[])?;
        // The family's δ range needs the built example; a scenario that does not build with its
        // own defaults is still listed, without that range.
        let delta = scenario::prepare(source.clone()).ok().map(|p| p.shape.delta_range);
        let c = &source.config;
        items.push(json!({
            "name": name,
            "description": c.description,
            "example": c.example,
            "controllers": c.controllers,
            "laws": Law::ALL.iter().map(|l| l.name()).collect::<Vec<_>>(),
            "defaults": serde_json::to_value(c).expect("a scenario is plain data"),
            "parameters": parameters(c, delta),
        }));
    }
    Ok(json!({ "scenarios": items }))
}

/// The parameters a form offers, with the bounds of the checks in `scenario::validate`.
fn parameters(c: &scenario::ScenarioConfig, delta: Option<(f64, f64)>) -> Vec<Value> {
    let (kind, logic, measurement) = c.noise.as_ref().map_or((Default::default(), 0.0, 0.0), |n| (n.kind, n.logic, n.measurement));
    let mut delta_param = json!({"key": "delta", "type": "number", "default": c.delta, "description": "δ of the q-logic (19): jump when μ >= δ, inside the family's open interval"});
    if let Some((lo, hi)) = delta {
        delta_param["exclusive_minimum"] = json!(lo);
        delta_param["exclusive_maximum"] = json!(hi);
    }
    vec![
        json!({"key": "seed", "type": "integer", "default": c.seed, "minimum": 0, "maximum": i64::MAX, "description": "seed of the θ schedule generator"}),
        json!({"key": "t_end", "type": "number", "default": c.t_end, "exclusive_minimum": 0.0, "description": "horizon (s); the solver's step limit bounds it too"}),
        json!({"key": "epsilon", "type": "number", "default": c.epsilon, "exclusive_minimum": 0.0, "description": "ε of (11): the oscillators' periods are T_i ε²"}),
        delta_param,
        json!({"key": "gamma", "type": "number", "default": c.gamma, "exclusive_minimum": 0.0, "description": "γ of (11), the gain of the averaged flow"}),
        json!({"key": "kappa", "type": "number", "default": c.kappa, "exclusive_minimum": 0.0, "description": "κ of (11), the dither's phase gain"}),
        json!({"key": "perturbation.amplitude", "type": "number", "default": c.perturbation.amplitude, "minimum": 0.0, "description": "a: the pull towards p#'s largest gain (0: off)"}),
        json!({"key": "perturbation.radius", "type": "number", "default": c.perturbation.radius, "exclusive_minimum": 0.0, "description": "r: the distance to p# beyond which the pull vanishes"}),
        json!({"key": "noise.kind", "type": "string", "default": kind, "enum": ["uniform", "adversarial"], "description": "measurement noise: uniform draws or the adversarial pattern"}),
        json!({"key": "noise.logic", "type": "number", "default": logic, "minimum": 0.0, "description": "noise budget of the logic's point p̃_L (the example's distance)"}),
        json!({"key": "noise.measurement", "type": "number", "default": measurement, "minimum": 0.0, "description": "noise budget of the measured point p̃_M"}),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_scenario_is_listed_with_its_defaults_and_the_delta_range_of_its_family() {
        let c = catalogue(&Registry::builtin()).unwrap();
        let items = c["scenarios"].as_array().unwrap();
        assert_eq!(items.len(), Registry::builtin().scenario_names().len());
        let circle = items.iter().find(|s| s["name"] == "circle").unwrap();
        assert_eq!(circle["defaults"]["epsilon"], circle["parameters"].as_array().unwrap().iter().find(|p| p["key"] == "epsilon").unwrap()["default"]);
        let delta = circle["parameters"].as_array().unwrap().iter().find(|p| p["key"] == "delta").unwrap();
        // The range is the family's own (`PotentialFamily::delta_range`), whatever it is.
        let (lo, hi) = scenario::prepare(Registry::builtin().load(Some("circle"), None, &[]).unwrap()).unwrap().shape.delta_range;
        assert_eq!((delta["exclusive_minimum"].as_f64(), delta["exclusive_maximum"].as_f64()), (Some(lo), Some(hi)));
        let d = delta["default"].as_f64().unwrap();
        assert!(lo < d && d < hi, "the default δ {d} lies in the range it is offered with");
    }
}
