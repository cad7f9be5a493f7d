//! Which shard this process is: `I/N` from the command line, or `auto` from the array-job
//! environment of the scheduler.
//!
//! `auto` reads the index from, in this order, `SLURM_ARRAY_TASK_ID` (Slurm job arrays),
//! `JOB_COMPLETION_INDEX` (Kubernetes Indexed Jobs) and `AWS_BATCH_JOB_ARRAY_INDEX` (AWS
//! Batch array jobs). The count is the explicit `--shard-count` when given, else
//! `SLURM_ARRAY_TASK_COUNT` or `AWS_BATCH_JOB_ARRAY_SIZE` beside the index (Kubernetes has no
//! such variable: `--shard-count` is required there). An explicit count wins because a shard
//! resubmitted alone (`sbatch --array=K`) runs in an array of one task, where Slurm's count
//! is 1.

use std::fmt;

/// A shard: index `index` of `count` (0-based, `index < count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShardId {
    /// 0-based index.
    pub index: usize,
    /// Number of shards (≥ 1).
    pub count: usize,
}

impl fmt::Display for ShardId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Why a shard id cannot be had.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ShardIdError(pub String);

fn number(what: &str, v: &str) -> Result<usize, ShardIdError> {
    v.trim()
        .parse::<usize>()
        .map_err(|_| ShardIdError(format!("{what} = {v:?}: expected a whole number ≥ 0")))
}

fn checked(index: usize, count: usize, from: &str) -> Result<ShardId, ShardIdError> {
    if count == 0 {
        return Err(ShardIdError(format!(
            "{from}: the shard count is 0; expected at least 1"
        )));
    }
    if index >= count {
        return Err(ShardIdError(format!(
            "{from}: shard index {index} is not below the count {count} (indices are 0..{})",
            count - 1
        )));
    }
    Ok(ShardId { index, count })
}

/// Parses `--shard`: `I/N`, or `auto` with the environment read through `env` (a function so
/// tests need not set process variables). `count` is `--shard-count`.
pub fn resolve(
    arg: &str,
    count: Option<usize>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<ShardId, ShardIdError> {
    if arg.trim() != "auto" {
        let (i, n) = arg.split_once('/').ok_or_else(|| {
            ShardIdError(format!(
                "--shard {arg:?}: expected I/N (e.g. 0/4, 0-based) or auto"
            ))
        })?;
        let (i, n) = (number("--shard index", i)?, number("--shard count", n)?);
        if let Some(c) = count
            && c != n
        {
            return Err(ShardIdError(format!(
                "--shard {arg} disagrees with --shard-count {c}"
            )));
        }
        return checked(i, n, &format!("--shard {arg}"));
    }
    let get = |k: &str| env(k).filter(|v| !v.trim().is_empty());
    for (index_var, count_var) in [
        ("SLURM_ARRAY_TASK_ID", Some("SLURM_ARRAY_TASK_COUNT")),
        ("JOB_COMPLETION_INDEX", None),
        (
            "AWS_BATCH_JOB_ARRAY_INDEX",
            Some("AWS_BATCH_JOB_ARRAY_SIZE"),
        ),
    ] {
        let Some(iv) = get(index_var) else { continue };
        let index = number(index_var, &iv)?;
        let (n, from) = match (count, count_var.and_then(|c| get(c).map(|v| (c, v)))) {
            (Some(c), _) => (
                c,
                format!("--shard auto ({index_var}={index}, --shard-count {c})"),
            ),
            (None, Some((cv, v))) => (
                number(cv, &v)?,
                format!("--shard auto ({index_var}={index}, {cv}={v})"),
            ),
            (None, None) => {
                return Err(ShardIdError(format!(
                    "--shard auto: {index_var}={index} is set but not the shard count: give \
                     --shard-count N{}",
                    count_var.map_or(String::new(), |c| format!(" (or set {c})"))
                )));
            }
        };
        return checked(index, n, &from);
    }
    Err(ShardIdError(
        "--shard auto: none of SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, \
         AWS_BATCH_JOB_ARRAY_INDEX is set; run inside an array job or give --shard I/N"
            .into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            vars.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn explicit_and_automatic_ids() {
        let none = env(&[]);
        assert_eq!(
            resolve("2/4", None, &none),
            Ok(ShardId { index: 2, count: 4 })
        );
        assert!(
            resolve("4/4", None, &none)
                .unwrap_err()
                .0
                .contains("not below")
        );
        assert!(
            resolve("1/0", None, &none)
                .unwrap_err()
                .0
                .contains("count is 0")
        );
        assert!(resolve("x/4", None, &none).unwrap_err().0.contains("\"x\""));
        assert!(resolve("3", None, &none).unwrap_err().0.contains("I/N"));
        assert!(
            resolve("1/4", Some(3), &none)
                .unwrap_err()
                .0
                .contains("disagrees")
        );
        assert!(
            resolve("auto", None, &none)
                .unwrap_err()
                .0
                .contains("none of")
        );
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            resolve("auto", None, &slurm),
            Ok(ShardId { index: 3, count: 4 })
        );
        // A shard resubmitted alone: Slurm says count 1, --shard-count says 4.
        let alone = env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
        ]);
        assert_eq!(
            resolve("auto", Some(4), &alone),
            Ok(ShardId { index: 2, count: 4 })
        );
        assert!(
            resolve("auto", None, &alone)
                .unwrap_err()
                .0
                .contains("not below")
        );
        let k8s = env(&[("JOB_COMPLETION_INDEX", "1")]);
        assert!(
            resolve("auto", None, &k8s)
                .unwrap_err()
                .0
                .contains("--shard-count")
        );
        assert_eq!(
            resolve("auto", Some(2), &k8s),
            Ok(ShardId { index: 1, count: 2 })
        );
        let aws = env(&[
            ("AWS_BATCH_JOB_ARRAY_INDEX", "0"),
            ("AWS_BATCH_JOB_ARRAY_SIZE", "5"),
        ]);
        assert_eq!(
            resolve("auto", None, &aws),
            Ok(ShardId { index: 0, count: 5 })
        );
        let bad = env(&[("SLURM_ARRAY_TASK_ID", "-1")]);
        assert!(
            resolve("auto", Some(4), &bad)
                .unwrap_err()
                .0
                .contains("SLURM_ARRAY_TASK_ID")
        );
    }
}
