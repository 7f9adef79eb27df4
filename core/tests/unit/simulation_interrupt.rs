//! The tests of `simulation::interrupt` (src/simulation/interrupt.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::internals::TEMPORARY;
use synseek_core::simulation::interrupt::*;

#[test]
fn a_temporary_file_is_removed_when_dropped_and_forgotten() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(".x.tmp");
    {
        let tmp = TemporaryFile::new(path.clone());
        std::fs::write(tmp.path(), b"partial").unwrap();
        assert!(TEMPORARY.lock().unwrap().contains(&path));
    }
    assert!(!path.exists());
    assert!(!TEMPORARY.lock().unwrap().contains(&path));
}
