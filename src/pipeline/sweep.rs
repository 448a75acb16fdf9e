//! Stage 2: every case of a plan on the solver, in parallel.
//!
//! - The case list (`cases.parquet`, `cases.csv`) and `study.json` are
//!   written before any case runs.
//! - Cases run on rayon's pool (one case per task; each case is sequential,
//!   so results do not depend on the number of threads: set
//!   `RAYON_NUM_THREADS` to choose it).
//! - Each finished case is written to `cases/<case_id>.parquet` atomically
//!   ([`crate::fsio`]): a file that exists is complete, so a killed sweep
//!   loses at most the cases that were running.
//! - A rerun skips every case whose file holds `status = ok` and was made
//!   by this build ([`super::plan::BUILD`], a fingerprint of the source
//!   that computes results); failed cases, and finished ones of another
//!   build (stale after a solver change), are run again.
//! - A case that fails (a bad input found late, a solver error, even a
//!   panic) is written as an error row with its message, and the sweep goes
//!   on.
//! - A shard `K/N` runs the cases whose 0-based index i in the case list has
//!   `i mod N = K − 1` (round robin, so each shard gets a similar mix of
//!   speeds); the union of the N shards is the whole list.

use super::PipelineError;
use super::plan::{Plan, PlannedCase};
use super::results::{Prior, case_file, case_frame, prior_result, write_case_list};
use crate::case::{CaseOutput, run_case};
use crate::table::{TableError, write_parquet};
use rayon::prelude::*;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Instant;

/// One slice of a case list: shard `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1 ..= count.
    pub index: usize,
    /// >= 1.
    pub count: usize,
}

impl Shard {
    /// The whole list.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether the case at 0-based `case_index` belongs to this shard.
    pub fn holds(&self, case_index: usize) -> bool {
        case_index % self.count == self.index - 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            format!(
                "shard \"{s}\" must be K/N with 1 <= K <= N, e.g. 2/8 (the second of eight slices; a batch array job passes its task id as K)"
            )
        };
        let (k, n) = s.trim().split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { index: k, count: n })
    }
}

/// What the sweep reports as it goes.
#[derive(Clone, Copy, Debug)]
pub enum Event<'a> {
    /// Before the first case: cases of the shard, already finished, to run.
    Start {
        /// Cases in the shard.
        in_shard: usize,
        /// Finished earlier (skipped).
        skipped: usize,
        /// Of those to run: finished earlier by another build (stale).
        stale: usize,
        /// To run now.
        to_run: usize,
    },
    /// A case finished (ok or failed).
    Done {
        /// The case.
        case: &'a PlannedCase,
        /// The error message when it failed.
        error: Option<&'a str>,
        /// Its wall time, s.
        wall_time_s: f64,
        /// Cases finished so far in this run.
        done: usize,
        /// Cases to run in this run.
        to_run: usize,
    },
}

/// A failed case.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// Case id.
    pub id: String,
    /// Case name.
    pub name: String,
    /// The error message.
    pub message: String,
}

/// The outcome of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSummary {
    /// Cases in the whole list.
    pub total: usize,
    /// Cases in this shard.
    pub in_shard: usize,
    /// Finished earlier, skipped.
    pub skipped: usize,
    /// Run now (ok or failed).
    pub ran: usize,
    /// The failed cases of this run.
    pub failures: Vec<Failure>,
    /// Wall time of the sweep, s.
    pub wall_time_s: f64,
}

impl SweepSummary {
    /// True when no case of this run failed.
    pub fn all_ok(&self) -> bool {
        self.failures.is_empty()
    }

    /// True when the shard has cases and every one of them failed in this
    /// run: nothing to judge, an error (exit 2), not a verdict. (A case
    /// that finished ok before is skipped, never failed, so none was.)
    pub fn none_finished(&self) -> bool {
        self.in_shard > 0 && self.skipped == 0 && self.failures.len() == self.in_shard
    }

    /// What a sweep none of whose cases finished says: how many failed and
    /// the first of them (in case-list order) with its message; `what`
    /// names the cases (`the study quick`, `the route r`).
    pub fn none_finished_message(&self, what: &str) -> String {
        let first = self.failures.first().map_or(String::new(), |f| {
            format!("; the first, `{}` ({}): {}", f.name, f.id, f.message)
        });
        format!(
            "no case of {what} finished: all {} cases failed{first}; there is nothing to judge",
            self.in_shard
        )
    }
}

fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        format!("the solver panicked: {s}")
    } else if let Some(s) = p.downcast_ref::<String>() {
        format!("the solver panicked: {s}")
    } else {
        "the solver panicked".into()
    }
}

/// Runs one case on the solver (a panic becomes an error message); returns
/// the outcome and its wall time.
fn compute_one(case: &PlannedCase, base: Option<&Path>) -> (Result<CaseOutput, String>, f64) {
    let t0 = Instant::now();
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_case(&case.case, base)));
    let output = match run {
        Ok(Ok(o)) => Ok(o),
        Ok(Err(e)) => Err(e.to_string()),
        Err(p) => Err(panic_message(p)),
    };
    (output, t0.elapsed().as_secs_f64())
}

/// Writes a computed case's histories (when it asks for them) and its result
/// file; returns the error message when the case failed.
fn write_one(
    case: &PlannedCase,
    out: &Path,
    output: &Result<CaseOutput, String>,
    wall: f64,
) -> Option<String> {
    let mut outcome = match output {
        Ok(o) => {
            if case.case.outputs.histories {
                o.write(&out.join(super::results::CASES_DIR).join(&case.id), true)
                    .map_err(|e| e.to_string())
                    .map(|_| o)
            } else {
                Ok(o)
            }
        }
        Err(m) => Err(m.clone()),
    };
    let path = case_file(out, &case.id);
    let write = |outcome: Result<&CaseOutput, String>| -> Result<(), String> {
        let mut df = case_frame(case, outcome, wall).map_err(|e| {
            TableError::Polars {
                path: path.display().to_string(),
                message: e.to_string(),
            }
            .to_string()
        })?;
        write_parquet(&path, &mut df).map_err(|e| e.to_string())
    };
    if let Err(m) = write(outcome.clone()) {
        // Try to leave an error row; if even that fails the case stays unfinished.
        let _ = write(Err(m.clone()));
        outcome = Err(m);
    }
    outcome.err()
}

/// Runs the cases of `shard` of `plan` into results folder `out`.
pub fn simulate(
    plan: &Plan,
    out: &Path,
    shard: Shard,
    on_event: &(dyn Fn(&Event<'_>) + Sync),
) -> Result<SweepSummary, PipelineError> {
    let t0 = Instant::now();
    write_case_list(out, plan)?;
    let cdir = out.join(super::results::CASES_DIR);
    std::fs::create_dir_all(&cdir).map_err(|e| crate::fsio::FileError::new(&cdir, e))?;
    let in_shard: Vec<&PlannedCase> = plan.cases.iter().filter(|c| shard.holds(c.index)).collect();
    let prior: Vec<Prior> = in_shard.iter().map(|c| prior_result(out, &c.id)).collect();
    let todo: Vec<&PlannedCase> = in_shard
        .iter()
        .zip(&prior)
        .filter(|(_, p)| **p != Prior::Current)
        .map(|(c, _)| *c)
        .collect();
    let skipped = in_shard.len() - todo.len();
    let stale = prior.iter().filter(|p| **p == Prior::Stale).count();
    on_event(&Event::Start {
        in_shard: in_shard.len(),
        skipped,
        stale,
        to_run: todo.len(),
    });
    let base: Option<PathBuf> = plan.meta.base_dir.as_ref().map(PathBuf::from);
    let to_run = todo.len();
    // The cases compute on rayon's pool; their files are written by one
    // plain thread as each case finishes. Polars writes through its own
    // pool, and a rayon worker that waits on another pool steals more cases
    // meanwhile: written from the workers, a case's file would wait until
    // every case stacked above it had finished, and a killed sweep would
    // lose all of them.
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Result<CaseOutput, String>, f64)>();
    let mut failures: Vec<(usize, Failure)> = std::thread::scope(|scope| {
        let todo = &todo;
        let writer = scope.spawn(move || {
            let mut failures = Vec::new();
            for (k, (i, output, wall)) in rx.into_iter().enumerate() {
                let c: &PlannedCase = todo[i];
                let error = write_one(c, out, &output, wall);
                drop(output);
                on_event(&Event::Done {
                    case: c,
                    error: error.as_deref(),
                    wall_time_s: wall,
                    done: k + 1,
                    to_run,
                });
                if let Some(message) = error {
                    failures.push((
                        c.index,
                        Failure {
                            id: c.id.clone(),
                            name: c.name.clone(),
                            message,
                        },
                    ));
                }
            }
            failures
        });
        todo.par_iter().enumerate().for_each_with(tx, |tx, (i, c)| {
            let (output, wall) = compute_one(c, base.as_deref());
            // The writer only stops when every sender is gone.
            tx.send((i, output, wall)).expect("the writer thread runs");
        });
        writer.join().expect("the writer thread does not panic")
    });
    failures.sort_by_key(|f| f.0);
    Ok(SweepSummary {
        total: plan.cases.len(),
        in_shard: in_shard.len(),
        skipped,
        ran: to_run,
        failures: failures.into_iter().map(|f| f.1).collect(),
        wall_time_s: t0.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition() {
        assert_eq!(
            "2/8".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 8 }
        );
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let n = 3;
        for i in 0..20 {
            let owners: Vec<usize> = (1..=n)
                .filter(|&k| Shard { index: k, count: n }.holds(i))
                .collect();
            assert_eq!(owners.len(), 1, "case {i} in exactly one shard");
        }
        assert!((0..5).all(|i| Shard::ALL.holds(i)));
    }
}
