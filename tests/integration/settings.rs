//! Settings built in code get the checks scenario files get (`simulation::validate`): every
//! built-in scenario's prepared settings pass them, and a value a file would refuse is refused
//! in code with the same words.

use synseek::math::controller::Law;

use crate::prepared;

#[test]
fn every_built_in_scenarios_settings_pass_the_checks_for_settings_built_in_code() {
    for name in synseek::simulation::scenario::builtin_names() {
        let p = prepared(name, &[]);
        for law in Law::ALL {
            p.example.validate(law, &p.settings).unwrap_or_else(|e| panic!("{name} {law}: {e}"));
        }
    }
}

#[test]
fn a_delta_outside_the_familys_range_is_refused_in_code_as_in_a_file() {
    let p = prepared("circle", &[]);
    let mut settings = p.settings.clone();
    settings.delta = 5.0;
    let in_code = p.example.validate(Law::Hybrid, &settings).unwrap_err();
    assert_eq!(in_code.context, "run settings: delta");
    let in_file = synseek::simulation::scenario::prepare(synseek::simulation::scenario::load(Some("circle"), None, &["delta=5".into()]).unwrap()).unwrap_err();
    assert!(in_file.context.ends_with(": delta"), "{in_file}");
    assert_eq!(in_code.message, in_file.message, "the same words");
    assert!(in_code.message.contains("(0, 1)"), "{in_code}");
}

#[test]
fn a_step_too_coarse_for_the_dither_and_a_wrong_schedule_are_refused_in_code() {
    let p = prepared("circle", &[]);
    let mut coarse = p.settings.clone();
    coarse.solver.step = p.settings.es.fastest_period() / 4.0;
    let e = p.example.validate(Law::Hybrid, &coarse).unwrap_err();
    assert_eq!(e.context, "run settings: solver.step", "{e}");
    // The averaged law does not dither: its step is smooth_step, so the coarse one is not its.
    p.example.validate(Law::Averaged, &coarse).unwrap();
    let mut schedule = p.settings.clone();
    schedule.schedule.values[0] = vec![2];
    let e = p.example.validate(Law::Hybrid, &schedule).unwrap_err();
    assert_eq!(e.context, "run settings: schedule.values[0]", "{e}");
}
