//! Engineering limits as data (`standards/limits.yaml`), and the check of
//! simulated maxima against them.
//!
//! ```yaml
//! name: limits
//! title: ...
//! limits:
//!   - id: wheel-force                  # short, unique
//!     quantity: wheel_rail_force       # wheel_rail_force, pad_force, ballast_force,
//!                                      # rail_foot_stress, derailment_quotient,
//!                                      # lateral_force, lateral_pad_force,
//!                                      # lateral_ballast_force, rail_lateral_stress
//!     max: 200 kN                      # with a unit of the quantity's dimension
//!                                      # (force, stress); a plain number for Y/Q
//!     name: ...                        # what the limit is, in words
//!     source: ...                      # where the number comes from
//!     assumption: ...                  # optional: how it is applied here and why
//! ```
//!
//! A limit's `max` lies in the range of its quantity's dimension
//! ([`crate::ranges::standard`]: a force, a stress or pressure, a ratio).
//!
//! A value passes when `max_value <= limit`; `utilisation_pct` is
//! 100·max_value/limit. A limit on a quantity that the cases do not give (Y/Q
//! needs the full model on curves) has no rows in the check.
//!
//! Nadal's flange-climb limit on Y/Q for flange angle γ and friction μ
//! ([`nadal_limit`]):
//!
//! ```text
//! (Y/Q)_lim = (tan γ − μ) / (1 + μ·tan γ)
//! ```
//!
//! (Nadal 1908; e.g. Iwnicki, Handbook of Railway Vehicle Dynamics, ch. 8):
//! γ = 70° and μ = 0.36 give 1.20, the value the seed quotes (section 7.3.1)
//! and `standards/limits.yaml` holds.

use super::error::{VerdictError, polars};
use crate::config::{ConfigError, parse_yaml};
use crate::embedded::{Kind, Source};
use crate::quantity::Quantity;
use crate::ranges::standard as R;
use crate::units::parse_quantity;
use polars::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LimitsFile {
    name: String,
    title: String,
    limits: Vec<LimitSpec>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LimitSpec {
    id: String,
    quantity: Quantity,
    max: serde_yaml::Value,
    name: String,
    source: String,
    #[serde(default)]
    assumption: Option<String>,
}

/// One engineering limit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Limit {
    /// Short id.
    pub id: String,
    /// The quantity it limits.
    pub quantity: Quantity,
    /// The limit in the quantity's table unit ([`Quantity::unit`]).
    pub max: f64,
    /// What it is.
    pub name: String,
    /// Where it comes from.
    pub source: String,
    /// How it is applied here, when that is an assumption.
    pub assumption: Option<String>,
}

/// A set of limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Limits {
    /// Short name.
    pub name: String,
    /// One line.
    pub title: String,
    /// The file (path or built-in repository path).
    pub origin: String,
    /// The limits, in file order.
    pub limits: Vec<Limit>,
}

impl Limits {
    /// Reads a resolved limits file.
    pub fn load(src: &Source) -> Result<Limits, ConfigError> {
        Limits::parse(&src.text, &src.origin)
    }

    /// Resolves a path or built-in name (`limits`) relative to `base` first.
    pub fn resolve(arg: &str, base: Option<&std::path::Path>) -> Result<Limits, ConfigError> {
        Limits::load(&crate::embedded::resolve_in(Kind::Limits, arg, base)?)
    }

    /// Parses and validates limits text.
    pub fn parse(text: &str, origin: &str) -> Result<Limits, ConfigError> {
        let f: LimitsFile = parse_yaml(text, origin)?;
        let mut ids = HashSet::new();
        let mut limits = Vec::new();
        for (i, l) in f.limits.into_iter().enumerate() {
            let at = |field: &str| format!("limits[{i}].{field}");
            if !ids.insert(l.id.clone()) {
                return Err(ConfigError::new(
                    origin,
                    at("id"),
                    format!("two limits are called `{}`", l.id),
                ));
            }
            let q = l.quantity;
            let si = match (&l.max, q.dimension()) {
                (serde_yaml::Value::String(s), Some(dim)) => parse_quantity(s, dim)
                    .map_err(|e| ConfigError::new(origin, at("max"), e.to_string()))?,
                (serde_yaml::Value::Number(n), _) => n.as_f64().unwrap_or(f64::NAN),
                (_, Some(dim)) => {
                    return Err(ConfigError::new(
                        origin,
                        at("max"),
                        format!("a {} with a unit, e.g. `200 {}`", dim.name(), q.unit()),
                    ));
                }
                (_, None) => {
                    return Err(ConfigError::new(
                        origin,
                        at("max"),
                        "a plain number (the quantity has no unit)",
                    ));
                }
            };
            let (range, unit) = match q.dimension() {
                Some(crate::units::Dimension::Force) => (&R::LIMIT_FORCE, "N"),
                Some(_) => (&R::LIMIT_STRESS, "Pa"),
                None => (&R::LIMIT_RATIO, ""),
            };
            if !range.contains(si) {
                return Err(ConfigError::new(
                    origin,
                    at("max"),
                    range.message(&crate::ranges::shown(si, unit)),
                ));
            }
            if l.source.trim().is_empty() {
                return Err(ConfigError::new(
                    origin,
                    at("source"),
                    "every limit names its source",
                ));
            }
            limits.push(Limit {
                id: l.id,
                quantity: q,
                max: si / q.si_per_unit(),
                name: l.name,
                source: l.source,
                assumption: l.assumption,
            });
        }
        if limits.is_empty() {
            return Err(ConfigError::new(
                origin,
                "limits",
                "give at least one limit",
            ));
        }
        Ok(Limits {
            name: f.name,
            title: f.title,
            origin: origin.to_string(),
            limits,
        })
    }

    /// The limits as a table: `limit_id, quantity, limit_value, limit_unit,
    /// limit_name, limit_source`.
    pub fn frame(&self) -> PolarsResult<DataFrame> {
        let l = &self.limits;
        df!(
            "limit_id" => l.iter().map(|l| l.id.clone()).collect::<Vec<_>>(),
            "quantity" => l.iter().map(|l| l.quantity.key()).collect::<Vec<_>>(),
            "limit_value" => l.iter().map(|l| l.max).collect::<Vec<_>>(),
            "limit_unit" => l.iter().map(|l| l.quantity.unit()).collect::<Vec<_>>(),
            "limit_name" => l.iter().map(|l| l.name.clone()).collect::<Vec<_>>(),
            "limit_source" => l.iter().map(|l| l.source.clone()).collect::<Vec<_>>(),
        )
    }

    /// Checks every row of a maxima table (columns `case_index, case_id,
    /// quantity, max_value`, ...) against every limit on its quantity: one
    /// row per case and limit, the maxima columns and `limit_id,
    /// limit_value, limit_unit, limit_name, limit_source, utilisation_pct,
    /// pass`.
    pub fn check(&self, maxima: &DataFrame) -> Result<DataFrame, VerdictError> {
        let limits = self.frame().map_err(polars("the limit checks"))?;
        maxima
            .clone()
            .lazy()
            .join(
                limits.lazy(),
                [col("quantity")],
                [col("quantity")],
                JoinArgs::new(JoinType::Inner),
            )
            .with_columns([
                (lit(100.0) * col("max_value") / col("limit_value")).alias("utilisation_pct"),
                col("max_value").lt_eq(col("limit_value")).alias("pass"),
            ])
            .sort(["case_index", "limit_id"], SortMultipleOptions::default())
            .collect()
            .map_err(polars("the limit checks"))
    }
}

/// Nadal's limit on Y/Q for a flange angle `flange_angle` (radians, from
/// the horizontal) and wheel-rail friction `friction`: (tan γ − μ) / (1 +
/// μ·tan γ).
pub fn nadal_limit(flange_angle: f64, friction: f64) -> f64 {
    let t = flange_angle.tan();
    (t - friction) / (1.0 + friction * t)
}

/// The flange angle and friction behind the shipped Nadal limit (seed
/// section 7.3.1 quotes 1.2; 70° and 0.36 give it).
pub const NADAL_SHIPPED: (f64, f64) = (70.0, 0.36);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nadal_formula_gives_the_shipped_limit() {
        // Independent: Nadal's limit is tan(γ − atan μ) (the friction angle
        // taken off the flange angle), the same expression by the tangent
        // of a difference.
        for (g, mu) in [(70.0f64, 0.36f64), (68.0, 0.3), (75.0, 0.5)] {
            let direct = (g.to_radians() - mu.atan()).tan();
            assert!((nadal_limit(g.to_radians(), mu) - direct).abs() < 1e-12);
        }
        let (g, mu) = NADAL_SHIPPED;
        let l = Limits::resolve("limits", None).unwrap();
        let shipped = l
            .limits
            .iter()
            .find(|x| x.quantity == Quantity::DerailmentQuotient)
            .unwrap()
            .max;
        let nadal = nadal_limit(g.to_radians(), mu);
        assert!(
            (nadal - shipped).abs() < 0.005,
            "Nadal at 70°, 0.36 = {nadal:.4}; shipped {shipped}"
        );
        // More friction, a lower limit; a steeper flange, a higher one.
        assert!(nadal_limit(g.to_radians(), 0.5) < nadal);
        assert!(nadal_limit(75f64.to_radians(), mu) > nadal);
    }

    #[test]
    fn shipped_limits_parse_with_sources() {
        let l = Limits::resolve("limits", None).unwrap();
        assert!(l.limits.len() >= 4);
        for q in Quantity::SIMULATED
            .into_iter()
            .chain([Quantity::DerailmentQuotient])
        {
            assert!(l.limits.iter().any(|x| x.quantity == q), "a limit on {q:?}");
        }
        assert!(l.limits.iter().all(|x| !x.source.is_empty()));
        let nadal = l
            .limits
            .iter()
            .find(|x| x.quantity == Quantity::DerailmentQuotient)
            .unwrap();
        assert_eq!(nadal.max, 1.2, "the Nadal limit the seed quotes");
    }

    #[test]
    fn units_convert_and_bad_values_are_named() {
        let text = "name: t\ntitle: t\nlimits:\n  - {id: a, quantity: rail_foot_stress, max: 25000 psi, name: n, source: s}\n";
        assert!(
            Limits::parse(text, "t.yaml").is_err(),
            "psi is not a known unit"
        );
        let text = "name: t\ntitle: t\nlimits:\n  - {id: a, quantity: rail_foot_stress, max: 0.2 GPa, name: n, source: s}\n  - {id: b, quantity: pad_force, max: 150000, name: n, source: s}\n";
        let l = Limits::parse(text, "t.yaml").unwrap();
        assert!((l.limits[0].max - 200.0).abs() < 1e-9, "MPa");
        assert!((l.limits[1].max - 150.0).abs() < 1e-9, "SI number to kN");
        for (bad, path) in [
            ("max: 200 kg", "limits[0].max"),
            ("max: -1 kN", "limits[0].max"),
            ("max: [1]", "limits[0].max"),
            ("source: ''", "limits[0].source"),
        ] {
            let key = bad.split(':').next().unwrap();
            let base = "{id: a, quantity: pad_force, max: 1 kN, name: n, source: s}";
            let spec = base.replace(
                &format!("{key}: {}", if key == "max" { "1 kN" } else { "s" }),
                bad,
            );
            let text = format!("name: t\ntitle: t\nlimits:\n  - {spec}\n");
            let e = Limits::parse(&text, "t.yaml").unwrap_err();
            assert_eq!(e.path, path, "{bad}: {e}");
        }
        let e = Limits::parse(
            "name: t\ntitle: t\nlimits:\n  - {id: a, quantity: speed, max: 1, name: n, source: s}\n",
            "t.yaml",
        )
        .unwrap_err();
        assert!(e.path.contains("quantity"), "{e}");
    }

    #[test]
    fn check_joins_limits_and_flags_exceedance() {
        let l = Limits::parse(
            "name: t\ntitle: t\nlimits:\n  - {id: w, quantity: wheel_rail_force, max: 150 kN, name: n, source: s}\n",
            "t.yaml",
        )
        .unwrap();
        let maxima = df!(
            "case_index" => [0u32, 1, 1],
            "case_id" => ["a", "b", "b"],
            "quantity" => ["wheel_rail_force", "wheel_rail_force", "pad_force"],
            "max_value" => [120.0, 160.0, 70.0],
        )
        .unwrap();
        let c = l.check(&maxima).unwrap();
        assert_eq!(c.height(), 2, "one row per case and limit");
        let pass: Vec<Option<bool>> = c.column("pass").unwrap().bool().unwrap().iter().collect();
        assert_eq!(pass, [Some(true), Some(false)]);
        let u: Vec<Option<f64>> = c
            .column("utilisation_pct")
            .unwrap()
            .f64()
            .unwrap()
            .iter()
            .collect();
        assert!((u[0].unwrap() - 80.0).abs() < 1e-9);
    }
}
