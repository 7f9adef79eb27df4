//! Hybrid arcs as CSV: a header row of column names (units and meanings are in the sidecar), then
//! one row per sample; `t` in seconds with nine decimals (the recording's nanoseconds, exactly),
//! other values in Rust's shortest round-trip form (`NaN` for non-finite values).

use std::fmt::Write as _;

use super::arc::ArcTable;

/// `t` in seconds from nanoseconds, exactly (no floating-point rounding).
pub fn seconds(ns: i64) -> String {
    let sign = if ns < 0 { "-" } else { "" };
    let a = ns.unsigned_abs();
    format!("{sign}{}.{:09}", a / 1_000_000_000, a % 1_000_000_000)
}

pub fn encode(arc: &ArcTable) -> String {
    let mut out = String::from("t,j");
    for c in &arc.columns {
        out.push(',');
        out.push_str(&c.name);
    }
    out.push('\n');
    for k in 0..arc.rows() {
        out.push_str(&seconds(arc.t_ns[k]));
        let _ = write!(out, ",{}", arc.j[k]);
        for c in &arc.columns {
            let _ = write!(out, ",{}", c.values[k]);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::seconds;

    #[test]
    fn seconds_are_exact_decimals_of_nanoseconds() {
        assert_eq!(seconds(0), "0.000000000");
        assert_eq!(seconds(1_500_000_001), "1.500000001");
        assert_eq!(seconds(-20), "-0.000000020");
    }
}
