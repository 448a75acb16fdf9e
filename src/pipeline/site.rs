//! `voidtrack assess`: one inspected site, the maintenance engineer's
//! question.
//!
//! ```yaml
//! site: up-main-12m400yd         # the key that makes a file a site; a short name
//! title: ...                     # optional
//! line_speed: 125 mph            # the permissible line speed
//! radius: tangent                # or a radius, e.g. 1200 m (selects the standard's curvature band)
//! cant: 150 mm                   # a curve's cant (required on a curve, not allowed on tangent track)
//! vehicle: class91               # built-in name or path
//! track: ballasted-60e1          # built-in name or path
//! ballast_stiffness: 60 kN/mm    # the site's ballast stiffness class (per sleeper end)
//! layout: voids.csv              # measured voids (sleeper,position_m,gap_mm[,status]) or an S/V string
//! gap: 7 mm                      # gap of each V of an S/V string (default: the standard's threshold)
//! standard: network-rail         # default network-rail
//! limits: limits                 # default: the shipped limits
//! case: {elements_per_bay: 8}    # optional: any other case-file field
//! degradation: {years: 10}       # optional: `voidtrack degrade`'s settings (crate::pipeline::degrade::setup::Section)
//! ```
//!
//! The assessment:
//! 1. compliance of the layout with the standard at the line speed;
//! 2. the candidate speeds: the line speed and the upper limits of the
//!    standard's lower speed bands (125 mph under Network Rail: 125, 100,
//!    60 mph);
//! 3. at each candidate, the simulated maxima on the voided site and on the
//!    same track without voids (the nominal twin), their increases, and the
//!    engineering limits;
//! 4. the recommended speed: the highest candidate at which the layout
//!    complies with the standard's band for that speed and no limit is
//!    exceeded on the voided track, with the reasons each faster candidate
//!    fails. None when no candidate passes (repair before traffic).
//!
//! The verdicts (the candidates, compliance and the limits at each, the
//! recommendation) are [`crate::verdict::speed`]'s, on the same checks the
//! report draws; this module plans, runs and reduces the site's cases.
//!
//! The measured stretch is placed in the middle of the flexible section
//! (its sleeper 0 at sleeper `(n − len)/2`), so that its voids lie in the
//! monitored zone; the measured gaps are simulated as they are (a sleeper
//! marked ineffective without a gap counts for the standard only).
//!
//! On tangent track the cases run the vertical solver. On a curve the radius
//! selects the standard's curvature band and the cases run the full 3D
//! vehicle through the curve with its cant (profile contact, FASTSIM): each
//! candidate speed then has its own cant deficiency, and the assessment adds
//! the lateral quantities (Y/Q against the Nadal limit, lateral wheel-rail
//! and ballast forces, rail lateral bending stress).

use super::PipelineError;
use super::plan::{LayoutSpec, Plan, Study, StudyFile, hex};
use super::results::read_results;
use super::sweep::{Event, Shard, SweepSummary, simulate};
use crate::case::MAX_CANT;
use crate::config::{ConfigError, check_name, parse_yaml, top_level_key};
use crate::embedded::{self, Kind};
use crate::quantity::increase_text;
use crate::quantity::{Quantity, trim_number};
use crate::reduce::{Tables, reduce};
use crate::standards::layout::is_pattern;
use crate::standards::{Layout, Radius, Standard};
use crate::units::{Length, Speed, Stiffness};
use crate::verdict::speed::{self, Candidate};
use crate::verdict::{Criteria, Limits};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::fmt;
use std::path::{Path, PathBuf};

/// The site file as written.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SiteFile {
    /// Short name: letters, digits, `-`, `_`.
    pub site: String,
    /// One line.
    #[serde(default)]
    pub title: String,
    /// Permissible line speed (> 0).
    pub line_speed: Speed,
    /// `tangent` or a radius.
    #[serde(default = "tangent")]
    pub radius: String,
    /// The cant of a curved site (required on a curve).
    #[serde(default)]
    pub cant: Option<Length>,
    /// Vehicle.
    pub vehicle: String,
    /// Track.
    #[serde(default = "default_track")]
    pub track: String,
    /// Vertical ballast stiffness per sleeper end (> 0).
    pub ballast_stiffness: Stiffness,
    /// A measured layout CSV (relative to the site file) or an S/V string.
    pub layout: String,
    /// Gap of each V of an S/V string (default: the standard's threshold).
    #[serde(default)]
    pub gap: Option<Length>,
    /// The sleeper standard.
    #[serde(default = "default_standard")]
    pub standard: String,
    /// The engineering limits.
    #[serde(default = "default_limits")]
    pub limits: String,
    /// Other case-file fields.
    #[serde(default)]
    pub case: serde_yaml::Mapping,
    /// The degradation loop's settings (`voidtrack degrade`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub degradation: Option<super::degrade::setup::Section>,
}

fn tangent() -> String {
    "tangent".into()
}
fn default_track() -> String {
    crate::embedded::DEFAULT_TRACK.into()
}
fn default_standard() -> String {
    crate::embedded::DEFAULT_STANDARD.into()
}
fn default_limits() -> String {
    crate::embedded::DEFAULT_LIMITS.into()
}

/// True when YAML `text` is a site file (it has a top-level `site` key).
pub fn is_site(text: &str) -> bool {
    top_level_key(text, "site")
}

/// A loaded site.
#[derive(Clone, Debug)]
pub struct Site {
    /// The file.
    pub file: SiteFile,
    /// Path or built-in repository path.
    pub origin: String,
    /// Its folder.
    pub base_dir: Option<PathBuf>,
    /// SHA-256 of its text.
    pub sha256: String,
    /// A built-in site (its layout CSV is built in too).
    pub built_in: bool,
}

/// The measured layouts of the built-in sites, so that they run without the
/// source tree (repository path, text).
const BUILT_IN_LAYOUTS: &[(&str, &str)] = &[(
    "scenarios/sites/example-voids.csv",
    include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/sites/example-voids.csv"
    )),
)];

impl Site {
    /// Resolves a path or built-in name.
    pub fn resolve(arg: &str) -> Result<Site, ConfigError> {
        let src = embedded::resolve(Kind::Site, arg)?;
        let p = Path::new(arg);
        let built_in = !p.is_file();
        let base = p.parent().filter(|_| !built_in).map(Path::to_path_buf);
        let mut site = Site::parse(&src.text, &src.origin, base)?;
        site.built_in = built_in;
        Ok(site)
    }

    /// Parses and validates a site's text.
    pub fn parse(text: &str, origin: &str, base_dir: Option<PathBuf>) -> Result<Site, ConfigError> {
        let file: SiteFile = parse_yaml(text, origin)?;
        let err = |p: &str, m: String| ConfigError::new(origin, p, m);
        check_name(&file.site, "site", "it names the site's results folder")
            .map_err(|m| err("site", m))?;
        crate::config::check_title(&file.title).map_err(|m| err("title", m))?;
        if !crate::ranges::LINE_SPEED.contains(file.line_speed.0) {
            return Err(err(
                "line_speed",
                crate::ranges::LINE_SPEED.message(&format!("{:.1} km/h", file.line_speed.0 * 3.6)),
            ));
        }
        if file.ballast_stiffness.0.is_nan() || file.ballast_stiffness.0 <= 0.0 {
            return Err(err("ballast_stiffness", "must be > 0 kN/mm".into()));
        }
        let radius = file
            .radius
            .parse::<Radius>()
            .map_err(|e| err("radius", e))?;
        match (radius, file.cant) {
            (Radius::Curve(_), None) => {
                return Err(err(
                    "cant",
                    format!(
                        "a curved site needs its cant (for example `cant: 150 mm`, 0 to {:.0} mm): its cases run the full 3D vehicle through the curve",
                        MAX_CANT.mm()
                    ),
                ));
            }
            (Radius::Tangent, Some(c)) if c.0 != 0.0 => {
                return Err(err(
                    "cant",
                    format!(
                        "{:.0} mm of cant on tangent track: give the curve's `radius`, or leave `cant` out",
                        c.mm()
                    ),
                ));
            }
            (_, Some(c)) if !(0.0..=MAX_CANT.0).contains(&c.0) => {
                return Err(err(
                    "cant",
                    format!("{:.0} mm: allowed 0 to {:.0} mm", c.mm(), MAX_CANT.mm()),
                ));
            }
            _ => {}
        }
        for key in [
            "layout",
            "voids",
            "name",
            "speed",
            "vehicle",
            "track",
            "ballast_stiffness",
            "gap",
            "radius",
            "cant",
        ] {
            if file.case.contains_key(key) {
                return Err(err(
                    &format!("case.{key}"),
                    format!("give `{key}` at the top level of the site file, not under `case:`"),
                ));
            }
        }
        Ok(Site {
            file,
            origin: origin.to_string(),
            base_dir,
            sha256: hex(&Sha256::digest(text.as_bytes())),
            built_in: false,
        })
    }

    fn base(&self) -> Option<&Path> {
        self.base_dir.as_deref()
    }

    /// The measured or written layout (`V` of a string: the site's gap, or
    /// the standard's threshold).
    pub fn layout(&self, standard: &Standard) -> Result<Layout, PipelineError> {
        let l = &self.file.layout;
        if is_pattern(l) {
            let src = crate::embedded::resolve_in(Kind::Track, &self.file.track, self.base())?;
            let spacing = crate::track::TrackParams::from_yaml(&src.text, &src.origin)?
                .sleeper
                .spacing;
            return Ok(standard.layout_from_pattern(l, spacing, self.file.gap)?);
        }
        let p = match self.base() {
            Some(b) => b.join(l),
            None => PathBuf::from(l),
        };
        if !p.is_file()
            && let Some((path, text)) = BUILT_IN_LAYOUTS.iter().find(|(path, _)| {
                self.built_in && Path::new(path).file_name() == Path::new(l).file_name()
            })
        {
            return Ok(Layout::from_csv(text, path)?);
        }
        Ok(Layout::load_csv(&p)?)
    }

    /// The study that simulates the site at `speeds`.
    fn study(
        &self,
        speeds: &[Speed],
        layout: &Layout,
        threshold: Length,
    ) -> Result<Study, ConfigError> {
        let f = &self.file;
        let mut case = f.case.clone();
        case.insert("vehicle".into(), f.vehicle.clone().into());
        case.insert("track".into(), f.track.clone().into());
        case.insert(
            "ballast_stiffness".into(),
            serde_yaml::to_value(f.ballast_stiffness).expect("a stiffness"),
        );
        case.entry("outputs".into())
            .or_insert_with(|| serde_yaml::from_str("{histories: false}").expect("yaml"));
        if let Ok(Radius::Curve(r)) = f.radius.parse::<Radius>() {
            case.insert("radius".into(), serde_yaml::to_value(r).expect("a length"));
            case.insert(
                "cant".into(),
                serde_yaml::to_value(f.cant.unwrap_or(Length(0.0))).expect("a length"),
            );
        }
        let layout = LayoutSpec {
            name: f.site.clone(),
            pattern: None,
            csv: None,
            gaps: Some(layout.sleepers().iter().map(|s| s.gap).collect()),
            generate: None,
            at: None,
        };
        let mut row = serde_yaml::Mapping::new();
        row.insert(
            "speed".into(),
            serde_yaml::Value::Sequence(
                speeds
                    .iter()
                    .map(|s| format!("{} mph", trim_number(s.mph())).into())
                    .collect(),
            ),
        );
        let gap = f.gap.unwrap_or(threshold);
        let file = StudyFile {
            study: f.site.clone(),
            title: f.title.clone(),
            description: String::new(),
            standard: f.standard.clone(),
            limits: f.limits.clone(),
            radius: f.radius.clone(),
            case,
            gap,
            layouts: vec![layout],
            matrix: vec![row],
            nominal_twins: true,
            traces: Vec::new(),
            degradation: None,
            max_cases: super::plan::file::DEFAULT_MAX_CASES,
        };
        let text = serde_yaml::to_string(&file).expect("a study serialises");
        let mut s = Study::parse(&text, &self.origin, self.base_dir.clone())?;
        s.sha256 = self.sha256.clone();
        Ok(s)
    }
}

pub use crate::verdict::speed::{SiteLimit, SiteMaximum, SpeedCheck};

/// The assessment of a site.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Assessment {
    /// Site name.
    pub site: String,
    /// Title.
    pub title: String,
    /// The site file.
    pub origin: String,
    /// Line speed, mph.
    pub line_speed_mph: f64,
    /// Line speed, km/h.
    pub line_speed_kmh: f64,
    /// `tangent` or the radius.
    pub radius: String,
    /// The cant, mm (0 on tangent track).
    pub cant_mm: f64,
    /// The standard's name.
    pub standard: String,
    /// The limits file.
    pub limits: String,
    /// Vehicle.
    pub vehicle: String,
    /// Ballast stiffness, kN/mm.
    pub ballast_stiffness_kn_per_mm: f64,
    /// Sleepers of the inspected stretch.
    pub sleepers: usize,
    /// Ineffective sleepers (index in the stretch).
    pub ineffective: Vec<usize>,
    /// Measured gaps, mm.
    pub gaps_mm: Vec<f64>,
    /// The flexible-section sleeper of the stretch's sleeper 0.
    pub placed_at: usize,
    /// The candidate speeds, fastest first (the line speed first).
    pub speeds: Vec<SpeedCheck>,
    /// Fine at the line speed.
    pub fine_at_line_speed: bool,
    /// The recommended speed, mph (`None`: no candidate passes).
    pub recommended_speed_mph: Option<f64>,
    /// The recommended speed, km/h.
    pub recommended_speed_kmh: Option<f64>,
    /// The recommendation in words.
    pub recommendation: String,
    /// Why each faster candidate fails.
    pub reasons: Vec<String>,
    /// Cases run now / skipped as finished.
    pub cases_run: usize,
    /// Wall time of the simulations, s.
    pub simulation_wall_time_s: f64,
    /// When a traffic is given (`assess --traffic`): the degradation loop's
    /// first restriction at the line speed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_to_next_restriction: Option<super::degrade::NextRestriction>,
}

/// A site's cases planned: what its assessment needs before and after the
/// simulations. [`assess`] runs one site's plan alone; a route
/// ([`super::route`]) runs the plans of all its sites in one sweep and
/// assesses each site from the same tables with [`SitePlan::assess`].
#[derive(Clone, Debug)]
pub struct SitePlan {
    /// The standard, radius and limits the site is judged by.
    pub criteria: Criteria,
    /// The measured or written layout.
    pub layout: Layout,
    /// The candidate speeds, fastest first (the line speed first).
    pub speeds: Vec<Speed>,
    /// The site's cases: the voided site and its nominal twin at each speed.
    pub plan: Plan,
}

/// Plans `site`'s cases (compliance needs none; the candidates need the
/// voided case and its twin at each speed).
pub fn plan_site(site: &Site) -> Result<SitePlan, PipelineError> {
    let f = &site.file;
    let standard = Standard::load(&crate::embedded::resolve_in(
        Kind::Standard,
        &f.standard,
        site.base(),
    )?)?;
    let limits = Limits::resolve(&f.limits, site.base())?;
    let radius: Radius = f
        .radius
        .parse()
        .map_err(|e| ConfigError::new(&site.origin, "radius", e))?;
    let layout = site.layout(&standard)?;
    let speeds = speed::candidates(&standard, &layout, f.line_speed, radius)?;
    let study = site.study(&speeds, &layout, standard.ineffective.void_gap)?;
    let plan = study.plan()?;
    // The vehicle, track and profiles before any case runs.
    super::stages::check_case_inputs(&plan)?;
    Ok(SitePlan {
        criteria: Criteria {
            standard,
            radius,
            limits,
        },
        layout,
        speeds,
        plan,
    })
}

/// Assesses `site`, running its cases into results folder `out`.
pub fn assess(
    site: &Site,
    out: &Path,
    on_event: &(dyn Fn(&Event<'_>) + Sync),
) -> Result<Assessment, PipelineError> {
    super::stages::check_folder(out, "the results")?;
    let sp = plan_site(site)?;
    let summary: SweepSummary = simulate(&sp.plan, out, Shard::ALL, on_event)?;
    let set = read_results(&[out.to_path_buf()])?;
    let tables = reduce(&set.cases, &set.results)?;
    sp.assess(site, &tables, summary.ran, summary.wall_time_s)
}

impl SitePlan {
    /// The assessment of `site` (the site this plan was made from) from
    /// `tables`, reduced from results that hold its cases (and perhaps
    /// others'); `cases_run` and `wall_time_s` say what the sweep did.
    pub fn assess(
        self,
        site: &Site,
        tables: &Tables,
        cases_run: usize,
        wall_time_s: f64,
    ) -> Result<Assessment, PipelineError> {
        let f = &site.file;
        let SitePlan {
            criteria,
            layout,
            speeds,
            plan,
        } = self;
        let n_section = plan.cases.first().map_or(0, |c| c.layout.len());
        let placed_at = n_section.saturating_sub(layout.len()) / 2;
        let flags = layout.ineffective(criteria.standard.ineffective.void_gap);
        // The voided case at each speed and its twin.
        let candidates: Vec<Candidate> = speeds
            .iter()
            .map(|v| {
                let id = plan
                    .cases
                    .iter()
                    .filter(|c| c.voided)
                    .find(|c| (c.speed_kmh - v.kmh()).abs() < 1e-4)
                    .map(|c| c.id.clone())
                    .unwrap_or_default();
                let planned = plan.cases.iter().find(|c| c.id == id);
                Candidate {
                    speed: *v,
                    nominal_id: planned.and_then(|c| c.nominal_id.clone()),
                    cant_deficiency_mm: planned.map_or(0.0, |c| c.cant_deficiency_mm),
                    case_id: id,
                }
            })
            .collect();
        let checks = speed::check_speeds(
            &criteria,
            &layout,
            &candidates,
            &tables.cases,
            &tables.maxima,
        )?;
        let r = speed::recommend(f.line_speed, &checks);
        Ok(Assessment {
            site: f.site.clone(),
            title: f.title.clone(),
            origin: site.origin.clone(),
            line_speed_mph: f.line_speed.mph(),
            line_speed_kmh: f.line_speed.kmh(),
            radius: f.radius.clone(),
            cant_mm: f.cant.map_or(0.0, |c| c.mm()),
            standard: criteria.standard.name.clone(),
            limits: criteria.limits.origin.clone(),
            vehicle: f.vehicle.clone(),
            ballast_stiffness_kn_per_mm: f.ballast_stiffness.0 * 1e-6,
            sleepers: layout.len(),
            ineffective: (0..flags.len()).filter(|&i| flags[i]).collect(),
            gaps_mm: layout.sleepers().iter().map(|s| s.gap.mm()).collect(),
            placed_at,
            fine_at_line_speed: r.fine_at_line_speed,
            recommended_speed_mph: r.speed_mph,
            recommended_speed_kmh: r.speed_kmh,
            recommendation: r.text,
            reasons: r.reasons,
            speeds: checks,
            cases_run,
            simulation_wall_time_s: wall_time_s,
            time_to_next_restriction: None,
        })
    }
}

impl fmt::Display for Assessment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write_header(f)?;
        writeln!(f)?;
        self.write_speeds(f)?;
        writeln!(f)?;
        writeln!(f, "recommendation: {}", self.recommendation)?;
        for r in &self.reasons {
            writeln!(f, "  {r}")?;
        }
        if let Some(t) = &self.time_to_next_restriction {
            writeln!(f, "{t}")?;
        }
        Ok(())
    }
}

impl Assessment {
    /// The site, its layout, the criteria and the runs, one line each.
    fn write_header(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "site {}{} ({})",
            self.site,
            if self.title.is_empty() {
                String::new()
            } else {
                format!(": {}", self.title)
            },
            self.origin
        )?;
        let voids: Vec<String> = self
            .gaps_mm
            .iter()
            .enumerate()
            .filter(|(_, g)| **g > 0.0)
            .map(|(i, g)| format!("{i} ({g:.1} mm)"))
            .collect();
        writeln!(
            f,
            "layout: {} sleepers (placed from sleeper {} of the flexible section); voids at {}; ineffective: {}",
            self.sleepers,
            self.placed_at,
            if voids.is_empty() {
                "none".into()
            } else {
                voids.join(", ")
            },
            if self.ineffective.is_empty() {
                "none".into()
            } else {
                crate::standards::check::ranges(&self.ineffective)
            }
        )?;
        let curve = self.radius != "tangent";
        writeln!(
            f,
            "{} at {:.0} mph ({:.0} km/h), {}, {} on {} kN/mm ballast, limits {}",
            self.standard,
            self.line_speed_mph,
            self.line_speed_kmh,
            if curve {
                format!(
                    "{} curve with {} mm cant (full 3D runs)",
                    self.radius,
                    trim_number(self.cant_mm)
                )
            } else {
                self.radius.clone()
            },
            self.vehicle,
            trim_number(self.ballast_stiffness_kn_per_mm),
            self.limits
        )?;
        writeln!(
            f,
            "{} cases simulated in {:.1} s (voided site and its nominal twin at each speed)",
            self.cases_run, self.simulation_wall_time_s
        )?;
        Ok(())
    }

    /// The quantities in the table of speeds: the vertical ones, and on a
    /// curve those lateral ones the engineer reads first.
    fn shown(&self) -> Vec<Quantity> {
        Quantity::SIMULATED
            .into_iter()
            .chain(
                [
                    Quantity::DerailmentQuotient,
                    Quantity::LateralForce,
                    Quantity::LateralBallastForce,
                    Quantity::RailLateralStress,
                ]
                .into_iter()
                .filter(|m| {
                    self.speeds
                        .iter()
                        .any(|c| c.maxima.iter().any(|x| x.quantity == *m))
                }),
            )
            .collect()
    }

    /// The table of the candidate speeds.
    fn write_speeds(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let curve = self.radius != "tangent";
        let shown = self.shown();
        let headers: Vec<String> = shown
            .iter()
            .map(|m| format!("{} ({})", m.label(), m.unit()))
            .collect();
        let widths: Vec<usize> = headers.iter().map(|h| h.chars().count().max(16)).collect();
        write!(f, "{:<16} {:<22}", "speed", "standard")?;
        for (h, w) in headers.iter().zip(&widths) {
            write!(f, " {h:>w$}")?;
        }
        writeln!(f, "  limits")?;
        for c in &self.speeds {
            write!(
                f,
                "{:<16} {:<22}",
                if curve {
                    format!("{:.0} mph D {:.0}", c.speed_mph, c.cant_deficiency_mm)
                } else {
                    format!("{:.0} mph", c.speed_mph)
                },
                format!(
                    "{} {}",
                    if c.complies { "complies" } else { "BREAKS" },
                    c.speed_band
                )
            )?;
            for (m, w) in shown.iter().zip(&widths) {
                let cell = c
                    .maxima
                    .iter()
                    .find(|x| x.quantity == *m)
                    .map(|x| {
                        let d = m.digits();
                        format!(
                            "{} ({})",
                            x.value.map_or("–".into(), |v| format!("{v:.d$}")),
                            increase_text(*m, x.increase_pct, x.change)
                        )
                    })
                    .unwrap_or_else(|| "–".into());
                write!(f, " {cell:>w$}")?;
            }
            let failed: Vec<&str> = c
                .limits
                .iter()
                .filter(|l| !l.pass)
                .map(|l| l.id.as_str())
                .collect();
            writeln!(
                f,
                "  {}",
                if !c.errors.is_empty() {
                    "case failed".to_string()
                } else if failed.is_empty() {
                    "all pass".to_string()
                } else {
                    format!("EXCEEDED: {}", failed.join(", "))
                }
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_site_reads_its_built_in_measurements() {
        let s = Site::resolve("example-site").unwrap();
        assert!(s.built_in);
        let standard = Standard::resolve("network-rail").unwrap();
        let l = s.layout(&standard).unwrap();
        assert_eq!(l.len(), 30);
        let flags = l.ineffective(standard.ineffective.void_gap);
        let ineffective: Vec<usize> = (0..30).filter(|&i| flags[i]).collect();
        assert_eq!(
            ineffective,
            [10, 13, 19],
            "two gaps of 7 mm or more and one marked"
        );
    }

    #[test]
    fn sites_parse_and_bad_fields_are_named() {
        let ok = "site: s\nline_speed: 125 mph\nvehicle: class91\nballast_stiffness: 60 kN/mm\nlayout: SSVSS\n";
        let s = Site::parse(ok, "s.yaml", None).unwrap();
        assert!(is_site(ok));
        assert!(!super::super::plan::is_study(ok));
        let standard = Standard::resolve("network-rail").unwrap();
        let layout = s.layout(&standard).unwrap();
        let study = s
            .study(
                &[Speed::from_mph(125.0), Speed::from_mph(100.0)],
                &layout,
                Length(0.007),
            )
            .unwrap();
        let plan = study.plan().unwrap();
        assert_eq!(plan.cases.len(), 4, "voided and nominal at two speeds");
        assert_eq!(
            plan.cases[1].layout.find('V'),
            Some(22 + 2),
            "centred on the section"
        );
        for (bad, path) in [
            (
                ok.replace("line_speed: 125 mph", "line_speed: 0 mph"),
                "line_speed",
            ),
            (ok.replace("site: s", "site: a b"), "site"),
            (format!("{ok}radius: bendy\n"), "radius"),
            (format!("{ok}case: {{speed: 3}}\n"), "case.speed"),
            (ok.replace("vehicle: class91\n", ""), "."),
        ] {
            let e = Site::parse(&bad, "s.yaml", None).unwrap_err();
            assert!(
                e.path == path || (path == "." && e.message.contains("vehicle")),
                "{path}: {e}"
            );
        }
    }
}
