//! `voidtrack reduce`, `report`, `run` and `assess`: glue over
//! [`voidtrack::pipeline`], [`voidtrack::reduce`] and [`voidtrack::report`].

use super::Verdict;
use super::progress::{Progress, plan, print_sweep, sweep};
use anyhow::{Context as _, bail};
use std::path::{Path, PathBuf};
use std::time::Instant;
use voidtrack::pipeline::report_input;
use voidtrack::pipeline::results::{STUDY_FILE, read_results};
use voidtrack::pipeline::site::{Site, assess};
use voidtrack::pipeline::study::{Study, StudyMeta};
use voidtrack::pipeline::sweep::Shard;
use voidtrack::reduce::{Measure, TABLES, Tables, reduce_with_traces};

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

/// Reduces results folders into `out`; returns the tables and the study.
fn reduce_dirs(dirs: &[PathBuf], out: &Path) -> anyhow::Result<(Tables, StudyMeta)> {
    let t0 = Instant::now();
    let set = read_results(dirs)?;
    let mut tables = reduce_with_traces(&set.cases, &set.results, &set.traces)?;
    tables.write(out)?;
    let json = serde_json::to_string_pretty(&set.meta)?;
    voidtrack::fsio::write_bytes_atomic(&out.join(STUDY_FILE), json.as_bytes())?;
    let statuses = status_line(&tables)?;
    say!(
        "stage 3, reduce: {} cases ({statuses}) from {} result files in {} folder(s), {:.2} s; tables in {}: {}",
        tables.cases.height(),
        set.files,
        dirs.len(),
        t0.elapsed().as_secs_f64(),
        out.display(),
        TABLES
            .iter()
            .zip(tables.heights())
            .map(|(n, h)| format!("{n} ({h} rows)"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok((tables, set.meta))
}

fn status_line(t: &Tables) -> anyhow::Result<String> {
    let s = t.cases.column("status")?.str()?.clone();
    let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
    for v in s.iter().flatten() {
        *counts.entry(v.to_string()).or_default() += 1;
    }
    Ok(counts
        .iter()
        .map(|(k, v)| format!("{v} {k}"))
        .collect::<Vec<_>>()
        .join(", "))
}

fn all_ok(t: &Tables) -> anyhow::Result<bool> {
    let s = t.cases.column("status")?.str()?.clone();
    Ok(s.iter().all(|v| v == Some("ok")))
}

/// Prints the increases of the voided cases, one line per case.
fn print_increases(t: &Tables) -> anyhow::Result<()> {
    let m = &t.maxima;
    let name = m.column("case_name")?.str()?.clone();
    let voided = m.column("voided")?.bool()?.clone();
    let q = m.column("quantity")?.str()?.clone();
    let v = m.column("max_value")?.f64()?.clone();
    let inc = m.column("increase_pct")?.f64()?.clone();
    let mut rows: Vec<(String, Vec<String>)> = Vec::new();
    for i in 0..m.height() {
        if voided.get(i) != Some(true) {
            continue;
        }
        let n = name.get(i).unwrap_or("").to_string();
        if rows.last().map(|r| &r.0) != Some(&n) {
            rows.push((n.clone(), vec!["–".into(); 4]));
        }
        if let Some(k) = Measure::SIMULATED
            .iter()
            .position(|x| Some(x.key()) == q.get(i))
        {
            rows.last_mut().expect("pushed").1[k] = format!(
                "{:.1} ({})",
                v.get(i).unwrap_or(f64::NAN),
                inc.get(i).map_or("–".into(), |p| format!("{p:+.1}%"))
            );
        }
    }
    if rows.is_empty() {
        return Ok(());
    }
    say_no_nl!("  {:<32}", "voided case");
    for m in Measure::SIMULATED {
        say_no_nl!(" {:>24}", format!("{} ({})", m.label(), m.unit()));
    }
    say!();
    for (n, cells) in rows {
        say_no_nl!("  {n:<32}");
        for c in cells {
            say_no_nl!(" {c:>24}");
        }
        say!();
    }
    Ok(())
}

/// Runs `voidtrack reduce`.
pub fn run_reduce(a: ReduceArgs) -> anyhow::Result<Verdict> {
    let out = a.out.clone().unwrap_or_else(|| a.dirs[0].join("tables"));
    let (tables, _) = reduce_dirs(&a.dirs, &out)?;
    print_increases(&tables)?;
    Ok(Verdict::from_ok(all_ok(&tables)?))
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

fn write_report(
    tables: &Tables,
    meta: &StudyMeta,
    out: &Path,
    command: String,
) -> anyhow::Result<()> {
    let t0 = Instant::now();
    let input = report_input(meta, command)?;
    let r = voidtrack::report::write(&input, tables, out)?;
    say!(
        "stage 4, report: {} figures and {} files in {} ({:.2} s): {} and {}; {} limit check(s) fail",
        r.figures,
        r.files.len(),
        out.display(),
        t0.elapsed().as_secs_f64(),
        out.join("index.html").display(),
        out.join("report.md").display(),
        r.limit_failures
    );
    Ok(())
}

/// Runs `voidtrack report`.
pub fn run_report(a: ReportArgs) -> anyhow::Result<Verdict> {
    let tables_dir = if a.dir.join("maxima.parquet").is_file() {
        a.dir.clone()
    } else if a.dir.join("tables").join("maxima.parquet").is_file() {
        a.dir.join("tables")
    } else if a.dir.join(STUDY_FILE).is_file() {
        let out = a.dir.join("tables");
        reduce_dirs(std::slice::from_ref(&a.dir), &out)?;
        out
    } else {
        bail!(
            "{}: neither a tables folder (maxima.parquet) nor a results folder (study.json); run `voidtrack simulate STUDY.yaml --out DIR` and `voidtrack reduce DIR` first",
            a.dir.display()
        );
    };
    let tables = Tables::read(&tables_dir)?;
    let meta_path = tables_dir.join(STUDY_FILE);
    let meta: StudyMeta = serde_json::from_str(
        &std::fs::read_to_string(&meta_path)
            .with_context(|| format!("reading {}", meta_path.display()))?,
    )
    .with_context(|| format!("reading {}", meta_path.display()))?;
    write_report(
        &tables,
        &meta,
        &a.out,
        format!(
            "voidtrack report {} --out {}",
            a.dir.display(),
            a.out.display()
        ),
    )?;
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
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports").join(&name));
    let results = a
        .results
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&name));
    let plan = plan(&study)?;
    let s = sweep(&plan, &results, Shard::ALL)?;
    print_sweep(&s, &results);
    let (tables, meta) = reduce_dirs(std::slice::from_ref(&results), &results.join("tables"))?;
    print_increases(&tables)?;
    let mut command = "voidtrack run".to_string();
    if let Some(s) = &a.study {
        command.push_str(&format!(" {s}"));
    }
    if let Some(o) = &a.out {
        command.push_str(&format!(" --out {}", o.display()));
    }
    write_report(&tables, &meta, &out, command)?;
    say!("done in {:.1} s", t0.elapsed().as_secs_f64());
    Ok(Verdict::from_ok(s.all_ok() && all_ok(&tables)?))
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
}

/// Runs `voidtrack assess`: exit 0 when the site is fine at its line speed,
/// 1 when a restriction (or repair) is needed.
pub fn run_assess(a: AssessArgs) -> anyhow::Result<Verdict> {
    let site = Site::resolve(&a.site)?;
    let (out, temporary) = match &a.out {
        Some(o) => (o.clone(), false),
        None => (
            std::env::temp_dir().join(format!(
                "voidtrack-assess-{}-{}",
                std::process::id(),
                site.file.site
            )),
            true,
        ),
    };
    let progress = Progress::new();
    let result = assess(&site, &out, &|e| progress.event(e));
    if temporary {
        let _ = std::fs::remove_dir_all(&out);
    }
    let assessment = result?;
    if a.json {
        say!("{}", serde_json::to_string_pretty(&assessment)?);
    } else {
        say_no_nl!("{assessment}");
    }
    Ok(Verdict::from_ok(assessment.fine_at_line_speed))
}
