//! The built-in examples, registered in one list: the name a scenario file's `example = "..."`
//! gives, the paper's claim the report checks, and the builder that turns a parsed scenario into a
//! runnable example. Adding an example is its own files (`example/<name>.rs` for the mathematics,
//! `scenario/builders/<name>.rs` for its checks and registration) and one line in [`EXAMPLES`].

use super::builders;
pub use super::registration::{Built, Registration};

/// Every built-in example, in the order `synseek list` shows them.
pub const EXAMPLES: &[Registration] = &[
    builders::circle::REGISTRATION,
    builders::sphere::REGISTRATION,
    builders::so3::REGISTRATION,
    builders::holonomic::REGISTRATION,
    builders::nonholonomic::REGISTRATION,
];

/// The registration of example `name`, or an error that lists the registered ones.
pub fn find(name: &str) -> Result<&'static Registration, String> {
    EXAMPLES.iter().find(|r| r.name == name).ok_or_else(|| {
        let names: Vec<&str> = EXAMPLES.iter().map(|r| r.name).collect();
        format!("unknown example `{name}`; the registered ones are: {}", names.join(", "))
    })
}
