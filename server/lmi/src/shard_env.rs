//! The shard of a sweep task from its scheduler's environment
//! (`aerobat sweep --shard auto`): a Slurm job array task or a Kubernetes
//! Indexed Job pod. A pure function of the environment, so that every rule
//! is unit-tested.
//!
//! - **Slurm**: `SLURM_ARRAY_TASK_ID` with `SLURM_ARRAY_TASK_MIN` and
//!   `SLURM_ARRAY_TASK_MAX` (the array's range: shard
//!   `ID − MIN + 1` of `MAX − MIN + 1`) or with `SLURM_ARRAY_TASK_COUNT`
//!   alone (range `0..COUNT−1`). When several are set they must agree: a
//!   stepped array such as `--array=0-6:2` (4 tasks over 0..6) is refused,
//!   its IDs do not number the shards.
//! - **Slurm with a count** (`--shard-count N` or [`SHARD_COUNT_VAR`], what
//!   `aerobat sweep slurm` writes into its job script): `SLURM_ARRAY_TASK_ID`
//!   is the 0-based shard index, `0..N−1`, so that one task can be
//!   resubmitted alone (`sbatch --array=2 job.sbatch`) and still be shard
//!   3/N; `SLURM_ARRAY_TASK_MAX` and `_COUNT`, when set, must fit in `N`.
//! - **Kubernetes**: `JOB_COMPLETION_INDEX` (0-based), with the count given
//!   by `--shard-count` (or [`SHARD_COUNT_VAR`]): shard `INDEX + 1` of it.
//!
//! Anything missing, non-numeric or out of range is refused with an error
//! naming the variable and its allowed range.

use std::collections::BTreeMap;

use crate::error::{LmiError, LmiResult};
use crate::sweep::Shard;

/// The environment variable holding the shard count of an Indexed Job (the
/// `--shard-count` flag wins when both are given).
pub const SHARD_COUNT_VAR: &str = "AEROBAT_SHARD_COUNT";

const TASK_ID: &str = "SLURM_ARRAY_TASK_ID";
const TASK_MIN: &str = "SLURM_ARRAY_TASK_MIN";
const TASK_MAX: &str = "SLURM_ARRAY_TASK_MAX";
const TASK_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
const K8S_INDEX: &str = "JOB_COMPLETION_INDEX";

fn bad(field: &'static str, reason: String) -> LmiError {
    LmiError::BadInput { field, reason }
}

/// Reads variable `name` as a whole number, if set.
fn number(env: &BTreeMap<String, String>, name: &'static str) -> LmiResult<Option<u64>> {
    match env.get(name) {
        None => Ok(None),
        Some(v) => v.trim().parse::<u64>().map(Some).map_err(|_| {
            bad(
                name,
                format!("{v:?} is not a whole number (allowed: 0 to {})", u32::MAX),
            )
        }),
    }
}

fn shard(number: u64, count: u64, field: &'static str) -> LmiResult<Shard> {
    let number = u32::try_from(number).map_err(|_| {
        bad(
            field,
            format!("{number} is too large (at most {})", u32::MAX),
        )
    })?;
    let count = u32::try_from(count).map_err(|_| {
        bad(
            field,
            format!("count {count} is too large (at most {})", u32::MAX),
        )
    })?;
    Ok(Shard { number, count })
}

/// The shard of this task from `env` (the process environment as a map);
/// `count` is `--shard-count` when given.
pub fn shard_from_env(env: &BTreeMap<String, String>, count: Option<u64>) -> LmiResult<Shard> {
    let given = match count {
        Some(0) => {
            return Err(bad(
                "shard-count",
                "0 is not allowed (allowed: 1 or more)".into(),
            ));
        }
        Some(c) => Some((c, "--shard-count")),
        None => match number(env, SHARD_COUNT_VAR)? {
            Some(0) => {
                return Err(bad(
                    SHARD_COUNT_VAR,
                    "0 is not allowed (allowed: 1 or more)".into(),
                ));
            }
            Some(c) => Some((c, SHARD_COUNT_VAR)),
            None => None,
        },
    };
    let slurm = env.contains_key(TASK_ID);
    let k8s = env.contains_key(K8S_INDEX);
    if slurm && k8s {
        return Err(bad(
            TASK_ID,
            format!("both {TASK_ID} and {K8S_INDEX} are set: one scheduler at a time"),
        ));
    }
    if k8s {
        let index = number(env, K8S_INDEX)?.unwrap_or_default();
        let Some((n, _)) = given else {
            return Err(bad(
                K8S_INDEX,
                format!(
                    "{K8S_INDEX}={index} needs the shard count: --shard-count N or {SHARD_COUNT_VAR}=N"
                ),
            ));
        };
        if index >= n {
            return Err(bad(
                K8S_INDEX,
                format!(
                    "{index} is outside the job's indexes (allowed: 0 to {})",
                    n - 1
                ),
            ));
        }
        return shard(index + 1, n, K8S_INDEX);
    }
    if !slurm {
        for v in [TASK_MIN, TASK_MAX, TASK_COUNT] {
            if env.contains_key(v) {
                return Err(bad(TASK_ID, format!("{v} is set but {TASK_ID} is not")));
            }
        }
        return Err(bad(
            "shard",
            format!(
                "--shard auto: neither {TASK_ID} (a Slurm job array task) nor {K8S_INDEX} \
                 (a Kubernetes Indexed Job) is set; give --shard i/n"
            ),
        ));
    }
    let id = number(env, TASK_ID)?.unwrap_or_default();
    let min = number(env, TASK_MIN)?;
    let max = number(env, TASK_MAX)?;
    let n_env = number(env, TASK_COUNT)?;
    if let Some((n, name)) = given {
        if id >= n {
            return Err(bad(
                TASK_ID,
                format!(
                    "{id} is not a shard index of {name}={n} (allowed: 0 to {})",
                    n - 1
                ),
            ));
        }
        if let Some(hi) = max
            && hi >= n
        {
            return Err(bad(
                TASK_MAX,
                format!(
                    "{hi}: the array goes past {name}={n} shards (allowed: 0 to {})",
                    n - 1
                ),
            ));
        }
        if let Some(c) = n_env
            && c > n
        {
            return Err(bad(
                TASK_COUNT,
                format!("{c} tasks for {name}={n} shards (allowed: 1 to {n})"),
            ));
        }
        return shard(id + 1, n, TASK_ID);
    }
    let (lo, hi) = match (min, max, n_env) {
        (Some(lo), Some(hi), _) => {
            if lo > hi {
                return Err(bad(
                    TASK_MAX,
                    format!("{hi} is below {TASK_MIN}={lo} (allowed: {lo} or more)"),
                ));
            }
            (lo, hi)
        }
        (None, None, Some(0)) => {
            return Err(bad(
                TASK_COUNT,
                "0 is not allowed (allowed: 1 or more)".into(),
            ));
        }
        (None, None, Some(n)) => (0, n - 1),
        (Some(_), None, _) => {
            return Err(bad(TASK_MAX, format!("not set while {TASK_MIN} is")));
        }
        (None, Some(_), _) => {
            return Err(bad(TASK_MIN, format!("not set while {TASK_MAX} is")));
        }
        (None, None, None) => {
            return Err(bad(
                TASK_COUNT,
                format!(
                    "not set, and neither are {TASK_MIN}/{TASK_MAX}: the array's size is unknown"
                ),
            ));
        }
    };
    let n = hi - lo + 1;
    if let Some(c) = n_env
        && c != n
    {
        return Err(bad(
            TASK_COUNT,
            format!(
                "{c} does not match {TASK_MIN}={lo}..{TASK_MAX}={hi} ({n} tasks; a stepped \
                 array does not number the shards: use --array={lo}-{hi} or 0-{})",
                c.saturating_sub(1)
            ),
        ));
    }
    if !(lo..=hi).contains(&id) {
        return Err(bad(
            TASK_ID,
            format!("{id} is outside the array (allowed: {lo} to {hi})"),
        ));
    }
    shard(id - lo + 1, n, TASK_ID)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    fn ok(pairs: &[(&str, &str)], count: Option<u64>) -> (u32, u32) {
        let s = shard_from_env(&env(pairs), count).expect("a valid environment");
        (s.number, s.count)
    }

    /// The error's field and text, which must name `var` and the range.
    fn refused(pairs: &[(&str, &str)], count: Option<u64>, var: &str, says: &str) {
        let e = shard_from_env(&env(pairs), count).expect_err("refused");
        let text = e.to_string();
        assert!(text.contains(var), "{text:?} does not name {var}");
        assert!(text.contains(says), "{text:?} does not say {says:?}");
    }

    #[test]
    fn slurm_arrays_number_the_shards_from_their_min() {
        let a = [
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(ok(&a, None), (1, 4));
        let mut b = a;
        b[0].1 = "3";
        assert_eq!(ok(&b, None), (4, 4));
        // --array=1-4
        let c = [
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "4"),
        ];
        assert_eq!(ok(&c, None), (2, 4));
        // COUNT alone: 0-based
        let d = [
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "6"),
        ];
        assert_eq!(ok(&d, None), (6, 6));
        // with a count the ID is the 0-based shard index: one task of a
        // 4-shard sweep resubmitted alone (--array=2)
        let r = [
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "2"),
            ("SLURM_ARRAY_TASK_MAX", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
        ];
        assert_eq!(ok(&r, Some(4)), (3, 4));
        assert_eq!(ok(&r, None), (1, 1));
        assert_eq!(ok(&a, Some(4)), (1, 4));
        let mut v: Vec<(&str, &str)> = r.to_vec();
        v.push((SHARD_COUNT_VAR, "4"));
        assert_eq!(ok(&v, None), (3, 4));
        // a one-task array is the whole grid
        let e = [
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "7"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
        ];
        assert_eq!(ok(&e, None), (1, 1));
    }

    #[test]
    fn kubernetes_indexes_need_a_count() {
        let a = [("JOB_COMPLETION_INDEX", "0")];
        assert_eq!(ok(&a, Some(3)), (1, 3));
        let b = [("JOB_COMPLETION_INDEX", "2"), (SHARD_COUNT_VAR, "3")];
        assert_eq!(ok(&b, None), (3, 3));
        // the flag wins over the variable
        assert_eq!(ok(&b, Some(5)), (3, 5));
        refused(&a, None, "JOB_COMPLETION_INDEX", "--shard-count");
        refused(&b, Some(2), "JOB_COMPLETION_INDEX", "allowed: 0 to 1");
        refused(
            &[("JOB_COMPLETION_INDEX", "x")],
            Some(2),
            "JOB_COMPLETION_INDEX",
            "not a whole number",
        );
        refused(&a, Some(0), "shard-count", "allowed: 1 or more");
        refused(
            &[("JOB_COMPLETION_INDEX", "0"), (SHARD_COUNT_VAR, "0")],
            None,
            SHARD_COUNT_VAR,
            "allowed: 1 or more",
        );
    }

    #[test]
    fn inconsistent_slurm_environments_are_refused_naming_the_variable() {
        // nothing set
        refused(&[], None, "SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX");
        // non-numeric
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "one"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            None,
            "SLURM_ARRAY_TASK_ID",
            "not a whole number",
        );
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "-4"),
            ],
            None,
            "SLURM_ARRAY_TASK_COUNT",
            "not a whole number",
        );
        // id outside min..max
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "9"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_MAX", "4"),
            ],
            None,
            "SLURM_ARRAY_TASK_ID",
            "allowed: 1 to 4",
        );
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            None,
            "SLURM_ARRAY_TASK_ID",
            "allowed: 0 to 3",
        );
        // count mismatch (a stepped array 0-6:2)
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "6"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            None,
            "SLURM_ARRAY_TASK_COUNT",
            "does not match",
        );
        // a count the array does not fit in
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            Some(3),
            "SLURM_ARRAY_TASK_ID",
            "allowed: 0 to 2",
        );
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "3"),
            ],
            Some(3),
            "SLURM_ARRAY_TASK_MAX",
            "allowed: 0 to 2",
        );
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            Some(3),
            "SLURM_ARRAY_TASK_COUNT",
            "allowed: 1 to 3",
        );
        // half a range, no size, min above max, id without array
        refused(
            &[("SLURM_ARRAY_TASK_ID", "0"), ("SLURM_ARRAY_TASK_MIN", "0")],
            None,
            "SLURM_ARRAY_TASK_MAX",
            "not set",
        );
        refused(
            &[("SLURM_ARRAY_TASK_ID", "0")],
            None,
            "SLURM_ARRAY_TASK_COUNT",
            "not set",
        );
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_MIN", "4"),
                ("SLURM_ARRAY_TASK_MAX", "2"),
            ],
            None,
            "SLURM_ARRAY_TASK_MAX",
            "allowed: 4 or more",
        );
        refused(
            &[("SLURM_ARRAY_TASK_COUNT", "4")],
            None,
            "SLURM_ARRAY_TASK_ID",
            "is not",
        );
        // two schedulers at once
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("JOB_COMPLETION_INDEX", "0"),
            ],
            Some(4),
            "JOB_COMPLETION_INDEX",
            "one scheduler",
        );
    }
}
