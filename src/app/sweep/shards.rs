//! Shards of a Monte Carlo study on a cluster: which shard a Slurm job-array task runs (from the
//! environment Slurm sets, so that the user does no index arithmetic), and whether the parts
//! given to `sweep merge` make up the whole study (naming missing and duplicated shards).

use std::collections::{BTreeMap, BTreeSet};

use super::monte_carlo::{MonteCarlo, Shard};
use crate::error::InputError;

/// The shard of this Slurm job-array task, or None outside a job array. The task with
/// `SLURM_ARRAY_TASK_ID = MIN + k·STEP` runs shard `k + 1` of `SLURM_ARRAY_TASK_COUNT`, so arrays
/// numbered from 0 or from 1 (or with a step) split the study the same way.
pub fn shard_from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, InputError> {
    let Some(id) = var("SLURM_ARRAY_TASK_ID") else { return Ok(None) };
    let number = |name: &str, text: Option<String>| -> Result<usize, InputError> {
        let text = text.ok_or_else(|| InputError::new(name, "is not set, although SLURM_ARRAY_TASK_ID is; give --shard K/N"))?;
        text.trim().parse().map_err(|_| InputError::new(name, format!("`{text}` is not a non-negative integer; give --shard K/N")))
    };
    let id = number("SLURM_ARRAY_TASK_ID", Some(id))?;
    let count = number("SLURM_ARRAY_TASK_COUNT", var("SLURM_ARRAY_TASK_COUNT"))?;
    let min = number("SLURM_ARRAY_TASK_MIN", var("SLURM_ARRAY_TASK_MIN"))?;
    let step = match var("SLURM_ARRAY_TASK_STEP") {
        Some(s) => match number("SLURM_ARRAY_TASK_STEP", Some(s))? {
            0 => return Err(InputError::new("SLURM_ARRAY_TASK_STEP", "is 0, which no job array has (its step is at least 1); give --shard K/N")),
            step => step,
        },
        None => 1,
    };
    let offset = id.checked_sub(min).ok_or_else(|| InputError::new("SLURM_ARRAY_TASK_ID", format!("{id} is below SLURM_ARRAY_TASK_MIN {min}")))?;
    let index = offset / step + 1;
    if offset % step != 0 || count == 0 || index > count {
        return Err(InputError::new("SLURM_ARRAY_TASK_ID", format!("{id} is not one of the {count} tasks {min}, {}, ... of a regular job array (e.g. --array=1-16); give --shard K/N", min + step)));
    }
    Ok(Some(Shard { index, count }))
}

/// Checks that `parts` (named by their files) are the shards of one whole study: the same split,
/// each shard once, none missing, and every initial state run by every controller.
pub fn check_complete(parts: &[(String, MonteCarlo)]) -> Result<(), InputError> {
    let Some((first_file, first)) = parts.first() else { return Ok(()) };
    let field = "sweep merge";
    for (file, p) in &parts[1..] {
        if let Some(key) = first_difference(&first.study, &p.study) {
            let show = |m: &BTreeMap<String, serde_json::Value>| m.get(&key).map_or("(absent: written by a synseek without fingerprints)".to_string(), |v| v.to_string());
            return Err(InputError::new(field, format!("{file} and {first_file} are parts of different studies: {key} is {} in one and {} in the other", show(&p.study), show(&first.study))));
        }
    }
    let whole: Vec<&str> = parts.iter().filter(|(_, p)| p.shard.is_none()).map(|(f, _)| f.as_str()).collect();
    if let (Some(w), true) = (whole.first(), parts.len() > 1) {
        let other = parts.iter().map(|(f, _)| f.as_str()).find(|f| f != w).unwrap_or_default();
        return Err(InputError::new(field, format!("overlapping: {w} is a whole study (or a merged one), and {other} is a part of it too; merge only the shards")));
    }
    let mut by_shard: BTreeMap<usize, Vec<&str>> = BTreeMap::new();
    let mut count = None;
    for (file, p) in parts {
        let Some(s) = p.shard else { continue };
        match count {
            None => count = Some(s.count),
            Some(n) if n != s.count => return Err(InputError::new(field, format!("{file} is shard {}/{} of a split into {} parts, the others of {n}", s.index, s.count, s.count))),
            Some(_) => {}
        }
        by_shard.entry(s.index).or_default().push(file);
    }
    if let Some(n) = count {
        let twice: Vec<String> = by_shard.iter().filter(|(_, f)| f.len() > 1).map(|(k, f)| format!("shard {k}/{n} ({})", f.join(", "))).collect();
        if !twice.is_empty() {
            return Err(InputError::new(field, format!("duplicated: {}", twice.join("; "))));
        }
        let missing: Vec<String> = (1..=n).filter(|k| !by_shard.contains_key(k)).map(|k| format!("{k}/{n}")).collect();
        if !missing.is_empty() {
            return Err(InputError::new(field, format!("missing shard(s) {} of the study ({} of {n} given)", missing.join(", "), by_shard.len())));
        }
    }
    let controllers: Vec<String> = first.controllers.iter().map(|c| c.controller.clone()).collect();
    let mut seen: BTreeSet<(usize, &str)> = BTreeSet::new();
    for (_, p) in parts {
        seen.extend(p.runs.iter().map(|r| (r.index, &*r.controller)));
    }
    let absent: Vec<usize> = (0..first.initial_states).filter(|&i| controllers.iter().any(|c| !seen.contains(&(i, c.as_str())))).collect();
    if let Some(&i) = absent.first() {
        return Err(InputError::new(field, format!("{} of the {} initial states were not run (the first: {i}); give every shard", absent.len(), first.initial_states)));
    }
    Ok(())
}

/// The first key (in order) whose value differs between two fingerprints, or that only one has.
fn first_difference(a: &BTreeMap<String, serde_json::Value>, b: &BTreeMap<String, serde_json::Value>) -> Option<String> {
    a.keys().chain(b.keys()).collect::<BTreeSet<_>>().into_iter().find(|k| a.get(*k) != b.get(*k)).cloned()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let map: BTreeMap<String, String> = pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        move |k| map.get(k).cloned()
    }

    #[test]
    fn arrays_from_zero_and_from_one_give_the_same_shards() {
        for min in [0, 1] {
            let shards: Vec<Shard> = (min..min + 4)
                .map(|id| shard_from_slurm(env(&[("SLURM_ARRAY_TASK_ID", &id.to_string()), ("SLURM_ARRAY_TASK_COUNT", "4"), ("SLURM_ARRAY_TASK_MIN", &min.to_string())])).unwrap().unwrap())
                .collect();
            assert_eq!(shards, (1..=4).map(|index| Shard { index, count: 4 }).collect::<Vec<_>>(), "array from {min}");
        }
        let stepped = shard_from_slurm(env(&[("SLURM_ARRAY_TASK_ID", "7"), ("SLURM_ARRAY_TASK_COUNT", "4"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_STEP", "2")]));
        assert_eq!(stepped.unwrap(), Some(Shard { index: 4, count: 4 }));
    }

    #[test]
    fn outside_an_array_there_is_no_shard_and_bad_variables_are_named() {
        assert_eq!(shard_from_slurm(env(&[])).unwrap(), None);
        let e = shard_from_slurm(env(&[("SLURM_ARRAY_TASK_ID", "3")])).unwrap_err();
        assert!(e.to_string().contains("SLURM_ARRAY_TASK_COUNT"), "{e}");
        let e = shard_from_slurm(env(&[("SLURM_ARRAY_TASK_ID", "9"), ("SLURM_ARRAY_TASK_COUNT", "4"), ("SLURM_ARRAY_TASK_MIN", "1")])).unwrap_err();
        assert!(e.to_string().contains("--shard"), "{e}");
    }
}
