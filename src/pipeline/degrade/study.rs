//! A study's `degradation:` section: the loop of every voided case of the
//! study's plan (each layout at each point of the run matrix), each run as
//! an inspected site would be.
//!
//! ```yaml
//! study: ...
//! layouts: [{name: one-void, pattern: V}]
//! matrix: [{ballast_stiffness: 60 kN/mm, speed: 100 mph}]
//! degradation: {years: 10, traffic: [{vehicle: class91, mgt_per_year: 20}]}
//! ```
//!
//! Each voided case becomes a site: its vehicle and track, its speed as
//! the line speed, its ballast stiffness, the study's standard, limits,
//! radius and `case:` fields (all but the vehicle and the track), the
//! study's `degradation:` section as the site's. Its measured stretch is
//! the case's flexible section trimmed symmetrically to the voided
//! sleepers with three sound sleepers either side (so that it lies in the
//! monitored zone where the case has it) for a pattern or a generated
//! layout, each V at the study's gap; a layout CSV is the site's layout
//! as it is (placed in the middle of the section, as `assess` places a
//! site's). A layout given as a list of `gaps` is refused, naming the
//! field: give it as a pattern or a CSV. Without a traffic the loop runs
//! the case's vehicle at 20 MGT per year, as a site's.

use super::setup::{Options, from_site};
use super::{DegradeError, Outcome, output};
use crate::config::ConfigError;
use crate::pipeline::plan::Study;
use crate::pipeline::site::{Site, SiteFile};
use crate::units::{Speed, Stiffness};
use std::path::Path;

/// Sound sleepers kept either side of the outermost voided sleepers of a
/// pattern or generated layout.
pub const MARGIN: usize = 3;

/// One loop of a study.
#[derive(Clone, Debug)]
pub struct StudySite {
    /// The planned case's id.
    pub case_id: String,
    /// The planned case's display name.
    pub case_name: String,
    /// The case as a site (its name: the study's, the layout's and the
    /// case's index in the plan, it names the output folder).
    pub site: Site,
}

/// The sites of `study`'s degradation loops: one per voided case of its
/// plan (none when the study has no `degradation:` section).
pub fn sites(study: &Study) -> Result<Vec<StudySite>, DegradeError> {
    let f = &study.file;
    let Some(section) = &f.degradation else {
        return Ok(Vec::new());
    };
    let plan = study.plan()?;
    let mut case = f.case.clone();
    for k in ["vehicle", "track"] {
        case.remove(k);
    }
    let mut out = Vec::new();
    for c in plan.cases.iter().filter(|c| c.voided) {
        let (i, spec) = f
            .layouts
            .iter()
            .enumerate()
            .find(|(_, l)| l.name == c.layout_name)
            .expect("a planned layout is one of the study's");
        let (layout, gap) = if let Some(csv) = &spec.csv {
            (csv.clone(), None)
        } else if spec.gaps.is_some() {
            return Err(ConfigError::new(
                &study.origin,
                format!("layouts[{i}].gaps"),
                "the degradation loop takes a layout as a pattern, a generated layout or a CSV: give these gaps as a `csv`",
            )
            .into());
        } else {
            (trim(&c.layout), Some(f.gap))
        };
        let name: String = format!("{}-{}-{}", f.study, c.layout_name, c.index)
            .chars()
            .map(|ch| {
                if ch.is_ascii_alphanumeric() || ch == '-' || ch == '_' {
                    ch
                } else {
                    '-'
                }
            })
            .collect();
        let file = SiteFile {
            site: name.clone(),
            title: format!("{} (study {})", c.name, f.study),
            line_speed: Speed(c.speed_kmh / 3.6),
            radius: f.radius.clone(),
            cant: None,
            vehicle: c.vehicle.clone(),
            track: c.track.clone(),
            ballast_stiffness: Stiffness(c.ballast_stiffness_kn_per_mm * 1e6),
            layout,
            gap,
            standard: f.standard.clone(),
            limits: f.limits.clone(),
            case: case.clone(),
            degradation: Some(section.clone()),
        };
        let text = serde_yaml::to_string(&file).expect("a site file serialises");
        let origin = format!("{} (degradation of case {})", study.origin, c.name);
        let site = Site::parse(&text, &origin, study.base_dir.clone())?;
        out.push(StudySite {
            case_id: c.id.clone(),
            case_name: c.name.clone(),
            site,
        });
    }
    Ok(out)
}

/// The section's S/V string trimmed symmetrically to its V's with
/// [`MARGIN`] sound sleepers either side (where the section has them).
fn trim(layout: &str) -> String {
    let lead = layout.find('V').unwrap_or(0);
    let trail = layout.len() - layout.rfind('V').map_or(layout.len(), |i| i + 1);
    let k = lead.min(trail).saturating_sub(MARGIN);
    layout[k..layout.len() - k].to_string()
}

/// The flags of `voidtrack degrade` (each `None`: the section's).
#[derive(Clone, Debug, Default)]
pub struct Flags {
    /// `--traffic`.
    pub traffic: Option<super::Traffic>,
    /// `--years`.
    pub years: Option<f64>,
    /// `--law`.
    pub law: Option<String>,
    /// `--max-increment`, m.
    pub max_increment: Option<f64>,
    /// `--variability`.
    pub variability: Option<super::vary::Variability>,
}

/// Runs the loop of each of `study`'s sites and writes each one's files
/// into `out/<site>`; `progress(site, step, mgt)` after each step.
pub fn run(
    study: &Study,
    flags: &Flags,
    out: &Path,
    progress: &mut dyn FnMut(&str, usize, f64),
) -> Result<Vec<(StudySite, Outcome)>, DegradeError> {
    let mut done = Vec::new();
    for s in sites(study)? {
        let site = &s.site;
        let options = Options::merge(
            site.file.degradation.as_ref(),
            &site.origin,
            site.base_dir.as_deref(),
            flags.traffic.clone(),
            flags.years,
            flags.law.clone(),
            flags.max_increment,
            flags.variability,
        )?;
        let mut d = from_site(site, &options)?;
        let name = site.file.site.clone();
        let mut o = d.run(&mut |step, mgt| progress(&name, step, mgt))?;
        let dir = out.join(&name);
        super::vary::attach(site, &options, &d, &mut o, &dir, &|_| {})?;
        output::write(&dir, &o, &d.stretch.positions())?;
        done.push((s, o));
    }
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_section_is_trimmed_to_its_voids_with_a_margin() {
        assert_eq!(trim("SSSSSSSVSSSSSSS"), "SSSVSSS");
        assert_eq!(trim("SSSSVSSSVSSSSSSSS"), "SSSVSSSVSSSSSSS");
        assert_eq!(trim("SSVSS"), "SSVSS");
    }
}
