//! A user's crate that makes its own system reachable from Python: the two-link arm of
//! `examples/two_link_arm/arm.rs`, registered beside the paper's examples, in an extension module
//! filled with synseek's calls. In Python:
//!
//! ```python
//! import synseek, synseek_arm
//! synseek.use_extension(synseek_arm)
//! synseek.run("arm")
//! ```

#[path = "../../../../examples/two_link_arm/arm.rs"]
#[allow(dead_code)]
mod arm;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

#[pymodule]
fn synseek_arm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let registry = arm::registry().map_err(|e| PyValueError::new_err(e.to_string()))?;
    _synseek::init_module(m, registry)
}
