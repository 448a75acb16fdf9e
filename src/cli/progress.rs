//! What the stages print as they go: a line per stage done, and the
//! sweep's progress (a bar with ETA on a terminal, plain lines otherwise,
//! both on stderr so that stdout keeps the results).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
use std::sync::OnceLock;
use voidtrack::pipeline::plan::{BUILD, Plan};
use voidtrack::pipeline::stages::{Reduced, Reported, Stage};
use voidtrack::pipeline::sweep::{Event, SweepSummary};
use voidtrack::reduce::TABLES;

/// Progress of the stages: a bar with ETA over the sweep on a terminal,
/// plain lines otherwise (both on stderr, so stdout keeps the results).
pub struct Progress {
    /// Draw a bar (stderr is a terminal and the command wants one).
    bar_wanted: bool,
    /// The bar, made when the sweep starts.
    bar: OnceLock<ProgressBar>,
}

impl Progress {
    /// A bar when stderr is a terminal, plain lines otherwise.
    pub fn bar() -> Self {
        Progress {
            bar_wanted: std::io::stderr().is_terminal(),
            bar: OnceLock::new(),
        }
    }

    /// Plain lines, one per finished case.
    pub fn lines() -> Self {
        Progress {
            bar_wanted: false,
            bar: OnceLock::new(),
        }
    }

    /// Prints what a stage reports: its line when it is done, and the
    /// sweep's progress.
    pub fn stage(&self, e: &Stage<'_>) {
        match e {
            Stage::Planned { plan, wall_time_s } => print_plan(plan, *wall_time_s),
            Stage::Case(e) => self.event(e),
            Stage::Simulated { summary, out } => {
                if let Some(b) = self.bar.get() {
                    b.finish_and_clear();
                }
                print_sweep(summary, out);
            }
            Stage::Reduced(r) => print_reduced(r),
            Stage::Reported(r) => print_reported(r),
        }
    }

    /// Prints one sweep event.
    fn event(&self, e: &Event<'_>) {
        match e {
            Event::Start {
                in_shard,
                skipped,
                stale,
                ..
            } => {
                if self.bar_wanted {
                    let b = ProgressBar::new(*in_shard as u64);
                    b.set_style(
                        ProgressStyle::with_template(
                            "{bar:40} {pos}/{len} cases, {elapsed} elapsed, ETA {eta}",
                        )
                        .expect("a valid template"),
                    );
                    b.set_length((in_shard - skipped) as u64);
                    let _ = self.bar.set(b);
                }
                if *stale > 0 {
                    let line = format!(
                        "{stale} case(s) finished earlier by another build of voidtrack (build {BUILD} now) are run again"
                    );
                    match self.bar.get() {
                        Some(b) => b.println(line),
                        None => eprintln!("{line}"),
                    }
                }
            }
            Event::Done {
                case,
                error,
                wall_time_s,
                done,
                to_run,
            } => {
                let line = match error {
                    None => format!(
                        "[{done:>3}/{to_run}] ok      {wall_time_s:5.1} s  {}  ({})",
                        case.name, case.id
                    ),
                    Some(m) => format!(
                        "[{done:>3}/{to_run}] FAILED  {wall_time_s:5.1} s  {}  ({}): {m}",
                        case.name, case.id
                    ),
                };
                match self.bar.get() {
                    Some(b) => {
                        if error.is_some() {
                            b.println(line);
                        }
                        b.inc(1);
                    }
                    None => eprintln!("{line}"),
                }
            }
        }
    }
}

/// Stage 1's line: the study expanded into its cases.
fn print_plan(plan: &Plan, wall_time_s: f64) {
    say!(
        "stage 1, plan: study {} ({}): {} cases ({} voided, {} nominal twins) in {:.2} s",
        plan.meta.study,
        plan.meta.origin,
        plan.cases.len(),
        plan.cases.iter().filter(|c| c.voided).count(),
        plan.cases.iter().filter(|c| !c.voided).count(),
        wall_time_s
    );
}

/// Stage 2's line and its failed cases.
fn print_sweep(s: &SweepSummary, out: &Path) {
    say!(
        "stage 2, simulate: {} of {} cases run in {:.1} s ({} failed), {} finished earlier and skipped; results in {}",
        s.ran,
        s.in_shard,
        s.wall_time_s,
        s.failures.len(),
        s.skipped,
        out.display()
    );
    for f in &s.failures {
        say!("  FAILED {} ({}): {}", f.name, f.id, f.message);
    }
}

/// Stage 3's line: the cases by status and the tables written.
pub fn print_reduced(r: &Reduced) {
    let statuses = r
        .statuses
        .iter()
        .map(|(k, v)| format!("{v} {k}"))
        .collect::<Vec<_>>()
        .join(", ");
    say!(
        "stage 3, reduce: {} cases ({statuses}) from {} result files in {} folder(s), {:.2} s; tables in {}: {}",
        r.tables.cases.height(),
        r.files,
        r.folders,
        r.wall_time_s,
        r.out.display(),
        TABLES
            .iter()
            .zip(r.tables.heights())
            .map(|(n, h)| format!("{n} ({h} rows)"))
            .collect::<Vec<_>>()
            .join(", ")
    );
}

/// Stage 4's line: the report written.
fn print_reported(r: &Reported) {
    let (s, out) = (&r.summary, &r.out);
    if r.none_finished() {
        say!(
            "stage 4, report: no case finished: {} and {} list the failed cases and hold no verdict",
            out.join("index.html").display(),
            out.join("report.md").display()
        );
        return;
    }
    say!(
        "stage 4, report: {} figures and {} files in {} ({:.2} s): {} and {}; {} limit check(s) fail",
        s.figures,
        s.files.len(),
        out.display(),
        r.wall_time_s,
        out.join("index.html").display(),
        out.join("report.md").display(),
        s.limit_failures
    );
}
