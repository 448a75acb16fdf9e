//! `voidtrack assess-route`: every inspected site of a route, in one sweep.
//!
//! ```yaml
//! route: up-main                 # a name (letters, digits, -, _)
//! title: ...                     # optional
//! sites: sites.csv               # the sites CSV (columns: input::SITE_COLUMNS)
//! readings: readings.csv         # the readings CSV (site,sleeper,position_m,gap_mm[,status])
//! # or instead of the two CSVs:
//! # sites_dir: sites/            # a folder of site YAML files (`voidtrack assess`'s)
//! defaults:                      # any site field, where a site's cell is empty
//!   vehicle: class91
//!   ballast_stiffness: 60 kN/mm
//!   case: {elements_per_bay: 8}  # the site files' `case:` (all sites)
//! max_gap: 50 mm                 # the largest gap a reading may give (default 50 mm, an assumption)
//! ```
//!
//! Paths are relative to the route file.
//!
//! What it does:
//! 1. each row of the sites CSV with the site's readings becomes a site file
//!    and its measured-layout CSV in `OUT/sites/` (`NAME.yaml`,
//!    `NAME-voids.csv`): `voidtrack assess OUT/sites/NAME.yaml` assesses that
//!    site alone, with the same numbers. A site whose row or readings are
//!    bad ([`input`]) is *not assessed*, with the reason; the others go on.
//!    The files the rows name (standard, limits, track, vehicle; and those
//!    of a `sites_dir`'s site files) are read first, before anything is
//!    written: a missing or bad one is the route's error (exit 2) naming
//!    the route file, the row's site and the column;
//! 2. every site's cases are planned as `assess` plans them
//!    ([`super::site::plan_site`]) and merged into one plan: case ids are
//!    the hash of the case's content alone ([`super::plan`]), so a case that
//!    several sites share (the same nominal twin: vehicle, track,
//!    stiffness, speed, curve; or the same measured gaps) is planned, run
//!    and stored once;
//! 3. the one plan runs as a sweep into `OUT/results/` (parallel, resumable,
//!    shardable: `--shard K/N` runs one slice and stops there, for a batch
//!    array; a run without it skips what the shards finished);
//! 4. the results are reduced once and each site is assessed from the
//!    tables by the same code as `assess` ([`super::site::SitePlan::assess`]);
//! 5. the sites are ranked by urgency ([`urgency_order`]) and written:
//!    `OUT/route.parquet` and `OUT/route.csv` (the route table),
//!    `OUT/route.json` (what `--json` prints), `OUT/report/`
//!    ([`crate::report::route`]).
//!
//! In `route.json` each entry of `sites` is the object `assess --json`
//! prints for the site, plus its `urgency`; its `cases_run` counts the
//! site's cases this sweep ran (a shared case counts for every site that
//! uses it), and `simulation_wall_time_s` is the sum of their wall times.

pub mod input;
mod table;

pub use table::{governing, route_table, urgency_order};

use super::PipelineError;
use super::plan::{Plan, hex};
use super::results::{Prior, prior_result, read_results};
use super::site::{Assessment, Site, SitePlan, plan_site};
use super::stages::{OnStage, Stage};
use super::sweep::{Shard, SweepSummary, simulate};
use crate::config::{ConfigError, check_name, excerpt, parse_yaml};
use crate::reduce::reduce;
use crate::report::route::{ActionSite, RouteReport, RouteRow, RouteVerdict};
use crate::units::Length;
use input::{DEFAULT_MAX_GAP_MM, SiteReadings, SiteRow, read_readings, read_sites};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The route file as written.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RouteFile {
    /// Short name.
    pub route: String,
    /// One line.
    #[serde(default)]
    pub title: String,
    /// The sites CSV.
    #[serde(default)]
    pub sites: Option<String>,
    /// The readings CSV.
    #[serde(default)]
    pub readings: Option<String>,
    /// A folder of site files, instead of the two CSVs.
    #[serde(default)]
    pub sites_dir: Option<String>,
    /// Site fields used where a site's cell is empty.
    #[serde(default)]
    pub defaults: serde_yaml::Mapping,
    /// The largest gap a reading may give.
    #[serde(default)]
    pub max_gap: Option<Length>,
}

/// The site fields a route's `defaults` may give.
const DEFAULT_FIELDS: [&str; 11] = [
    "title",
    "line_speed",
    "radius",
    "cant",
    "ballast_stiffness",
    "vehicle",
    "track",
    "standard",
    "limits",
    "gap",
    "case",
];

/// True when YAML `text` is a route file (it has a top-level `route` key).
pub fn is_route(text: &str) -> bool {
    crate::config::top_level_key(text, "route")
}

/// A loaded route.
#[derive(Clone, Debug)]
pub struct Route {
    /// The file.
    pub file: RouteFile,
    /// Its path.
    pub origin: String,
    /// Its folder.
    pub base_dir: PathBuf,
    /// SHA-256 of its text.
    pub sha256: String,
}

impl Route {
    /// Reads and checks a route file.
    pub fn load(path: &Path) -> Result<Route, ConfigError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::new(&origin, ".", format!("cannot read: {e}")))?;
        Route::parse(&text, &origin, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parses and checks a route's text; `base` is its folder.
    pub fn parse(text: &str, origin: &str, base: &Path) -> Result<Route, ConfigError> {
        let file: RouteFile = parse_yaml(text, origin)?;
        let err = |p: &str, m: String| ConfigError::new(origin, p, m);
        check_name(&file.route, "route", "it names the route's results")
            .map_err(|m| err("route", m))?;
        match (&file.sites, &file.readings, &file.sites_dir) {
            (Some(_), Some(_), None) | (None, None, Some(_)) => {}
            _ => {
                return Err(err(
                    "sites",
                    "give `sites` (the sites CSV) and `readings` (the readings CSV), or `sites_dir` (a folder of site files) instead of both".into(),
                ));
            }
        }
        for k in file.defaults.keys() {
            let name = k.as_str().unwrap_or("");
            if !DEFAULT_FIELDS.contains(&name) {
                return Err(err(
                    &format!("defaults.{name}"),
                    format!("not a site field; allowed: {}", DEFAULT_FIELDS.join(", ")),
                ));
            }
        }
        if let Some(g) = file.max_gap
            && !(g.0.is_finite() && g.0 > 0.0)
        {
            return Err(err("max_gap", "must be > 0 mm".into()));
        }
        Ok(Route {
            file,
            origin: origin.to_string(),
            base_dir: base.to_path_buf(),
            sha256: hex(&Sha256::digest(text.as_bytes())),
        })
    }

    fn max_gap_mm(&self) -> f64 {
        self.file.max_gap.map_or(DEFAULT_MAX_GAP_MM, |g| g.mm())
    }

    fn path(&self, p: &str) -> PathBuf {
        self.base_dir.join(p)
    }
}

/// A site of the route as read: loaded, or not assessed with the reason.
#[derive(Clone, Debug)]
pub struct RouteSite {
    /// Its name.
    pub name: String,
    /// Place along the route, km.
    pub position_km: Option<f64>,
    /// The site and its planned cases, or why it is not assessed.
    pub state: Result<(Site, SitePlan), String>,
}

/// A route's sites planned, with the one plan of all their cases.
#[derive(Clone, Debug)]
pub struct RoutePlan {
    /// The sites, in the order read.
    pub sites: Vec<RouteSite>,
    /// Every site's cases, each once.
    pub plan: Plan,
    /// The sum of the sites' own case counts.
    pub site_cases: usize,
}

/// A site not assessed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NotAssessed {
    /// Its name.
    pub site: String,
    /// Why (file, line, column).
    pub reason: String,
}

/// An assessed site in `route.json`: `assess --json`'s object plus its rank.
#[derive(Clone, Debug, Serialize)]
pub struct RouteEntry {
    /// The assessment, as `assess` makes it.
    #[serde(flatten)]
    pub assessment: Assessment,
    /// Its rank by urgency (1: the most urgent).
    pub urgency: usize,
}

/// What `assess-route --json` prints (and `route.json` holds).
#[derive(Clone, Debug, Serialize)]
pub struct RouteJson {
    /// Route name.
    pub route: String,
    /// Title.
    pub title: String,
    /// Sites read.
    pub sites_read: usize,
    /// Sites assessed.
    pub assessed: usize,
    /// Sites not assessed, and why.
    pub not_assessed: Vec<NotAssessed>,
    /// Sites needing a restriction (or a repair).
    pub restrictions: usize,
    /// Cases of the sweep.
    pub cases: usize,
    /// The sum of the sites' own case counts (shared cases counted for each).
    pub site_cases: usize,
    /// The assessed sites, by urgency.
    pub sites: Vec<RouteEntry>,
}

/// The outcome of a route assessment.
#[derive(Clone, Debug)]
pub struct RouteOutcome {
    /// What `--json` prints.
    pub json: RouteJson,
    /// The route table, by urgency.
    pub rows: Vec<RouteRow>,
    /// The sweep.
    pub sweep: SweepSummary,
    /// The output folder.
    pub out: PathBuf,
    /// Wall time of everything after the sweep (reading, reducing,
    /// assessing, writing), s.
    pub post_wall_time_s: f64,
    /// Wall time of the reading and planning, s.
    pub plan_wall_time_s: f64,
}

impl RouteOutcome {
    /// True when some site needs a restriction or a repair, or was not
    /// assessed (its readings need attention): the exit code 1.
    pub fn needs_action(&self) -> bool {
        self.json.restrictions > 0 || !self.json.not_assessed.is_empty()
    }
}

/// The results folder of a route's sweep.
pub fn results_dir(out: &Path) -> PathBuf {
    out.join("results")
}

/// The folder of the route's generated site files.
pub fn sites_dir(out: &Path) -> PathBuf {
    out.join("sites")
}

/// A CSV cell as the YAML value a site file would hold (`0` a number,
/// `125 mph` a string); the title is always text.
fn cell_value(column: &str, text: &str) -> serde_yaml::Value {
    if column == "title" {
        return text.into();
    }
    match serde_yaml::from_str::<serde_yaml::Value>(text) {
        Ok(v @ (serde_yaml::Value::Number(_) | serde_yaml::Value::String(_))) => v,
        _ => text.into(),
    }
}

/// A site as read: its name, its place along the route (km), and the
/// loaded site or why it is not assessed.
type ReadSite = (String, Option<f64>, Result<Site, String>);

/// Reads the two CSVs: one site file per row (with its readings) in
/// `OUT/sites/`, or the reason it is not assessed.
fn read_csv_sites(route: &Route, out: &Path) -> Result<Vec<ReadSite>, PipelineError> {
    let (sites_arg, readings_arg) = (
        route.file.sites.as_deref().unwrap_or_default(),
        route.file.readings.as_deref().unwrap_or_default(),
    );
    let read = |arg: &str| -> Result<(String, String), PipelineError> {
        let p = route.path(arg);
        let text = std::fs::read_to_string(&p).map_err(|e| crate::fsio::FileError::new(&p, e))?;
        Ok((text, p.display().to_string()))
    };
    let (stext, sorigin) = read(sites_arg)?;
    let (rtext, rorigin) = read(readings_arg)?;
    let rows = read_sites(&stext, &sorigin)?;
    let (mut readings, orphans) = read_readings(&rtext, &rorigin, route.max_gap_mm())?;
    check_row_references(route, &rows, &sorigin)?;
    let dir = sites_dir(out);
    std::fs::create_dir_all(&dir).map_err(|e| crate::fsio::FileError::new(&dir, e))?;
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut sites = Vec::new();
    for row in rows {
        let name = row.site.clone();
        let here = format!("{sorigin}, line {}", row.line);
        let state = (|| -> Result<Site, String> {
            check_name(&name, "site", "it names the site's files")
                .map_err(|m| format!("{here}, column 1 (site): {m}"))?;
            if let Some(first) = seen.insert(name.clone(), row.line) {
                return Err(format!(
                    "{here}: site `{name}` again (first on line {first}): each site once"
                ));
            }
            let pos = row.position_km.clone()?;
            let _ = pos;
            let r: SiteReadings = readings
                .remove(&name)
                .ok_or_else(|| format!("{rorigin}: no readings for site `{name}` ({here})"))?;
            if let Some(e) = r.error {
                return Err(e);
            }
            let map = site_mapping(route, &row.cells, &name);
            let text = format!(
                "# Written by voidtrack assess-route from {here} and the site's {} rows of {rorigin}.\n{}",
                r.rows,
                serde_yaml::to_string(&map).expect("a mapping serialises")
            );
            // Checked first with the row as its origin, so that a bad cell
            // is named by its line and column.
            Site::parse(&text, &here, Some(dir.clone())).map_err(|e| {
                let col = row.columns.get(e.path.as_str()).copied();
                match col {
                    Some(c) => format!("{here}, column {c} ({}): {}", e.path, e.message),
                    None => e.to_string(),
                }
            })?;
            let yaml = dir.join(format!("{name}.yaml"));
            let csv = dir.join(format!("{name}-voids.csv"));
            crate::fsio::write_bytes_atomic(&csv, r.csv.as_bytes()).map_err(|e| e.to_string())?;
            crate::fsio::write_bytes_atomic(&yaml, text.as_bytes()).map_err(|e| e.to_string())?;
            Site::resolve(&yaml.display().to_string()).map_err(|e| e.to_string())
        })();
        sites.push((name, row.position_km.clone().ok().flatten(), state));
    }
    for (name, r) in readings {
        sites.push((
            name.clone(),
            None,
            Err(format!(
                "{rorigin}: {} readings for site `{name}`, which {sorigin} does not list",
                r.rows
            )),
        ));
    }
    if !orphans.is_empty() {
        let reasons: Vec<String> = orphans.into_iter().map(|(_, r)| r).collect();
        sites.push((
            "(rows without a site)".into(),
            None,
            Err(reasons.join("; ")),
        ));
    }
    Ok(sites)
}

/// The site file of a sites-CSV row: the route's defaults, the row's
/// cells over them, its readings as the layout; file arguments that name
/// a file beside the route are made absolute (the site file lives in
/// `OUT/sites/`).
fn site_mapping(
    route: &Route,
    cells: &BTreeMap<String, String>,
    name: &str,
) -> serde_yaml::Mapping {
    let mut map = serde_yaml::Mapping::new();
    map.insert("site".into(), name.into());
    for (k, v) in &route.file.defaults {
        map.insert(k.clone(), v.clone());
    }
    for (k, v) in cells {
        map.insert(k.as_str().into(), cell_value(k, v));
    }
    for key in ["vehicle", "track", "standard", "limits"] {
        if let Some(v) = map.get(key).and_then(|v| v.as_str()) {
            let p = route.path(v);
            if p.is_file()
                && let Ok(abs) = std::fs::canonicalize(&p)
            {
                map.insert(key.into(), abs.display().to_string().into());
            }
        }
    }
    // The profiles of the defaults' (or the row's) `case:` likewise.
    if let Some(serde_yaml::Value::Mapping(case)) = map.get_mut("case") {
        for key in PROFILES.map(|(k, _)| k) {
            if let Some(v) = case.get(key).and_then(|v| v.as_str()) {
                let p = route.path(v);
                if p.is_file()
                    && let Ok(abs) = std::fs::canonicalize(&p)
                {
                    case.insert(key.into(), abs.display().to_string().into());
                }
            }
        }
    }
    map.insert("layout".into(), format!("{name}-voids.csv").into());
    map
}

/// The profile fields of a site's `case:`, with their kinds.
const PROFILES: [(&str, crate::contact::ProfileKind); 2] = [
    ("wheel_profile", crate::contact::ProfileKind::Wheel),
    ("rail_profile", crate::contact::ProfileKind::Rail),
];

/// The files a site file of `sites_dir` names, resolved relative to it
/// and read before anything runs (as [`check_row_references`]), and the
/// name fields of its `case:` as written
/// ([`crate::config::check_names_as_written`]).
fn check_site_references(site: &Site) -> Result<(), PipelineError> {
    let f = &site.file;
    crate::config::check_names_as_written(
        &f.case,
        &crate::config::CASE_NAME_FIELDS,
        &site.origin,
        "case",
    )?;
    for (key, arg) in REFERENCES
        .iter()
        .zip([&f.standard, &f.limits, &f.track, &f.vehicle])
    {
        check_reference(key, arg, site.base_dir.as_deref())
            .map_err(|e| ConfigError::new(&site.origin, *key, e.to_string()))?;
    }
    Ok(())
}

/// The site files of `sites_dir`, in name order.
fn read_dir_sites(route: &Route) -> Result<Vec<ReadSite>, PipelineError> {
    let dir = route.path(route.file.sites_dir.as_deref().unwrap_or_default());
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| crate::fsio::FileError::new(&dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
        .collect();
    paths.sort();
    let mut seen: BTreeMap<String, String> = BTreeMap::new();
    let mut sites = Vec::new();
    for p in paths {
        let origin = p.display().to_string();
        let stem = p
            .file_stem()
            .map_or(String::new(), |s| s.to_string_lossy().into_owned());
        let state = Site::resolve(&origin).map_err(|e| e.to_string());
        if let Ok(site) = &state {
            check_site_references(site)?;
        }
        let name = state.as_ref().map_or(stem, |s| s.file.site.clone());
        let state = state.and_then(|s| match seen.insert(name.clone(), origin.clone()) {
            Some(first) => Err(format!("{origin}: site `{name}` again (first in {first})")),
            None => Ok(s),
        });
        sites.push((name, None, state));
    }
    Ok(sites)
}

/// The site fields that name a file (or a built-in), in the order they
/// are checked.
const REFERENCES: [&str; 4] = ["standard", "limits", "track", "vehicle"];

/// The file of site field `key` (one of [`REFERENCES`]) given as `arg`,
/// resolved relative to `base` and read as that kind of file; a
/// `load:FORCE` vehicle names no file.
fn check_reference(key: &str, arg: &str, base: Option<&Path>) -> Result<(), PipelineError> {
    use crate::case::CaseError;
    use crate::embedded::{Kind, resolve_in};
    let kind = match key {
        "standard" => Kind::Standard,
        "limits" => Kind::Limits,
        "track" => Kind::Track,
        _ if arg.starts_with("load:") => return Ok(()),
        _ => Kind::Vehicle,
    };
    let src = resolve_in(kind, arg, base)?;
    match kind {
        Kind::Standard => drop(crate::standards::Standard::load(&src)?),
        Kind::Limits => drop(crate::verdict::Limits::load(&src)?),
        Kind::Track => drop(crate::track::TrackParams::from_yaml(
            &src.text,
            &src.origin,
        )?),
        _ => drop(
            crate::vehicle::Vehicle::from_yaml(&src.text, &src.origin).map_err(CaseError::from)?,
        ),
    }
    Ok(())
}

/// The files the route's `defaults` name (standard, limits, track,
/// vehicle), resolved and read before any site is read or written: a bad
/// default is the route's error (exit 2), not every site's.
fn check_defaults(route: &Route) -> Result<(), PipelineError> {
    for key in REFERENCES {
        let Some(arg) = route.file.defaults.get(key).and_then(|v| v.as_str()) else {
            continue;
        };
        check_reference(key, arg, Some(&route.base_dir)).map_err(|e| {
            ConfigError::new(&route.origin, format!("defaults.{key}"), e.to_string())
        })?;
    }
    // The measured (or built-in) profiles of the defaults' `case:`: a file
    // beside the route, else a built-in name or a path as given.
    if let Some(serde_yaml::Value::Mapping(case)) = route.file.defaults.get("case") {
        for (key, kind) in PROFILES {
            let Some(arg) = case.get(key).and_then(|v| v.as_str()) else {
                continue;
            };
            let p = route.path(arg);
            let arg = if p.is_file() {
                p.display().to_string()
            } else {
                arg.to_string()
            };
            crate::contact::profile::resolve_profile(&arg, kind).map_err(|e| {
                ConfigError::new(&route.origin, format!("defaults.case.{key}"), e.to_string())
            })?;
        }
    }
    Ok(())
}

/// The files every row of the sites CSV names in its own cells
/// (standard, limits, track, vehicle), resolved and read before anything
/// is written: a missing or bad file is the route's error (exit 2) naming
/// the route file, the row (line and site) and the column, not a site
/// found "not assessed" after the others' sweep. Each distinct file is
/// read once.
fn check_row_references(
    route: &Route,
    rows: &[SiteRow],
    sorigin: &str,
) -> Result<(), PipelineError> {
    let mut done: HashSet<(&str, &str)> = HashSet::new();
    for row in rows {
        for key in REFERENCES {
            let Some(arg) = row.cells.get(key) else {
                continue;
            };
            if !done.insert((key, arg.as_str())) {
                continue;
            }
            check_reference(key, arg, Some(&route.base_dir)).map_err(|e| {
                let column = row.columns.get(key).copied().unwrap_or(0);
                ConfigError::new(
                    &route.origin,
                    format!("sites[{}].{key}", excerpt(&row.site)),
                    format!("{sorigin}, line {}, column {column} ({key}): {e}", row.line),
                )
            })?;
        }
    }
    Ok(())
}

/// A measured gap above the route's `max_gap` (a site file's own CSV).
fn check_gaps(route: &Route, site: &Site, sp: &SitePlan) -> Result<(), String> {
    let max = route.max_gap_mm();
    for (i, s) in sp.layout.sleepers().iter().enumerate() {
        if s.gap.mm() > max {
            return Err(format!(
                "{} (layout `{}`): sleeper {i}: gap {} mm is above the largest gap a reading may give, {max} mm (physically impossible on supported track; the route's `max_gap`)",
                site.origin,
                site.file.layout,
                s.gap.mm()
            ));
        }
    }
    Ok(())
}

/// Reads the route's sites (writing the CSV sites' files into `OUT/sites/`)
/// and plans every site's cases into one plan.
pub fn plan_route(route: &Route, out: &Path) -> Result<RoutePlan, PipelineError> {
    super::stages::check_folder(out, "the route's outputs")?;
    check_defaults(route)?;
    let read = if route.file.sites_dir.is_some() {
        read_dir_sites(route)?
    } else {
        read_csv_sites(route, out)?
    };
    let mut sites = Vec::new();
    let mut cases = Vec::new();
    let mut seen = HashSet::new();
    let mut site_cases = 0;
    let mut meta = None;
    for (name, position_km, state) in read {
        let state = state.and_then(|site| {
            let sp = plan_site(&site).map_err(|e| format!("{}: {e}", site.origin))?;
            check_gaps(route, &site, &sp)?;
            Ok((site, sp))
        });
        if let Ok((_, sp)) = &state {
            site_cases += sp.plan.cases.len();
            let m = meta.get_or_insert_with(|| sp.plan.meta.clone());
            m.layouts.extend(sp.plan.meta.layouts.iter().cloned());
            for c in &sp.plan.cases {
                if seen.insert(c.id.clone()) {
                    let mut c = c.clone();
                    c.index = cases.len();
                    cases.push(c);
                }
            }
        }
        sites.push(RouteSite {
            name,
            position_km,
            state,
        });
    }
    let mut meta = meta.unwrap_or_else(|| super::plan::StudyMeta {
        program: super::plan::PROGRAM.to_string(),
        study: String::new(),
        title: String::new(),
        description: String::new(),
        origin: String::new(),
        base_dir: None,
        study_sha256: String::new(),
        standard: crate::embedded::DEFAULT_STANDARD.into(),
        limits: crate::embedded::DEFAULT_LIMITS.into(),
        radius: "tangent".into(),
        track: crate::embedded::DEFAULT_TRACK.into(),
        sleepers: 0,
        elements_per_bay: 0,
        layouts: Vec::new(),
        cases: 0,
        traces: Vec::new(),
    });
    meta.study = route.file.route.clone();
    meta.title = route.file.title.clone();
    meta.origin = route.origin.clone();
    meta.study_sha256 = route.sha256.clone();
    meta.cases = cases.len();
    Ok(RoutePlan {
        sites,
        plan: Plan { meta, cases },
        site_cases,
    })
}

/// Stages 1 and 2 of a route: its sites read and planned, then the cases of
/// `shard` run into `OUT/results/` (a rerun skips the finished cases).
pub fn simulate_route(
    route: &Route,
    out: &Path,
    shard: Shard,
    on_event: OnStage<'_>,
) -> Result<(RoutePlan, SweepSummary), PipelineError> {
    let t0 = Instant::now();
    let rp = plan_route(route, out)?;
    on_event(&Stage::Planned {
        plan: &rp.plan,
        wall_time_s: t0.elapsed().as_secs_f64(),
    });
    let results = results_dir(out);
    let summary = simulate(&rp.plan, &results, shard, &|e| on_event(&Stage::Case(e)))?;
    on_event(&Stage::Simulated {
        summary: &summary,
        out: &results,
    });
    Ok((rp, summary))
}

/// Assesses every site of `route` into `out` (see the module docs);
/// `command` is the command line the report names.
pub fn assess_route(
    route: &Route,
    out: &Path,
    command: String,
    on_event: OnStage<'_>,
) -> Result<RouteOutcome, PipelineError> {
    let t0 = Instant::now();
    let rp = plan_route(route, out)?;
    let plan_wall_time_s = t0.elapsed().as_secs_f64();
    on_event(&Stage::Planned {
        plan: &rp.plan,
        wall_time_s: plan_wall_time_s,
    });
    let results = results_dir(out);
    // Which cases are finished before the sweep (the sites' `cases_run`).
    let before: HashSet<String> = rp
        .plan
        .cases
        .iter()
        .filter(|c| prior_result(&results, &c.id) == Prior::Current)
        .map(|c| c.id.clone())
        .collect();
    let sweep = simulate(&rp.plan, &results, Shard::ALL, &|e| {
        on_event(&Stage::Case(e))
    })?;
    on_event(&Stage::Simulated {
        summary: &sweep,
        out: &results,
    });
    let t1 = Instant::now();
    let set = read_results(std::slice::from_ref(&results))?;
    let tables = reduce(&set.cases, &set.results)?;
    let walls = case_walls(&tables.cases)?;
    let mut assessed: Vec<(Assessment, Option<f64>)> = Vec::new();
    let mut not_assessed = Vec::new();
    let mut not_assessed_pos = Vec::new();
    for s in rp.sites {
        match s.state {
            Ok((site, sp)) => {
                let ids: Vec<&str> = sp.plan.cases.iter().map(|c| c.id.as_str()).collect();
                let ran = ids.iter().filter(|id| !before.contains(**id)).count();
                let wall: f64 = ids.iter().filter_map(|id| walls.get(*id)).sum();
                let n_cases = ids.len();
                let a = sp.assess(&site, &tables, ran, wall)?;
                // A site none of whose cases finished is not judged: its
                // failures are no verdict ("repair" would be one).
                let failed = a.speeds.iter().all(|c| !c.errors.is_empty());
                match a.speeds.iter().find_map(|c| c.errors.first()) {
                    Some(first) if failed => {
                        not_assessed_pos.push(s.position_km);
                        not_assessed.push(NotAssessed {
                            site: s.name,
                            reason: format!(
                                "none of its {n_cases} cases finished: the first failed with: {first}"
                            ),
                        });
                    }
                    _ => assessed.push((a, s.position_km)),
                }
            }
            Err(reason) => {
                not_assessed_pos.push(s.position_km);
                not_assessed.push(NotAssessed {
                    site: s.name,
                    reason,
                });
            }
        }
    }
    let rows = route_table(&assessed, &not_assessed, &not_assessed_pos);
    let rank: BTreeMap<&str, usize> = rows.iter().map(|r| (r.site.as_str(), r.urgency)).collect();
    let mut entries: Vec<RouteEntry> = assessed
        .iter()
        .map(|(a, _)| RouteEntry {
            urgency: rank[a.site.as_str()],
            assessment: a.clone(),
        })
        .collect();
    entries.sort_by_key(|e| e.urgency);
    let json = RouteJson {
        route: route.file.route.clone(),
        title: route.file.title.clone(),
        sites_read: assessed.len() + not_assessed.len(),
        assessed: assessed.len(),
        restrictions: rows.iter().filter(|r| r.verdict.needs_action()).count(),
        not_assessed,
        cases: rp.plan.cases.len(),
        site_cases: rp.site_cases,
        sites: entries,
    };
    write_outputs(route, out, &json, &rows, command)?;
    Ok(RouteOutcome {
        json,
        rows,
        sweep,
        out: out.to_path_buf(),
        post_wall_time_s: t1.elapsed().as_secs_f64(),
        plan_wall_time_s,
    })
}

/// Each case's wall time, s, from the reduced case table.
fn case_walls(cases: &polars::prelude::DataFrame) -> Result<BTreeMap<String, f64>, PipelineError> {
    let err = |e: polars::prelude::PolarsError| {
        PipelineError::Results(format!("the case table's wall times: {e}"))
    };
    let ids = crate::table::strs(cases, "case_id").map_err(err)?;
    let walls = crate::table::f64s(cases, "wall_time_s").map_err(err)?;
    Ok(ids
        .into_iter()
        .zip(walls)
        .filter_map(|(i, w)| Some((i?, w.unwrap_or(0.0))))
        .collect())
}

/// The route table, `route.json` and the report.
fn write_outputs(
    route: &Route,
    out: &Path,
    json: &RouteJson,
    rows: &[RouteRow],
    command: String,
) -> Result<(), PipelineError> {
    let mut df =
        table::frame(rows).map_err(|e| PipelineError::Results(format!("the route table: {e}")))?;
    crate::table::write_parquet(&out.join("route.parquet"), &mut df)?;
    crate::table::write_csv(&out.join("route.csv"), &mut df)?;
    let text = serde_json::to_string_pretty(json)
        .map_err(|e| PipelineError::Results(format!("route.json: {e}")))?;
    crate::fsio::write_bytes_atomic(&out.join("route.json"), text.as_bytes())?;
    let actions = rows
        .iter()
        .filter(|r| r.verdict.needs_action())
        .filter_map(|r| {
            let e = json.sites.iter().find(|e| e.assessment.site == r.site)?;
            Some(ActionSite {
                row: r.clone(),
                recommendation: e.assessment.recommendation.clone(),
                reasons: e.assessment.reasons.clone(),
                speeds: e.assessment.speeds.clone(),
            })
        })
        .collect();
    let report = RouteReport {
        route: route.file.route.clone(),
        title: if route.file.title.is_empty() {
            format!("Route {}", route.file.route)
        } else {
            route.file.title.clone()
        },
        origin: route.origin.clone(),
        command,
        sites_read: json.sites_read,
        rows: rows.to_vec(),
        actions,
        cases: json.cases,
        site_cases: json.site_cases,
    };
    crate::report::route::write(&report, &out.join("report"))?;
    Ok(())
}

/// The verdict of an assessment.
pub fn verdict_of(a: &Assessment) -> RouteVerdict {
    match (a.fine_at_line_speed, a.recommended_speed_mph) {
        (true, _) => RouteVerdict::Fine,
        (false, Some(_)) => RouteVerdict::Restrict,
        (false, None) => RouteVerdict::Repair,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The profiles of a route's default `case:` are read before anything
    /// runs (a bad one is the route's error naming `defaults.case.*`), and
    /// a profile file beside the route is given to the site files (which
    /// live in `OUT/sites/`) as an absolute path.
    #[test]
    fn a_routes_default_profiles_are_checked_and_made_absolute() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let text = |wheel: &str| {
            format!(
                "route: r\nsites: s.csv\nreadings: r.csv\ndefaults:\n  vehicle: class91\n  case: {{wheel_profile: {wheel}, rail_profile: uic60}}\n"
            )
        };
        let bad = Route::parse(&text("no-such-wheel"), "r.yaml", d).unwrap();
        let e = check_defaults(&bad).unwrap_err().to_string();
        assert!(
            e.contains("r.yaml")
                && e.contains("defaults.case.wheel_profile")
                && e.contains("no-such-wheel"),
            "{e}"
        );
        let good = Route::parse(&text("s1002"), "r.yaml", d).unwrap();
        check_defaults(&good).unwrap();
        std::fs::write(d.join("worn.csv"), "y,z\n").unwrap();
        let rel = Route::parse(&text("worn.csv"), "r.yaml", d).unwrap();
        let map = site_mapping(&rel, &BTreeMap::new(), "s1");
        let case = map.get("case").and_then(|c| c.as_mapping()).unwrap();
        let wheel = case.get("wheel_profile").and_then(|v| v.as_str()).unwrap();
        assert!(
            Path::new(wheel).is_absolute() && wheel.ends_with("worn.csv"),
            "{wheel}"
        );
        assert_eq!(
            case.get("rail_profile").and_then(|v| v.as_str()),
            Some("uic60")
        );
    }

    #[test]
    fn route_files_need_either_the_two_csvs_or_a_folder() {
        let ok = "route: r\nsites: s.csv\nreadings: r.csv\ndefaults: {vehicle: class91}\n";
        assert!(is_route(ok));
        Route::parse(ok, "r.yaml", Path::new(".")).unwrap();
        Route::parse("route: r\nsites_dir: sites\n", "r.yaml", Path::new(".")).unwrap();
        for (bad, path) in [
            ("route: r\nsites: s.csv\n", "sites"),
            (
                "route: r\nsites: s.csv\nreadings: r.csv\nsites_dir: d\n",
                "sites",
            ),
            ("route: a b\nsites_dir: d\n", "route"),
            (
                "route: r\nsites_dir: d\ndefaults: {layout: SSVSS}\n",
                "defaults.layout",
            ),
            ("route: r\nsites_dir: d\nmax_gap: 0 mm\n", "max_gap"),
        ] {
            let e = Route::parse(bad, "r.yaml", Path::new(".")).unwrap_err();
            assert_eq!(e.path, path, "{bad}: {e}");
        }
    }

    #[test]
    fn cells_read_as_a_site_file_would() {
        assert_eq!(cell_value("cant", "0"), serde_yaml::Value::from(0));
        assert_eq!(
            cell_value("line_speed", "125 mph"),
            serde_yaml::Value::from("125 mph")
        );
        assert_eq!(
            cell_value("title", "Up: 3"),
            serde_yaml::Value::from("Up: 3")
        );
        assert_eq!(
            cell_value("vehicle", "a: b"),
            serde_yaml::Value::from("a: b")
        );
    }
}
