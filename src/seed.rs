//! The seed paper's findings held as data, for the comparisons in the
//! reduction and the report (seed section 7.2): the laws it gives for the
//! increase of each quantity against speed.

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

/// The law the seed gives for the increase against speed, if any.
pub fn trend_law(q: Quantity) -> Option<Law> {
    match q {
        Quantity::WheelRailForce => Some(Law::Exponential),
        Quantity::PadForce | Quantity::BallastForce => Some(Law::Linear),
        _ => None,
    }
}
