//! The seed paper's findings held as data, for the comparisons in the
//! reduction and the report (seed section 7.2): for each quantity on tangent
//! track, the law it gives for the increase against speed with its r², and
//! the range of the increases ([`SEED_TANGENT`]).

use crate::quantity::Quantity;
use serde::{Deserialize, Serialize};

/// A trend law of increase against speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    /// increase = a + b·v.
    Linear,
    /// increase = a·exp(b·v).
    Exponential,
}

impl Law {
    /// Its name in tables.
    pub fn key(self) -> &'static str {
        match self {
            Law::Linear => "linear",
            Law::Exponential => "exponential",
        }
    }
}

/// What the seed's section 7.2 reports for one quantity on tangent track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeedFinding {
    /// The quantity.
    pub quantity: Quantity,
    /// The trend law of the increase against speed and its r², if given.
    pub law: Option<(Law, f64)>,
    /// The range of the increases, per cent.
    pub range_pct: (f64, f64),
}

/// The seed's tangent-track findings the report sets its results against
/// (seed 7.2.1-7.2.3; the rail stress range is over Fig. 12).
pub const SEED_TANGENT: [SeedFinding; 4] = [
    SeedFinding {
        quantity: Quantity::WheelRailForce,
        law: Some((Law::Exponential, 0.927)),
        range_pct: (10.0, 30.0),
    },
    SeedFinding {
        quantity: Quantity::PadForce,
        law: Some((Law::Linear, 0.97)),
        range_pct: (30.0, 60.0),
    },
    SeedFinding {
        quantity: Quantity::BallastForce,
        law: Some((Law::Linear, 0.964)),
        range_pct: (30.0, 60.0),
    },
    SeedFinding {
        quantity: Quantity::RailFootStress,
        law: None,
        range_pct: (22.0, 42.0),
    },
];

/// The law the seed gives for the increase against speed, if any.
pub fn trend_law(q: Quantity) -> Option<Law> {
    SEED_TANGENT
        .iter()
        .find(|f| f.quantity == q)
        .and_then(|f| f.law)
        .map(|(law, _)| law)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_seed_gives_laws_for_the_three_forces_only() {
        assert_eq!(trend_law(Quantity::WheelRailForce), Some(Law::Exponential));
        assert_eq!(trend_law(Quantity::PadForce), Some(Law::Linear));
        assert_eq!(trend_law(Quantity::BallastForce), Some(Law::Linear));
        for q in Quantity::ALL.into_iter().skip(3) {
            assert_eq!(trend_law(q), None, "{q:?}");
        }
    }
}
