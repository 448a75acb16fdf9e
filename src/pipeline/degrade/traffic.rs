//! The traffic over a site: vehicles with their tonnage per year or their
//! passages per day.
//!
//! ```yaml
//! traffic:
//!   - {vehicle: class91, mgt_per_year: 25}
//!   - {vehicle: manchester-coach, passages_per_day: 40}
//! ```
//!
//! or on the command line `"25 MGT/year of class91"` (several joined by
//! `+`, `"40 passages/day of manchester-coach"`). A vehicle's tonnage per
//! passage is its total mass (bodies and wheelsets); a `load:FORCE` moving
//! force pair is one axle of `2 F / g`. A year is 365 days.

use crate::config::{ConfigError, parse_yaml};
use crate::frame::GRAVITY;
use crate::ranges::degrade::{MGT_PER_YEAR, PASSAGES_PER_DAY};
use crate::units::Force;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

/// The tonnage per year given when no traffic is: 20 MGT per year of the
/// site's vehicle (an assumption: a busy main line; stated in the output).
pub const DEFAULT_MGT_PER_YEAR: f64 = 20.0;

/// One vehicle of the traffic mix as written.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrafficEntry {
    /// Vehicle: built-in name, path, or `load:FORCE`.
    pub vehicle: String,
    /// Million gross tonnes per year.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mgt_per_year: Option<f64>,
    /// Passages per day.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub passages_per_day: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrafficFile {
    traffic: Vec<TrafficEntry>,
}

/// One vehicle of the traffic, resolved.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Stream {
    /// Vehicle argument.
    pub vehicle: String,
    /// Tonnes per passage.
    pub tonnes: f64,
    /// Passages per year.
    pub passages_per_year: f64,
}

impl Stream {
    /// MGT per year.
    pub fn mgt_per_year(&self) -> f64 {
        self.tonnes * self.passages_per_year / 1e6
    }
}

/// A traffic mix.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Traffic {
    /// What was given, in words.
    pub description: String,
    /// The vehicles.
    pub streams: Vec<Stream>,
}

impl Traffic {
    /// MGT per year of the mix.
    pub fn mgt_per_year(&self) -> f64 {
        self.streams.iter().map(Stream::mgt_per_year).sum()
    }

    /// Reads a traffic file's text.
    pub fn parse_file(text: &str, origin: &str) -> Result<Traffic, ConfigError> {
        let f: TrafficFile = parse_yaml(text, origin)?;
        Traffic::resolve(&f.traffic, origin, "traffic", None)
    }

    /// Reads `"25 MGT/year of class91 + 40 passages/day of X"`.
    pub fn parse_text(text: &str) -> Result<Traffic, ConfigError> {
        let err = |m: String| ConfigError::new("--traffic", "traffic", m);
        let mut entries = Vec::new();
        for part in text.split('+').map(str::trim).filter(|p| !p.is_empty()) {
            let (amount, vehicle) = part.split_once(" of ").ok_or_else(|| {
                err(format!(
                    "`{part}`: write `25 MGT/year of class91` or `40 passages/day of class91`"
                ))
            })?;
            let (number, unit) = amount.trim().split_once(' ').unwrap_or((amount.trim(), ""));
            let v: f64 = number
                .parse()
                .map_err(|_| err(format!("`{number}` is not a number")))?;
            let mut e = TrafficEntry {
                vehicle: vehicle.trim().to_string(),
                mgt_per_year: None,
                passages_per_day: None,
            };
            match unit.trim().to_ascii_lowercase().as_str() {
                "mgt/year" | "mgt/yr" | "mgt/a" => e.mgt_per_year = Some(v),
                "passages/day" | "trains/day" => e.passages_per_day = Some(v),
                u => {
                    return Err(err(format!("`{u}`: the unit is MGT/year or passages/day")));
                }
            }
            entries.push(e);
        }
        Traffic::resolve(&entries, "--traffic", "traffic", None)
    }

    /// The default: [`DEFAULT_MGT_PER_YEAR`] of `vehicle`.
    pub fn default_for(
        vehicle: &str,
        base: Option<&std::path::Path>,
    ) -> Result<Traffic, ConfigError> {
        let e = TrafficEntry {
            vehicle: vehicle.into(),
            mgt_per_year: Some(DEFAULT_MGT_PER_YEAR),
            passages_per_day: None,
        };
        let mut t = Traffic::resolve(&[e], "site", "vehicle", base)?;
        t.description =
            format!("{DEFAULT_MGT_PER_YEAR} MGT/year of {vehicle} (the default: no traffic given)");
        Ok(t)
    }

    /// Resolves entries (vehicles relative to `base`).
    pub fn resolve(
        entries: &[TrafficEntry],
        origin: &str,
        field: &str,
        base: Option<&std::path::Path>,
    ) -> Result<Traffic, ConfigError> {
        if entries.is_empty() {
            return Err(ConfigError::new(
                origin,
                field,
                "a traffic needs at least one vehicle (e.g. `25 MGT/year of class91`)",
            ));
        }
        let mut streams = Vec::new();
        let mut words = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            let at = |f: &str| format!("{field}[{i}].{f}");
            let tonnes =
                tonnes(&e.vehicle, base).map_err(|m| ConfigError::new(origin, at("vehicle"), m))?;
            let within = |f: &str, r: &crate::ranges::Range, v: f64, unit: &str| {
                if r.contains(v) {
                    Ok(v)
                } else {
                    let got = crate::ranges::shown(v, unit);
                    Err(ConfigError::new(origin, at(f), r.message(&got)))
                }
            };
            let passages_per_year = match (e.mgt_per_year, e.passages_per_day) {
                (Some(m), None) => {
                    let m = within("mgt_per_year", &MGT_PER_YEAR, m, "MGT/year")?;
                    words.push(format!("{m} MGT/year of {}", e.vehicle));
                    m * 1e6 / tonnes
                }
                (None, Some(p)) => {
                    let p = within("passages_per_day", &PASSAGES_PER_DAY, p, "per day")?;
                    words.push(format!("{p} passages/day of {}", e.vehicle));
                    p * 365.0
                }
                (Some(_), Some(_)) => {
                    return Err(ConfigError::new(
                        origin,
                        at("mgt_per_year"),
                        "give mgt_per_year or passages_per_day, not both",
                    ));
                }
                (None, None) => {
                    return Err(ConfigError::new(
                        origin,
                        at("mgt_per_year"),
                        "give mgt_per_year or passages_per_day",
                    ));
                }
            };
            streams.push(Stream {
                vehicle: e.vehicle.clone(),
                tonnes,
                passages_per_year,
            });
        }
        Ok(Traffic {
            description: words.join(" + "),
            streams,
        })
    }
}

/// Tonnes per passage of a vehicle argument.
fn tonnes(vehicle: &str, base: Option<&std::path::Path>) -> Result<f64, String> {
    if let Some(f) = vehicle.strip_prefix("load:") {
        let force: Force = f.parse().map_err(|e| format!("load:FORCE: {e}"))?;
        return Ok(2.0 * force.0 / GRAVITY / 1e3);
    }
    let src = crate::embedded::resolve_in(crate::embedded::Kind::Vehicle, vehicle, base)
        .map_err(|e| e.to_string())?;
    let v = Vehicle::from_yaml(&src.text, &src.origin).map_err(|e| e.to_string())?;
    Ok(v.total_mass() / 1e3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traffic_text_and_files_read_and_an_empty_traffic_is_refused() {
        let t = Traffic::parse_text("25 MGT/year of class91").unwrap();
        assert!((t.mgt_per_year() - 25.0).abs() < 1e-9);
        let t = Traffic::parse_text("10 passages/day of load:100kN").unwrap();
        let tonnes = 2.0 * 100e3 / GRAVITY / 1e3;
        assert!((t.mgt_per_year() - 3650.0 * tonnes / 1e6).abs() < 1e-12);
        let e = Traffic::parse_file("traffic: []\n", "t.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.yaml") && e.contains("`traffic`") && e.contains("at least one vehicle"),
            "{e}"
        );
        let e = Traffic::parse_text("25 tonnes of class91")
            .unwrap_err()
            .to_string();
        assert!(e.contains("MGT/year"), "{e}");
        let e = Traffic::parse_file(
            "traffic: [{vehicle: class91, mgt_per_year: -1}]\n",
            "t.yaml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("traffic[0].mgt_per_year"), "{e}");
    }
}
