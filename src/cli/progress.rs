//! What a study prints as it goes: the plan line, the sweep's progress (a
//! bar with ETA on a terminal, plain lines otherwise, both on stderr so that
//! stdout keeps the results) and the sweep's summary.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;
use voidtrack::pipeline::study::{BUILD, Plan, Study};
use voidtrack::pipeline::sweep::{Event, Shard, SweepSummary, simulate};

/// Progress of a sweep: a bar with ETA on a terminal, plain lines otherwise
/// (both on stderr, so stdout keeps the results).
pub struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    /// Plain lines, one per finished case.
    pub fn new() -> Self {
        Progress { bar: None }
    }

    /// Prints one sweep event.
    pub fn event(&self, e: &Event<'_>) {
        match e {
            Event::Start { stale, .. } => {
                if *stale > 0 {
                    let line = format!(
                        "{stale} case(s) finished earlier by another build of voidtrack (build {BUILD} now) are run again"
                    );
                    match &self.bar {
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
                match &self.bar {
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

/// Runs a sweep with progress output.
pub fn sweep(plan: &Plan, out: &Path, shard: Shard) -> anyhow::Result<SweepSummary> {
    let in_shard = plan.cases.iter().filter(|c| shard.holds(c.index)).count();
    let mut progress = Progress::new();
    if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(in_shard as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases, {elapsed} elapsed, ETA {eta}",
            )
            .expect("a valid template"),
        );
        progress.bar = Some(b);
    }
    let summary = simulate(plan, out, shard, &|e| {
        if let (Event::Start { skipped, .. }, Some(b)) = (e, &progress.bar) {
            b.set_length((in_shard - skipped) as u64);
        }
        progress.event(e)
    })?;
    if let Some(b) = &progress.bar {
        b.finish_and_clear();
    }
    Ok(summary)
}

/// The sweep's summary line and its failed cases.
pub fn print_sweep(s: &SweepSummary, out: &Path) {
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

/// Stage 1: the study expanded into its cases, with a line about them.
pub fn plan(study: &Study) -> anyhow::Result<Plan> {
    let t0 = Instant::now();
    let plan = study.plan()?;
    say!(
        "stage 1, plan: study {} ({}): {} cases ({} voided, {} nominal twins) in {:.2} s",
        plan.meta.study,
        plan.meta.origin,
        plan.cases.len(),
        plan.cases.iter().filter(|c| c.voided).count(),
        plan.cases.iter().filter(|c| !c.voided).count(),
        t0.elapsed().as_secs_f64()
    );
    Ok(plan)
}
