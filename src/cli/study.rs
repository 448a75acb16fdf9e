//! `voidtrack reduce`, `report`, `run` and `assess`: their arguments, and
//! the printing of what [`voidtrack::pipeline::stages`] did.

use super::Verdict;
use super::progress::{Progress, print_reduced};
use std::path::PathBuf;
use std::time::Instant;
use voidtrack::pipeline::plan::Study;
use voidtrack::pipeline::site::Site;
use voidtrack::pipeline::stages::{self, Reduced, RunPaths, Stage};
use voidtrack::quantity::Quantity;
use voidtrack::quantity::increase_text;

/// Arguments of `voidtrack reduce`.
#[derive(clap::Args, Debug)]
pub struct ReduceArgs {
    /// Results folders written by `simulate STUDY.yaml --out DIR` (the shards of one study)
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder of the tables (default: the first folder's `tables/`)
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Prints the increases of the voided cases, one line per case.
fn print_increases(r: &Reduced) {
    if r.increases.is_empty() {
        return;
    }
    say_no_nl!("  {:<32}", "voided case");
    for m in Quantity::SIMULATED {
        say_no_nl!(" {:>24}", format!("{} ({})", m.label(), m.unit()));
    }
    say!();
    for row in &r.increases {
        say_no_nl!("  {:<32}", row.case_name);
        for (cell, m) in row.values.iter().zip(Quantity::SIMULATED) {
            let c = match cell {
                Some(x) => format!(
                    "{} ({})",
                    x.value.map_or("–".into(), |v| format!("{v:.1}")),
                    increase_text(m, x.increase_pct, x.change)
                ),
                None => "–".into(),
            };
            say_no_nl!(" {c:>24}");
        }
        say!();
    }
}

/// Runs `voidtrack reduce`.
pub fn run_reduce(a: ReduceArgs) -> anyhow::Result<Verdict> {
    let out = a.out.clone().unwrap_or_else(|| a.dirs[0].join("tables"));
    let reduced = stages::reduce_dir(&a.dirs, &out)?;
    print_reduced(&reduced);
    print_increases(&reduced);
    if reduced.none_ok() {
        anyhow::bail!("{}", reduced.none_ok_message());
    }
    Ok(Verdict::from_ok(reduced.all_ok()))
}

/// Arguments of `voidtrack report`.
#[derive(clap::Args, Debug)]
pub struct ReportArgs {
    /// A tables folder (written by `reduce`), or a results folder (its `tables/`, reduced first when absent)
    pub dir: PathBuf,
    /// The report folder, e.g. reports/NAME
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `voidtrack report`.
pub fn run_report(a: ReportArgs) -> anyhow::Result<Verdict> {
    let command = format!(
        "voidtrack report {} --out {}",
        a.dir.display(),
        a.out.display()
    );
    let progress = Progress::lines();
    let reported = stages::report_dir(&a.dir, &a.out, command, &|e| progress.stage(e))?;
    if reported.none_finished() {
        anyhow::bail!("{}", reported.none_finished_message());
    }
    Ok(Verdict::Pass)
}

/// Arguments of `voidtrack run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A study file or built-in study name (default: the built-in `quick`)
    pub study: Option<String>,
    /// The report folder (default: reports/STUDY)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The results folder, kept so that a rerun resumes (default: results/STUDY)
    #[arg(long)]
    pub results: Option<PathBuf>,
}

/// Runs `voidtrack run`: plan, simulate, reduce, report.
pub fn run(a: RunArgs) -> anyhow::Result<Verdict> {
    let t0 = Instant::now();
    let arg = a.study.clone().unwrap_or_else(|| "quick".into());
    let study = Study::resolve(&arg)?;
    let name = study.file.study.clone();
    let paths = RunPaths {
        report: a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("reports").join(&name)),
        results: a
            .results
            .clone()
            .unwrap_or_else(|| PathBuf::from("results").join(&name)),
    };
    let mut command = "voidtrack run".to_string();
    if let Some(s) = &a.study {
        command.push_str(&format!(" {s}"));
    }
    if let Some(o) = &a.out {
        command.push_str(&format!(" --out {}", o.display()));
    }
    let progress = Progress::bar();
    let outcome = stages::run_study(&study, &paths, command, &|e| {
        progress.stage(e);
        if let Stage::Reduced(r) = e {
            print_increases(r);
        }
    })?;
    // No case finished: an error (exit 2), before the degradation runs on
    // a study that has no result.
    if outcome.reduced.none_ok() {
        anyhow::bail!(
            "{}; the report in {} lists the failed cases and holds no verdict",
            outcome.reduced.none_ok_message(),
            paths.report.display()
        );
    }
    if study.file.degradation.is_some() {
        super::degrade::run_study(
            &study,
            &Default::default(),
            &paths.report.join("degradation"),
            true,
        )?;
    }
    say!("done in {:.1} s", t0.elapsed().as_secs_f64());
    Ok(Verdict::from_ok(outcome.all_ok()))
}

/// Arguments of `voidtrack assess`.
#[derive(clap::Args, Debug)]
pub struct AssessArgs {
    /// An inspected site (YAML) or a built-in site name
    pub site: String,
    /// Print one JSON object instead of the readable assessment
    #[arg(long)]
    pub json: bool,
    /// Keep the simulation results in this folder (a rerun resumes); default: a temporary folder
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A traffic (YAML file or text such as "25 MGT/year of class91"): add the time to the next
    /// restriction from the degradation loop (`voidtrack degrade`, the site's `degradation:` settings)
    #[arg(long)]
    pub traffic: Option<String>,
}

/// Runs `voidtrack assess`: exit 0 when the site is fine at its line speed,
/// 1 when a restriction (or repair) is needed.
pub fn run_assess(a: AssessArgs) -> anyhow::Result<Verdict> {
    let site = Site::resolve(&a.site)?;
    let progress = Progress::lines();
    let mut assessment = stages::assess_site(&site, a.out.as_deref(), &|e| progress.stage(e))?;
    if let Some(t) = &a.traffic {
        assessment.time_to_next_restriction = Some(super::degrade::next_restriction(&site, t)?);
    }
    if a.json {
        say!("{}", serde_json::to_string_pretty(&assessment)?);
    } else {
        say_no_nl!("{assessment}");
    }
    Ok(Verdict::from_ok(assessment.fine_at_line_speed))
}
