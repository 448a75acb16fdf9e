//! The four stages chained, as the commands run them: the library decides
//! what a stage reads and writes, the caller only prints what it is told.
//!
//! ```text
//! simulate_study: Study ──plan──► Plan ──sweep──► OUT/                       (stages 1, 2)
//! reduce_dir:     OUT/… (shards) ──► TABLES/{NAME.parquet,NAME.csv}, TABLES/study.json (stage 3)
//! report_dir:     TABLES/ (or OUT/, reduced first when it has no tables/) ──► REPORT/  (stage 4)
//! run_study:      all four, OUT/tables/ between stages 3 and 4
//! assess_site:    a site's cases planned, swept and reduced in a results folder
//!                 (a temporary one unless kept), then assessed
//! ```
//!
//! Stage 3 writes `study.json` beside the tables: a tables folder is
//! self-contained, so that a report can be made from it anywhere.
//!
//! Each stage reports what it did through a [`Stage`] event as soon as it is
//! done (the sweep also per case), so that a caller prints as the work goes
//! and an error in a later stage leaves the earlier lines printed.

use super::PipelineError;
use super::plan::{Plan, Study, StudyMeta};
use super::results::{STUDY_FILE, read_results};
use super::site::{Assessment, Site, assess};
use super::sweep::{Event, Failure, Shard, SweepSummary, simulate};
use crate::quantity::Quantity;
use crate::reduce::{Tables, reduce_with_traces};
use crate::report::ReportSummary;
use polars::prelude::PolarsError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a stage reports as it goes.
#[derive(Clone, Copy, Debug)]
pub enum Stage<'a> {
    /// Stage 1 is done: the study expanded into its cases.
    Planned {
        /// The plan.
        plan: &'a Plan,
        /// Wall time of the planning, s.
        wall_time_s: f64,
    },
    /// Stage 2, as it goes: the sweep started, or a case finished.
    Case(&'a Event<'a>),
    /// Stage 2 is done.
    Simulated {
        /// What the sweep ran.
        summary: &'a SweepSummary,
        /// The results folder.
        out: &'a Path,
    },
    /// Stage 3 is done.
    Reduced(&'a Reduced),
    /// Stage 4 is done.
    Reported(&'a Reported),
}

/// The callback a stage reports through (called from the sweep's threads).
pub type OnStage<'f> = &'f (dyn Fn(&Stage<'_>) + Sync);

/// Stage 3's outcome: the tables, written with their `study.json`.
#[derive(Clone, Debug)]
pub struct Reduced {
    /// The tables.
    pub tables: Tables,
    /// The study, as `study.json` in the results and tables folders.
    pub meta: StudyMeta,
    /// The tables folder.
    pub out: PathBuf,
    /// Result files read.
    pub files: usize,
    /// Results folders read (the shards of the study).
    pub folders: usize,
    /// Cases by status (`ok`, `error`, `missing`).
    pub statuses: BTreeMap<String, usize>,
    /// The increases of the voided cases, one row per case.
    pub increases: Vec<Increases>,
    /// Wall time of the reduction (reading, reducing, writing), s.
    pub wall_time_s: f64,
}

impl Reduced {
    /// True when every case of the study finished ok (none failed, none
    /// missing).
    pub fn all_ok(&self) -> bool {
        self.statuses.keys().all(|s| s == "ok")
            && self.statuses.values().sum::<usize>() == self.tables.cases.height()
    }

    /// True when the study has cases and not one of them finished ok: no
    /// result to judge, an error (exit 2), not a verdict.
    pub fn none_ok(&self) -> bool {
        self.statuses.values().sum::<usize>() > 0 && !self.statuses.contains_key("ok")
    }

    /// What a study none of whose cases finished says: the counts by
    /// status, and the first case that failed (in case-list order) with
    /// its message.
    pub fn none_ok_message(&self) -> String {
        let counts: Vec<String> = self
            .statuses
            .iter()
            .map(|(s, n)| format!("{s}: {n}"))
            .collect();
        let n: usize = self.statuses.values().sum();
        let all = if self.statuses.keys().all(|s| s == "error") {
            format!("all {n} cases failed")
        } else {
            format!("all {n} cases failed or have no result")
        };
        let first = first_failed_case(&self.tables.cases)
            .map_or(String::new(), |f| format!("; the first, {f}"));
        format!(
            "no case of the study finished ({}): {all}{first}; there is nothing to judge; see the cases table in {}",
            counts.join(", "),
            self.out.display()
        )
    }
}

/// The first case of a reduced case table (in case-list order) that did
/// not finish ok, as `` `name` (id): error ``; `None` when every case did.
pub fn first_failed_case(cases: &polars::prelude::DataFrame) -> Option<String> {
    use crate::table::strs;
    let (status, names, ids, errors) = (
        strs(cases, "status").ok()?,
        strs(cases, "case_name").ok()?,
        strs(cases, "case_id").ok()?,
        strs(cases, "error").ok()?,
    );
    let i = (0..cases.height()).find(|&i| status[i].as_deref() != Some("ok"))?;
    Some(format!(
        "`{}` ({}): {}",
        names[i].as_deref().unwrap_or_default(),
        ids[i].as_deref().unwrap_or_default(),
        errors[i].as_deref().unwrap_or("no result file")
    ))
}

/// One voided case's maxima and their increases against its nominal twin.
#[derive(Clone, Debug, PartialEq)]
pub struct Increases {
    /// The case's name.
    pub case_name: String,
    /// Per quantity of [`Quantity::SIMULATED`], in that order: the maximum
    /// and its increase, %, when the case has a row for it.
    pub values: Vec<Option<Increase>>,
}

/// A maximum and its increase, % (either may be missing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Increase {
    /// The maximum, in the quantity's table unit.
    pub value: Option<f64>,
    /// Its increase against the nominal twin, % (null where the nominal is
    /// below the quantity's floor).
    pub increase_pct: Option<f64>,
    /// value − nominal, in the quantity's table unit.
    pub change: Option<f64>,
}

/// Stage 4's outcome: the report written.
#[derive(Clone, Debug)]
pub struct Reported {
    /// What the report holds.
    pub summary: ReportSummary,
    /// The report folder.
    pub out: PathBuf,
    /// Wall time of the report, s.
    pub wall_time_s: f64,
    /// The first case that did not finish ok ([`first_failed_case`]).
    pub first_failure: Option<String>,
}

impl Reported {
    /// True when no case of the report finished: the report says so and
    /// judges nothing; the command is an error (exit 2), not a verdict.
    pub fn none_finished(&self) -> bool {
        self.summary.none_finished()
    }

    /// What a report none of whose cases finished says: the counts by
    /// status and the first failure.
    pub fn none_finished_message(&self) -> String {
        let counts: Vec<String> = self
            .summary
            .statuses
            .iter()
            .map(|(s, n)| format!("{s}: {n}"))
            .collect();
        format!(
            "no case of the study finished ({}){}; there is nothing to judge: the report in {} lists the failed cases and holds no verdict",
            counts.join(", "),
            self.first_failure
                .as_ref()
                .map_or(String::new(), |f| format!("; the first, {f}")),
            self.out.display()
        )
    }
}

/// Where `run_study` writes.
#[derive(Clone, Debug)]
pub struct RunPaths {
    /// The results folder (kept, so that a rerun resumes); the tables go to
    /// its `tables/`.
    pub results: PathBuf,
    /// The report folder.
    pub report: PathBuf,
}

/// The outcome of a study run end to end.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// Stage 1.
    pub plan: Plan,
    /// Stage 2.
    pub sweep: SweepSummary,
    /// Stage 3.
    pub reduced: Reduced,
    /// Stage 4.
    pub reported: Reported,
}

impl RunOutcome {
    /// True when no case failed in this run and every case of the study
    /// has its result.
    pub fn all_ok(&self) -> bool {
        self.sweep.all_ok() && self.reduced.all_ok()
    }
}

fn results_err(what: &str) -> impl Fn(PolarsError) -> PipelineError + '_ {
    move |e| PipelineError::Results(format!("{what}: {e}"))
}

/// Checks, before any case is simulated, every file a plan refers to: the
/// standard, the limits and the layouts (as the report will read them),
/// and the track, vehicle and profiles of each distinct combination of its
/// cases. A bad `limits:` is found now, not after the whole sweep.
fn check_plan_inputs(plan: &Plan) -> Result<(), PipelineError> {
    super::report_input(&plan.meta, String::new())?;
    check_case_inputs(plan)
}

/// Checks the track, vehicle and profiles of each distinct combination of
/// a plan's cases (`run`'s plan stage, and `assess` and `assess-route`
/// before their sweep).
pub(crate) fn check_case_inputs(plan: &Plan) -> Result<(), PipelineError> {
    let base = plan.meta.base_dir.as_ref().map(std::path::PathBuf::from);
    let mut seen: Vec<(&str, &str, &str, &str)> = Vec::new();
    for pc in &plan.cases {
        let c = &pc.case;
        let key = (
            c.track.as_str(),
            c.vehicle.as_str(),
            c.wheel_profile.as_str(),
            c.rail_profile.as_str(),
        );
        if !seen.contains(&key) {
            seen.push(key);
            crate::case::build::check_inputs(c, base.as_deref())?;
        }
    }
    Ok(())
}

/// An output folder `path` (`what` it is for) that exists must be a
/// folder: checked before anything runs or is written.
pub(crate) fn check_folder(path: &Path, what: &str) -> Result<(), PipelineError> {
    if path.exists() && !path.is_dir() {
        return Err(PipelineError::File(crate::fsio::FileError::new(
            path,
            std::io::Error::new(
                std::io::ErrorKind::AlreadyExists,
                format!("exists and is not a folder: give {what} a folder (--out)"),
            ),
        )));
    }
    Ok(())
}

/// Checks that the name fields of a study's `case:` and of each matrix
/// row were written as text ([`crate::config::check_names_as_written`]):
/// an unquoted `rail_profile: 60e1` is refused with the field named, not
/// run as profile `600.0`.
pub fn check_study_names(study: &Study) -> Result<(), PipelineError> {
    use crate::config::{CASE_NAME_FIELDS, check_names_as_written};
    let f = &study.file;
    check_names_as_written(&f.case, &CASE_NAME_FIELDS, &study.origin, "case")?;
    for (i, row) in f.matrix.iter().enumerate() {
        check_names_as_written(
            row,
            &CASE_NAME_FIELDS,
            &study.origin,
            &format!("matrix[{i}]"),
        )?;
    }
    Ok(())
}

/// The same for a route's `defaults` (its site fields that name a file or
/// a built-in, and its `case:`).
pub fn check_route_names(route: &super::route::Route) -> Result<(), PipelineError> {
    use crate::config::{CASE_NAME_FIELDS, check_names_as_written};
    let d = &route.file.defaults;
    let site_names = ["vehicle", "track", "standard", "limits", "layout"];
    check_names_as_written(d, &site_names, &route.origin, "defaults")?;
    if let Some(serde_yaml::Value::Mapping(case)) = d.get("case") {
        check_names_as_written(case, &CASE_NAME_FIELDS, &route.origin, "defaults.case")?;
    }
    Ok(())
}

/// Stages 1 and 2: plans `study` and runs the cases of `shard` into
/// results folder `out` (a rerun skips the finished cases).
pub fn simulate_study(
    study: &Study,
    out: &Path,
    shard: Shard,
    on_event: OnStage<'_>,
) -> Result<(Plan, SweepSummary), PipelineError> {
    let t0 = Instant::now();
    check_study_names(study)?;
    let plan = study.plan()?;
    check_plan_inputs(&plan)?;
    on_event(&Stage::Planned {
        plan: &plan,
        wall_time_s: t0.elapsed().as_secs_f64(),
    });
    let summary = simulate(&plan, out, shard, &|e| on_event(&Stage::Case(e)))?;
    on_event(&Stage::Simulated {
        summary: &summary,
        out,
    });
    Ok((plan, summary))
}

/// Stage 3: reduces the results folders `dirs` (the shards of one study)
/// into tables folder `out`, with the study's `study.json`.
pub fn reduce_dir(dirs: &[PathBuf], out: &Path) -> Result<Reduced, PipelineError> {
    let t0 = Instant::now();
    let set = read_results(dirs)?;
    let mut tables = reduce_with_traces(&set.cases, &set.results, &set.traces)?;
    tables.write(out)?;
    let json = serde_json::to_string_pretty(&set.meta)
        .map_err(|e| PipelineError::Results(format!("{STUDY_FILE}: {e}")))?;
    crate::fsio::write_bytes_atomic(&out.join(STUDY_FILE), json.as_bytes())?;
    let statuses = statuses(&tables)?;
    let wall_time_s = t0.elapsed().as_secs_f64();
    let increases = increases(&tables)?;
    Ok(Reduced {
        tables,
        meta: set.meta,
        out: out.to_path_buf(),
        files: set.files,
        folders: dirs.len(),
        statuses,
        increases,
        wall_time_s,
    })
}

/// The cases of the tables by status.
fn statuses(t: &Tables) -> Result<BTreeMap<String, usize>, PipelineError> {
    let err = results_err("the case table's status");
    let s = t
        .cases
        .column("status")
        .map_err(&err)?
        .str()
        .map_err(&err)?;
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for v in s.iter().flatten() {
        *counts.entry(v.to_string()).or_default() += 1;
    }
    Ok(counts)
}

/// The increases of the voided cases, one row per case, in table order.
fn increases(t: &Tables) -> Result<Vec<Increases>, PipelineError> {
    let err = results_err("the maxima table");
    let m = &t.maxima;
    let name = m.column("case_name").map_err(&err)?.str().map_err(&err)?;
    let voided = m.column("voided").map_err(&err)?.bool().map_err(&err)?;
    let q = m.column("quantity").map_err(&err)?.str().map_err(&err)?;
    let v = m.column("max_value").map_err(&err)?.f64().map_err(&err)?;
    let inc = m
        .column("increase_pct")
        .map_err(&err)?
        .f64()
        .map_err(&err)?;
    let change = m.column("change").map_err(&err)?.f64().map_err(&err)?;
    let mut rows: Vec<Increases> = Vec::new();
    for i in 0..m.height() {
        if voided.get(i) != Some(true) {
            continue;
        }
        let n = name.get(i).unwrap_or("").to_string();
        if rows.last().map(|r| &r.case_name) != Some(&n) {
            rows.push(Increases {
                case_name: n,
                values: vec![None; Quantity::SIMULATED.len()],
            });
        }
        if let Some(k) = Quantity::SIMULATED
            .iter()
            .position(|x| Some(x.key()) == q.get(i))
        {
            rows.last_mut().expect("pushed").values[k] = Some(Increase {
                value: v.get(i),
                increase_pct: inc.get(i),
                change: change.get(i),
            });
        }
    }
    Ok(rows)
}

/// Stage 4: the report of the tables in `tables` (and their study) into
/// folder `out`; `command` is the command line the report names.
fn write_report(
    tables: &Tables,
    meta: &StudyMeta,
    out: &Path,
    command: String,
) -> Result<Reported, PipelineError> {
    let t0 = Instant::now();
    let input = super::report_input(meta, command)?;
    let summary = crate::report::write(&input, tables, out)?;
    Ok(Reported {
        summary,
        out: out.to_path_buf(),
        wall_time_s: t0.elapsed().as_secs_f64(),
        first_failure: first_failed_case(&tables.cases),
    })
}

/// Stage 4 from a folder: `dir` is a tables folder (it holds
/// `maxima.parquet`), or a results folder whose `tables/` is used, reduced
/// first (stage 3, reported through `on_event`) when it has none. The
/// report goes to `out`; `command` is the command line it names.
pub fn report_dir(
    dir: &Path,
    out: &Path,
    command: String,
    on_event: OnStage<'_>,
) -> Result<Reported, PipelineError> {
    let tables_dir = if dir.join("maxima.parquet").is_file() {
        dir.to_path_buf()
    } else if dir.join("tables").join("maxima.parquet").is_file() {
        dir.join("tables")
    } else if dir.join(STUDY_FILE).is_file() {
        let tables = dir.join("tables");
        let reduced = reduce_dir(&[dir.to_path_buf()], &tables)?;
        on_event(&Stage::Reduced(&reduced));
        tables
    } else {
        return Err(PipelineError::Results(format!(
            "{}: neither a tables folder (maxima.parquet) nor a results folder (study.json); run `voidtrack simulate STUDY.yaml --out DIR` and `voidtrack reduce DIR` first",
            dir.display()
        )));
    };
    let tables = Tables::read(&tables_dir)?;
    let meta_path = tables_dir.join(STUDY_FILE);
    let reading = |e: &dyn std::fmt::Display| {
        PipelineError::Results(format!("reading {}: {e}", meta_path.display()))
    };
    let text = std::fs::read_to_string(&meta_path).map_err(|e| reading(&e))?;
    let meta: StudyMeta = serde_json::from_str(&text).map_err(|e| reading(&e))?;
    let reported = write_report(&tables, &meta, out, command)?;
    on_event(&Stage::Reported(&reported));
    Ok(reported)
}

/// The four stages: plans and runs `study` into `paths.results` (resuming
/// a rerun), reduces it into its `tables/` and writes the report into
/// `paths.report`; `command` is the command line the report names.
pub fn run_study(
    study: &Study,
    paths: &RunPaths,
    command: String,
    on_event: OnStage<'_>,
) -> Result<RunOutcome, PipelineError> {
    // The report folder is checked before the run, not after it.
    check_folder(&paths.report, "the report")?;
    let (plan, sweep) = simulate_study(study, &paths.results, Shard::ALL, on_event)?;
    let reduced = reduce_dir(
        std::slice::from_ref(&paths.results),
        &paths.results.join("tables"),
    )?;
    on_event(&Stage::Reduced(&reduced));
    let reported = write_report(&reduced.tables, &reduced.meta, &paths.report, command)?;
    on_event(&Stage::Reported(&reported));
    Ok(RunOutcome {
        plan,
        sweep,
        reduced,
        reported,
    })
}

/// Assesses `site` ([`assess`]), its cases run into results folder `keep`
/// (a rerun resumes), or into a temporary folder removed afterwards. A
/// site none of whose cases finished is an error, not an assessment: with
/// no simulated result, "repair before traffic" would be a verdict drawn
/// from failed runs.
pub fn assess_site(
    site: &Site,
    keep: Option<&Path>,
    on_event: OnStage<'_>,
) -> Result<Assessment, PipelineError> {
    check_site_fields(site)?;
    let tally = Tally::default();
    let on_case = |e: &Event<'_>| {
        tally.see(e);
        on_event(&Stage::Case(e))
    };
    let assessment = match keep {
        Some(out) => assess(site, out, &on_case),
        None => {
            let out = std::env::temp_dir().join(format!(
                "voidtrack-assess-{}-{}",
                std::process::id(),
                site.file.site
            ));
            let result = assess(site, &out, &on_case);
            let _ = std::fs::remove_dir_all(&out);
            result
        }
    }?;
    let sweep = tally.summary();
    if sweep.none_finished() {
        return Err(PipelineError::Results(format!(
            "{} ({}); `voidtrack check` judges its layout against the standard without simulating",
            sweep.none_finished_message(&format!("the site {}", site.file.site)),
            site.origin
        )));
    }
    Ok(assessment)
}

/// Why a route judged none of its sites, when it did not: no site could
/// be assessed (each has bad readings or inputs: the first is named), or
/// not one case of the sweep finished. Either is an error (exit 2), not a
/// verdict; `None` when some site was judged from finished cases.
pub fn route_judged_nothing(o: &super::route::RouteOutcome) -> Option<String> {
    let j = &o.json;
    if o.sweep.none_finished() {
        return Some(format!(
            "{}; the route table in {} gives each site's failure as its reason, not a verdict to act on",
            o.sweep
                .none_finished_message(&format!("the route {}", j.route)),
            o.out.display()
        ));
    }
    (j.sites_read > 0 && j.assessed == 0).then(|| {
        let first = j.not_assessed.first().map_or(String::new(), |n| {
            format!("; the first, {}: {}", n.site, n.reason)
        });
        format!(
            "no site of the route {} could be assessed: all {} sites have bad readings or inputs, or no finished case{first}; there is nothing to judge (the route table in {} lists each site's reason)",
            j.route,
            j.sites_read,
            o.out.display()
        )
    })
}

/// The site fields that are refused later without the site file's name
/// unless checked here: the name fields of its `case:` as written
/// ([`crate::config::check_names_as_written`]), and its `gap` (of each V of
/// an S/V layout) in the range the study it becomes has for it (above 0,
/// at most 100 mm): a 300 mm gap was refused by the standard as "void gap
/// must be 0 to 100 mm", naming neither the file nor the field.
fn check_site_fields(site: &Site) -> Result<(), PipelineError> {
    crate::config::check_names_as_written(
        &site.file.case,
        &crate::config::CASE_NAME_FIELDS,
        &site.origin,
        "case",
    )?;
    if let Some(g) = site.file.gap
        && !(g.0 > 0.0 && crate::ranges::GAP.contains(g.0))
    {
        return Err(crate::config::ConfigError::new(
            &site.origin,
            "gap",
            format!(
                "must be > 0 mm and at most 100 mm; got {}",
                crate::ranges::shown(g.mm(), "mm")
            ),
        )
        .into());
    }
    Ok(())
}

/// A sweep's outcome gathered from its events, for a caller the sweep's
/// [`SweepSummary`] does not reach.
#[derive(Default)]
struct Tally(std::sync::Mutex<Tallied>);

/// Cases in the shard, skipped as finished, and the failures with their
/// case-list index.
type Tallied = (usize, usize, Vec<(usize, Failure)>);

impl Tally {
    fn see(&self, e: &Event<'_>) {
        let mut t = self.0.lock().unwrap_or_else(|p| p.into_inner());
        match e {
            Event::Start {
                in_shard, skipped, ..
            } => {
                t.0 = *in_shard;
                t.1 = *skipped;
            }
            Event::Done {
                case,
                error: Some(m),
                ..
            } => t.2.push((
                case.index,
                Failure {
                    id: case.id.clone(),
                    name: case.name.clone(),
                    message: m.to_string(),
                },
            )),
            Event::Done { .. } => {}
        }
    }

    fn summary(self) -> SweepSummary {
        let (in_shard, skipped, mut failures) =
            self.0.into_inner().unwrap_or_else(|p| p.into_inner());
        failures.sort_by_key(|f| f.0);
        SweepSummary {
            total: in_shard,
            in_shard,
            skipped,
            ran: in_shard - skipped,
            failures: failures.into_iter().map(|f| f.1).collect(),
            wall_time_s: 0.0,
        }
    }
}
