//! The quantities voidtrack records, reduces, reports and limits: one
//! vocabulary for stage 2 (the result rows), stage 3 (the tables), stage 4
//! (the report) and the limits. Each has its key in tables and files, its
//! table unit and SI scale, the dimension a limit on it must have, and its
//! words for reports; and [`trim_number`], how tables and reports write a
//! plain number.

use serde::{Deserialize, Serialize};

/// A quantity the pipeline reports, with the unit of its table columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Wheel-rail normal force per wheel, kN.
    WheelRailForce,
    /// Rail pad force per rail seat (compression), kN.
    PadForce,
    /// Vertical ballast force per sleeper end (compression), kN.
    BallastForce,
    /// Rail foot tension from vertical bending (σ = M/W at the foot), MPa.
    RailFootStress,
    /// Derailment quotient Y/Q per wheel (computed by the full model on curves).
    DerailmentQuotient,
    /// Lateral wheel-rail force |Y| per wheel, kN (full model).
    LateralForce,
    /// Lateral rail pad force |F| per rail seat, kN (full model).
    LateralPadForce,
    /// Lateral ballast force |F| per sleeper end, kN (full model).
    LateralBallastForce,
    /// Rail foot-edge stress from lateral bending, MPa (full model).
    RailLateralStress,
}

impl Quantity {
    /// The quantities the vertical solver gives, in report order.
    pub const SIMULATED: [Quantity; 4] = [
        Quantity::WheelRailForce,
        Quantity::PadForce,
        Quantity::BallastForce,
        Quantity::RailFootStress,
    ];

    /// The lateral quantities the full (3D) model adds, in report order.
    pub const LATERAL: [Quantity; 5] = [
        Quantity::DerailmentQuotient,
        Quantity::LateralForce,
        Quantity::LateralPadForce,
        Quantity::LateralBallastForce,
        Quantity::RailLateralStress,
    ];

    /// All quantities (a limit may name any of them).
    pub const ALL: [Quantity; 9] = [
        Quantity::WheelRailForce,
        Quantity::PadForce,
        Quantity::BallastForce,
        Quantity::RailFootStress,
        Quantity::DerailmentQuotient,
        Quantity::LateralForce,
        Quantity::LateralPadForce,
        Quantity::LateralBallastForce,
        Quantity::RailLateralStress,
    ];

    /// Whether one value is of a wheel (else of a sleeper end or rail seat).
    pub fn of_wheel(self) -> bool {
        matches!(
            self,
            Quantity::WheelRailForce | Quantity::DerailmentQuotient | Quantity::LateralForce
        )
    }

    /// Whether its maximum over the monitored zone is taken along the whole
    /// rail (at every rail node of the zone and under each wheel in it), not
    /// only above the sleepers: the rail stresses.
    pub fn along_rail(self) -> bool {
        matches!(self, Quantity::RailFootStress | Quantity::RailLateralStress)
    }

    /// The name in tables and files (`wheel_rail_force`).
    pub fn key(self) -> &'static str {
        match self {
            Quantity::WheelRailForce => "wheel_rail_force",
            Quantity::PadForce => "pad_force",
            Quantity::BallastForce => "ballast_force",
            Quantity::RailFootStress => "rail_foot_stress",
            Quantity::DerailmentQuotient => "derailment_quotient",
            Quantity::LateralForce => "lateral_force",
            Quantity::LateralPadForce => "lateral_pad_force",
            Quantity::LateralBallastForce => "lateral_ballast_force",
            Quantity::RailLateralStress => "rail_lateral_stress",
        }
    }

    /// The quantity of a table key.
    pub fn from_key(key: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|m| m.key() == key)
    }

    /// The unit of the table values (`kN`, `MPa`, `-`).
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::WheelRailForce
            | Quantity::PadForce
            | Quantity::BallastForce
            | Quantity::LateralForce
            | Quantity::LateralPadForce
            | Quantity::LateralBallastForce => "kN",
            Quantity::RailFootStress | Quantity::RailLateralStress => "MPa",
            Quantity::DerailmentQuotient => "-",
        }
    }

    /// SI per table unit (1e3 for kN).
    pub fn si_per_unit(self) -> f64 {
        match self {
            Quantity::WheelRailForce
            | Quantity::PadForce
            | Quantity::BallastForce
            | Quantity::LateralForce
            | Quantity::LateralPadForce
            | Quantity::LateralBallastForce => 1e3,
            Quantity::RailFootStress | Quantity::RailLateralStress => 1e6,
            Quantity::DerailmentQuotient => 1.0,
        }
    }

    /// The dimension a limit value must have (`None`: a plain number).
    pub fn dimension(self) -> Option<crate::units::Dimension> {
        use crate::units::Dimension;
        match self {
            Quantity::WheelRailForce
            | Quantity::PadForce
            | Quantity::BallastForce
            | Quantity::LateralForce
            | Quantity::LateralPadForce
            | Quantity::LateralBallastForce => Some(Dimension::Force),
            Quantity::RailFootStress | Quantity::RailLateralStress => Some(Dimension::Pressure),
            Quantity::DerailmentQuotient => None,
        }
    }

    /// Words for reports.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::WheelRailForce => "wheel-rail force",
            Quantity::PadForce => "pad force",
            Quantity::BallastForce => "ballast force",
            Quantity::RailFootStress => "rail foot stress",
            Quantity::DerailmentQuotient => "derailment quotient Y/Q",
            Quantity::LateralForce => "lateral wheel-rail force",
            Quantity::LateralPadForce => "lateral pad force",
            Quantity::LateralBallastForce => "lateral ballast force",
            Quantity::RailLateralStress => "rail lateral bending stress",
        }
    }

    /// What one value is of.
    pub fn per(self) -> &'static str {
        match self {
            Quantity::WheelRailForce => "per wheel",
            Quantity::PadForce => "per rail seat",
            Quantity::BallastForce => "per sleeper end",
            Quantity::RailFootStress => "rail foot, vertical bending",
            Quantity::DerailmentQuotient => "per wheel",
            Quantity::LateralForce => "per wheel",
            Quantity::LateralPadForce => "per rail seat",
            Quantity::LateralBallastForce => "per sleeper end",
            Quantity::RailLateralStress => "rail foot edge, lateral bending",
        }
    }
}

/// A number as tables and reports write it: at most six decimals, without
/// trailing zeros (`1200`, `0.36`, `-0` as `0`).
pub fn trim_number(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_trimmed() {
        assert_eq!(trim_number(1200.0), "1200");
        assert_eq!(trim_number(0.36), "0.36");
        assert_eq!(trim_number(1.2000001), "1.2");
        assert_eq!(trim_number(-0.0), "0");
        assert_eq!(trim_number(-1e-9), "0");
    }
}
