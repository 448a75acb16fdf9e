//! The longitudinal level of the rail over a site and its EN 13848-5
//! alert limit (`standards/en13848-5.yaml`).
//!
//! The level is taken at the sleepers of the measured stretch, under load
//! as a track recording vehicle sees it: the sleeper end's loaded position
//! `z_i = s_i + F̂_i / k` (settled ballast surface plus the ballast
//! compression under the largest axle peak `F̂_i`) where the end is in
//! contact under the traffic (`F̂_i > 0`), else the unloaded rail's rest
//! line (an end that never touches hangs from the rail). Per rail, the
//! level defect is the deviation of `z` from its least-squares straight
//! line over the stretch; the site's value is the largest deviation of
//! either rail, mean to peak. The D1 band (3–25 m) is not filtered: over a
//! stretch of about 20 m, removing the straight line is what remains of the
//! 25 m high-pass (an assumption, exact for a uniform settlement: zero).

use crate::config::{ConfigError, parse_yaml};
use crate::units::Speed;
use serde::{Deserialize, Serialize};

/// The shipped limits (repository path, text).
pub const LEVEL_FILE: (&str, &str) = (
    "standards/en13848-5.yaml",
    include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/standards/en13848-5.yaml"
    )),
);

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Band {
    up_to: Speed,
    alert_mm: f64,
    alert_range_mm: [f64; 2],
    intervention_range_mm: [f64; 2],
    immediate_action_mm: f64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LevelFile {
    #[allow(dead_code)]
    name: String,
    #[allow(dead_code)]
    title: String,
    source: String,
    bands: Vec<Band>,
}

/// The alert limit of one speed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlertLimit {
    /// Mean to peak, mm.
    pub alert_mm: f64,
    /// The speed band, in words.
    pub band: String,
    /// The source.
    pub source: String,
}

/// The bands of a level-limits file, read and checked.
#[derive(Clone, Debug)]
pub struct Levels {
    /// Its source, as the file gives it.
    pub source: String,
    /// Per band, fastest last: its upper speed and its alert limit, mm.
    pub bands: Vec<(Speed, f64)>,
}

/// Reads a level-limits file's text (the shape of
/// `standards/en13848-5.yaml`): every limit and speed within its range
/// ([`crate::ranges::degrade`]), the alert limit within its alert range,
/// each range low to high, the intervention range up to the immediate
/// action limit, and the bands in increasing speed.
pub fn parse_levels(text: &str, origin: &str) -> Result<Levels, ConfigError> {
    use crate::ranges::degrade::{LEVEL_BAND_SPEED, LEVEL_LIMIT_MM};
    use crate::ranges::shown;
    let f: LevelFile = parse_yaml(text, origin)?;
    let mut c = crate::config::Checker::new(origin);
    for (i, b) in f.bands.iter().enumerate() {
        c.range(
            &format!("bands[{i}].up_to"),
            &LEVEL_BAND_SPEED,
            b.up_to.0,
            &shown(b.up_to.0, "m/s"),
        );
        let mut mm = |field: String, v: f64| c.range(&field, &LEVEL_LIMIT_MM, v, &shown(v, "mm"));
        mm(format!("bands[{i}].alert_mm"), b.alert_mm);
        for (name, r) in [
            ("alert_range_mm", b.alert_range_mm),
            ("intervention_range_mm", b.intervention_range_mm),
        ] {
            for (j, v) in r.iter().enumerate() {
                mm(format!("bands[{i}].{name}[{j}]"), *v);
            }
        }
        mm(
            format!("bands[{i}].immediate_action_mm"),
            b.immediate_action_mm,
        );
    }
    c.finish()?;
    if f.bands.is_empty() {
        return Err(ConfigError::new(
            origin,
            "bands",
            "give at least one speed band",
        ));
    }
    let mut lower = 0.0;
    for (i, b) in f.bands.iter().enumerate() {
        let at = |field: &str| format!("bands[{i}].{field}");
        let [a0, a1] = b.alert_range_mm;
        let [i0, i1] = b.intervention_range_mm;
        let bad = if !(a0 <= b.alert_mm && b.alert_mm <= a1) {
            Some(("alert_mm", "must lie in its alert_range_mm (low to high)"))
        } else if i0 > i1 {
            Some(("intervention_range_mm", "must run low to high"))
        } else if i1 > b.immediate_action_mm {
            Some((
                "intervention_range_mm",
                "must end at or below the immediate_action_mm",
            ))
        } else if b.up_to.0 <= lower {
            Some((
                "up_to",
                "must be above the band before's (bands in increasing speed)",
            ))
        } else {
            None
        };
        if let Some((field, message)) = bad {
            return Err(ConfigError::new(origin, at(field), message));
        }
        lower = b.up_to.0;
    }
    Ok(Levels {
        source: f.source,
        bands: f.bands.iter().map(|b| (b.up_to, b.alert_mm)).collect(),
    })
}

/// The alert limit of longitudinal level D1 at `speed`.
pub fn alert_limit(speed: Speed) -> Result<AlertLimit, ConfigError> {
    let (origin, text) = LEVEL_FILE;
    let f = parse_levels(text, origin)?;
    let mut lower = 0.0;
    for (up_to, alert_mm) in &f.bands {
        if speed.0 <= up_to.0 * (1.0 + 1e-12) {
            return Ok(AlertLimit {
                alert_mm: *alert_mm,
                band: format!("{:.0} < V <= {:.0} km/h", lower, up_to.kmh()),
                source: f.source.clone(),
            });
        }
        lower = up_to.kmh();
    }
    Err(ConfigError::new(
        origin,
        "bands",
        format!(
            "no band for {:.0} km/h: the standard's bands end at {lower:.0} km/h",
            speed.kmh()
        ),
    ))
}

/// The largest deviation of `z` at `x` from their least-squares line.
pub fn deviation(x: &[f64], z: &[f64]) -> f64 {
    let n = x.len() as f64;
    if x.len() < 2 {
        return 0.0;
    }
    let mx = x.iter().sum::<f64>() / n;
    let mz = z.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|x| (x - mx) * (x - mx)).sum();
    let sxz: f64 = x.iter().zip(z).map(|(x, z)| (x - mx) * (z - mz)).sum();
    let slope = if sxx > 0.0 { sxz / sxx } else { 0.0 };
    x.iter()
        .zip(z)
        .map(|(x, z)| (z - mz - slope * (x - mx)).abs())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_alert_limit_follows_the_speed_band() {
        let a = alert_limit(Speed(125.0 * 0.44704)).unwrap();
        assert_eq!(a.alert_mm, 5.0);
        assert!(
            a.band.contains("160") && a.band.contains("230"),
            "{}",
            a.band
        );
        assert_eq!(alert_limit(Speed(80.0 / 3.6)).unwrap().alert_mm, 12.0);
        assert!(alert_limit(Speed(400.0 / 3.6)).is_err());
    }

    #[test]
    fn a_straight_line_has_no_deviation_and_a_dip_its_depth_less_the_fit() {
        let x: Vec<f64> = (0..11).map(|i| i as f64).collect();
        let z: Vec<f64> = x.iter().map(|x| 0.3 + 0.01 * x).collect();
        assert!(deviation(&x, &z) < 1e-15);
        let mut z = vec![0.0; 11];
        z[5] = 1.0;
        // The fit is the mean 1/11 (the dip is symmetric): 1 − 1/11.
        assert!((deviation(&x, &z) - 10.0 / 11.0).abs() < 1e-12);
    }
}
