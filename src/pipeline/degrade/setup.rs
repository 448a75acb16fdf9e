//! A degradation of an inspected site (`voidtrack degrade SITE`): the
//! site's case at its line speed for each vehicle of the traffic, its
//! measured stretch in the middle of the flexible section (as `assess`
//! places it), its standard and limits.

use super::passage::Runner;
use super::traffic::{Traffic, TrafficEntry};
use super::vary::Variability;
use super::{Degradation, DegradeError, Laws, beam};
use crate::config::ConfigError;
use crate::embedded::Kind;
use crate::pipeline::site::Site;
use crate::standards::{Radius, Standard};
use crate::units::Length;
use crate::verdict::Limits;
use serde::{Deserialize, Serialize};

/// The `degradation:` section of a site file (every field optional; the
/// command line's flags win):
///
/// ```yaml
/// degradation:
///   traffic: [{vehicle: class91, mgt_per_year: 25}]
///   years: 10
///   law: varandas-2014
///   max_increment: 0.1 mm
///   case: {elements_per_bay: 4}     # case fields for the loop's passages only
///   support_variability: {cov: 0.3, samples: 20, seed: 1}   # super::vary
/// ```
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// The traffic.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub traffic: Vec<TrafficEntry>,
    /// Horizon, years.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub years: Option<f64>,
    /// The law's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub law: Option<String>,
    /// Bound on a step's differential increment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_increment: Option<Length>,
    /// Case fields for the loop's passages.
    #[serde(default, skip_serializing_if = "serde_yaml::Mapping::is_empty")]
    pub case: serde_yaml::Mapping,
    /// Random ballast stiffness per sleeper end ([`super::vary`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support_variability: Option<Variability>,
}

/// The horizon when neither the flags nor the section give one, years.
pub const DEFAULT_YEARS: f64 = 10.0;

/// The case fields of the loop's passages unless the site's `case:` or
/// the section's `case:` give them: four rail elements per bay and a
/// 0.4 ms time step (the lean passage of the module docs: on the example
/// site every maximum within 0.7 % and every sleeper end's peak ballast
/// force within 0.2 % of the 8-element, 0.1 ms passage, at a quarter of
/// its cost).
pub const LOOP_CASE: &str = "{elements_per_bay: 4, dt: 4e-4 s}";

impl Options {
    /// The options of `section` (from `origin`) with the flags given over
    /// them; the traffic's vehicles are relative to `base`. The
    /// variability is the flag's (checked when parsed) or the section's
    /// (checked here, naming `origin` and the field).
    #[allow(clippy::too_many_arguments)]
    pub fn merge(
        section: Option<&Section>,
        origin: &str,
        base: Option<&std::path::Path>,
        traffic: Option<Traffic>,
        years: Option<f64>,
        law: Option<String>,
        max_increment: Option<f64>,
        variability: Option<Variability>,
    ) -> Result<Options, ConfigError> {
        let empty = Section::default();
        let s = section.unwrap_or(&empty);
        if let Some(v) = &s.support_variability {
            v.check(origin, "degradation.support_variability")?;
        }
        let traffic = match traffic {
            Some(t) => Some(t),
            None if !s.traffic.is_empty() => Some(Traffic::resolve(
                &s.traffic,
                origin,
                "degradation.traffic",
                base,
            )?),
            None => None,
        };
        Ok(Options {
            traffic,
            years: years.or(s.years).unwrap_or(DEFAULT_YEARS),
            law: law.or_else(|| s.law.clone()),
            max_increment: max_increment
                .or(s.max_increment.map(|l| l.0))
                .unwrap_or(super::DEFAULT_MAX_INCREMENT),
            case: s.case.clone(),
            variability: variability.or(s.support_variability),
        })
    }
}

/// What the command line (or a `degradation:` section) asks for.
#[derive(Clone, Debug)]
pub struct Options {
    /// The traffic (default: the site's vehicle at 20 MGT per year).
    pub traffic: Option<Traffic>,
    /// Horizon, years.
    pub years: f64,
    /// The law's name (default: the laws file's default).
    pub law: Option<String>,
    /// Bound on a step's differential increment, m.
    pub max_increment: f64,
    /// Other case fields for the loop's passages (e.g. `dt`, `elements_per_bay`).
    pub case: serde_yaml::Mapping,
    /// Support variability (none: the mean support only).
    pub variability: Option<Variability>,
}

impl Options {
    /// Checks the ranges, naming the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        use crate::ranges::{degrade, shown};
        let mut c = crate::config::Checker::new("degrade");
        let (years, inc) = (self.years, self.max_increment);
        c.range("years", &degrade::YEARS, years, &shown(years, "years"));
        let inc_mm = shown(inc * 1e3, "mm");
        c.range("max_increment", &degrade::MAX_INCREMENT, inc, &inc_mm);
        c.finish()
    }
}

/// Prepares the degradation of `site`.
pub fn from_site(site: &Site, o: &Options) -> Result<Degradation, DegradeError> {
    o.validate()?;
    let f = &site.file;
    let base = site.base_dir.as_deref();
    let radius: Radius = f
        .radius
        .parse()
        .map_err(|e: String| ConfigError::new(&site.origin, "radius", e))?;
    if radius != Radius::Tangent {
        return Err(ConfigError::new(
            &site.origin,
            "radius",
            "the degradation loop runs the vertical model: tangent track only",
        )
        .into());
    }
    let standard = Standard::load(&crate::embedded::resolve_in(
        Kind::Standard,
        &f.standard,
        base,
    )?)?;
    let limits = Limits::resolve(&f.limits, base)?;
    let stretch = site.layout(&standard)?;
    let traffic = match &o.traffic {
        Some(t) => t.clone(),
        None => Traffic::default_for(&f.vehicle, base)?,
    };
    let laws = Laws::shipped();
    let law = laws.get(o.law.as_deref())?.clone();
    let mut case: serde_yaml::Mapping =
        serde_yaml::from_str(LOOP_CASE).expect("the loop's case defaults are YAML");
    for (k, v) in &f.case {
        case.insert(k.clone(), v.clone());
    }
    for (k, v) in &o.case {
        case.insert(k.clone(), v.clone());
    }
    case.insert("track".into(), f.track.clone().into());
    case.insert(
        "ballast_stiffness".into(),
        serde_yaml::to_value(f.ballast_stiffness).expect("a stiffness"),
    );
    case.insert(
        "outputs".into(),
        serde_yaml::from_str("{histories: false}").expect("yaml"),
    );
    let mut runners = Vec::new();
    for s in &traffic.streams {
        let c = super::site_case(&case, &s.vehicle, f.line_speed)?;
        runners.push((s.clone(), Runner::new(c, base)?));
    }
    let n = runners[0].1.sleepers();
    if stretch.len() > n {
        return Err(ConfigError::new(
            &site.origin,
            "layout",
            format!(
                "{} sleepers measured, the flexible section has {n}",
                stretch.len()
            ),
        )
        .into());
    }
    let offset = (n - stretch.len()) / 2;
    let setup = &runners[0].1.setup;
    let (z0, z1) = setup.zone;
    for j in [0, stretch.len() - 1] {
        let x = setup.model.sleeper_x(offset + j);
        if x < z0 || x > z1 {
            return Err(ConfigError::new(
                &site.origin,
                "layout",
                format!(
                    "the measured stretch ({} sleepers) reaches beyond the monitored zone of the {n}-sleeper flexible section: give more `sleepers` under `case:`",
                    stretch.len()
                ),
            )
            .into());
        }
    }
    let beam = beam(&setup.params, setup.options.ballast_stiffness);
    Ok(Degradation {
        site: f.site.clone(),
        runners,
        stretch,
        offset,
        standard,
        radius,
        line_speed: f.line_speed,
        limits,
        law,
        traffic,
        years: o.years,
        max_increment: o.max_increment,
        beam,
        factors: Vec::new(),
    })
}
