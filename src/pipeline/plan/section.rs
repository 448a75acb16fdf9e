//! A study's layout placed on the flexible section of a case.
//!
//! A pattern, a measured CSV or measured gaps shorter than the section
//! start at the layout's `at` sleeper, or are centred (sleeper 0 of the
//! layout at `(n − len)/2`); a generated layout is made for the whole
//! section by the standard's generator. A pattern or generated layout
//! becomes the case's `layout` S/V string (each V gets the case's gap); a
//! measured one becomes its `voids` (both ends, the measured gaps). Each
//! placed layout keeps the layout the standard is checked on: the flags
//! with the study's gap, or the measurements as they are.

use super::file::{GenerateSpec, LayoutSpec};
use crate::case::{VoidEnd, VoidSpec};
use crate::config::ConfigError;
use crate::pipeline::PipelineError;
use crate::standards::layout::parse_pattern;
use crate::standards::{Context, GenerateRequest, Layout, Radius, Sleeper, Standard, generate};
use crate::units::Length;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

/// How a placed layout enters the case.
pub(super) enum SectionSource {
    /// An S/V string over the section; each V gets the case's gap.
    Flags(String),
    /// Measured gaps.
    Voids(Vec<VoidSpec>),
}

/// A layout placed on a flexible section.
pub(super) struct SectionLayout {
    /// How it enters the case.
    pub(super) source: SectionSource,
    /// Where it came from, in words.
    pub(super) description: String,
    /// The layout the standard is checked on.
    pub(super) checked: Layout,
}

impl SectionLayout {
    /// Sets the layout into the case fields `map` (a pattern with its `gap`,
    /// or measured `voids`); returns each section sleeper's gap, m.
    pub(super) fn apply(&self, map: &mut Mapping, gap: Length, n: usize) -> Vec<f64> {
        match &self.source {
            SectionSource::Flags(flags) => {
                map.insert("layout".into(), Value::String(flags.clone()));
                map.insert("gap".into(), serde_yaml::to_value(gap).expect("a length"));
                flags
                    .chars()
                    .map(|c| if c == 'V' { gap.0 } else { 0.0 })
                    .collect()
            }
            SectionSource::Voids(voids) => {
                map.insert("voids".into(), serde_yaml::to_value(voids).expect("voids"));
                let mut g = vec![0.0; n];
                for v in voids {
                    g[v.sleeper] = v.gap.0;
                }
                g
            }
        }
    }
}

/// The first section sleeper of a layout of `len` sleepers on a section of
/// `n`: `first` when given, else centred; `at` names the layout in errors.
fn place(
    origin: &str,
    at: &str,
    first: Option<usize>,
    n: usize,
    len: usize,
) -> Result<usize, ConfigError> {
    let offset = first.unwrap_or(n.saturating_sub(len) / 2);
    if offset + len > n {
        return Err(ConfigError::new(
            origin,
            at,
            format!(
                "the layout has {len} sleepers from sleeper {offset}, but the flexible section has {n} (0 to {})",
                n - 1
            ),
        ));
    }
    Ok(offset)
}

/// What a study gives every placement of its layouts.
pub(super) struct Placement<'a> {
    /// The study's path or built-in repository path, for errors.
    pub(super) origin: &'a str,
    /// The folder measured CSVs are read from (`None` for a built-in).
    pub(super) base: Option<&'a Path>,
    /// The study's gap, checked on pattern and generated layouts.
    pub(super) gap: Length,
    /// The study's standard.
    pub(super) standard: &'a Standard,
    /// The study's site.
    pub(super) radius: Radius,
}

impl Placement<'_> {
    /// A layout spec placed on a flexible section of `n` sleepers, `spacing`
    /// apart; `at` names the layout in errors.
    pub(super) fn section(
        &self,
        spec: &LayoutSpec,
        at: &str,
        n: usize,
        spacing: f64,
    ) -> Result<SectionLayout, PipelineError> {
        let (origin, standard) = (self.origin, self.standard);
        let place = |len: usize| place(origin, at, spec.at, n, len);
        let threshold = standard.ineffective.void_gap;
        if let Some(p) = &spec.pattern {
            let flags = parse_pattern(p)?;
            let offset = place(flags.len())?;
            let mut full = vec![false; n];
            full[offset..offset + flags.len()].copy_from_slice(&flags);
            let checked = Layout::from_flags(&full, Length(spacing), self.gap)?;
            return Ok(SectionLayout {
                source: SectionSource::Flags(flags_string(&full)),
                description: format!("pattern {p} from sleeper {offset}"),
                checked,
            });
        }
        if let Some(gaps) = &spec.gaps {
            let sleepers = gaps
                .iter()
                .enumerate()
                .map(|(i, g)| Sleeper {
                    position: Length(i as f64 * spacing),
                    gap: *g,
                    marked_ineffective: false,
                })
                .collect();
            let measured = Layout::new(sleepers, &format!("{origin} {at}.gaps"))?;
            let offset = place(measured.len())?;
            return Ok(measured_section(
                measured,
                offset,
                threshold,
                "measured gaps",
            ));
        }
        if let Some(csv) = &spec.csv {
            let path = match self.base {
                Some(b) => b.join(csv),
                None => PathBuf::from(csv),
            };
            let measured = Layout::load_csv(&path)?;
            let offset = place(measured.len())?;
            return Ok(measured_section(
                measured,
                offset,
                threshold,
                &format!("measured {csv}"),
            ));
        }
        let g = spec.generate.as_ref().expect("validated: one source");
        self.generated_section(g, at, n, spacing)
    }

    /// A layout from the standard's generator over the whole section.
    fn generated_section(
        &self,
        g: &GenerateSpec,
        at: &str,
        n: usize,
        spacing: f64,
    ) -> Result<SectionLayout, PipelineError> {
        let (origin, standard, radius) = (self.origin, self.standard, self.radius);
        let threshold = standard.ineffective.void_gap;
        let r = match &g.radius {
            Some(r) => r.parse().map_err(|e| ConfigError::new(origin, at, e))?,
            None => radius,
        };
        // Named layouts come first; random-K needs K more.
        let k: usize = g
            .layout
            .rsplit('-')
            .next()
            .and_then(|t| t.parse().ok())
            .unwrap_or(0);
        let mut req = GenerateRequest::new(Context::line_speed(g.line_speed, r), n);
        req.spacing = Length(spacing);
        req.violate = g.violate;
        req.seed = g.seed;
        req.count = (k + 8).min(crate::standards::generate::MAX_COUNT);
        let all = generate(standard, &req)?;
        let found = all.iter().find(|l| l.name == g.layout).ok_or_else(|| {
            ConfigError::new(
                origin,
                format!("{at}.generate.layout"),
                format!(
                    "the generator made no layout `{}` for {} at {:.0} mph ({r}); it made: {}",
                    g.layout,
                    standard.name,
                    g.line_speed.mph(),
                    all.iter()
                        .map(|l| l.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?;
        let flags = found.layout.ineffective(threshold);
        let checked = Layout::from_flags(&flags, Length(spacing), self.gap)?;
        let band = standard
            .select(req.context.selector, req.context.site)?
            .speed_band
            .label();
        Ok(SectionLayout {
            source: SectionSource::Flags(flags_string(&flags)),
            description: format!(
                "generated `{}` ({}, {band}, {r}{})",
                g.layout,
                standard.name,
                match g.violate {
                    Some(k) => format!(", breaking {k}"),
                    None => String::new(),
                }
            ),
            checked,
        })
    }
}

/// A measured layout placed from sleeper `offset`: its gaps are simulated
/// as voids (both ends), and it is checked as measured.
fn measured_section(
    measured: Layout,
    offset: usize,
    threshold: Length,
    what: &str,
) -> SectionLayout {
    let voids = measured
        .sleepers()
        .iter()
        .enumerate()
        .filter(|(_, s)| s.gap.0 > 0.0)
        .map(|(i, s)| VoidSpec {
            sleeper: offset + i,
            gap: s.gap,
            end: VoidEnd::Both,
        })
        .collect();
    let flags = measured.ineffective(threshold);
    SectionLayout {
        source: SectionSource::Voids(voids),
        description: format!(
            "{what}: {} sleepers from sleeper {offset}, {} ineffective at {} mm",
            measured.len(),
            flags.iter().filter(|&&v| v).count(),
            threshold.mm()
        ),
        checked: measured,
    }
}

fn flags_string(flags: &[bool]) -> String {
    flags.iter().map(|&v| if v { 'V' } else { 'S' }).collect()
}

/// `V` where a sleeper has a void gap (> 0), `S` elsewhere.
pub fn voided_pattern(gaps: &[f64]) -> String {
    gaps.iter()
        .map(|&g| if g > 0.0 { 'V' } else { 'S' })
        .collect()
}
