//! The physical range of the numeric input fields, in one place: the
//! documented range is the validation. Each parser checks its fields
//! against these items ([`crate::config::Checker::range`]), and the
//! README's table of input ranges is generated from [`every`] and checked
//! against it by a test, so the two cannot drift apart. The input files'
//! fields have their own modules: [`vehicle`], [`track`], [`standard`]
//! (standards and limits), [`degrade`] (the EN 13848-5 levels, the
//! traffic, the horizon) and [`profile`] (measured wheel and rail
//! profiles); [`every`] is all of them. A `*` in a field
//! stands for any one name (`bodies[].inertia.*`), `[]` for any index.
//!
//! Bounds are inclusive and in SI units, except the [`degrade`] ones that
//! say their unit (mm, MGT per year, passages per day, years, as the files
//! write them); `text` is how people read them.
//! A value outside is an input error (exit 2) naming the file, the field
//! and this range, never a run that ignores it or runs without end.

pub mod degrade;
pub mod profile;
pub mod standard;
pub mod track;
pub mod vehicle;

/// The allowed range of one numeric input field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The field as the input files name it (`speed`, `voids[].gap`).
    pub field: &'static str,
    /// Where the field is read.
    pub input: &'static str,
    /// Smallest allowed, SI (inclusive).
    pub min: f64,
    /// Largest allowed, SI (inclusive).
    pub max: f64,
    /// The range for people, in the unit the files use.
    pub text: &'static str,
    /// Why these bounds.
    pub why: &'static str,
}

impl Range {
    /// Whether `value` is allowed (NaN and infinities are not).
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }

    /// The error message for `got` (already written with its unit).
    pub fn message(&self, got: &str) -> String {
        format!("must be {}; got {got}", self.text)
    }
}

/// A value as a message quotes it: `12.5 mm`, to 12 significant digits
/// (a unit conversion's last bit does not show: `40 deg`, not
/// `40.00000000000001 deg`), in exponent form beyond 1e15 and below 1e-6
/// (`1e308 mm`); an infinite value (a number too large to represent once
/// converted to SI) or NaN in words, so that no message prints `inf` or
/// `NaN`.
pub fn shown(value: f64, unit: &str) -> String {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    if value.is_nan() {
        "not a number".to_string()
    } else if value.is_infinite() {
        format!(
            "{}a value too large to represent{u}",
            if value < 0.0 { "minus " } else { "" }
        )
    } else {
        let v: f64 = format!("{value:.11e}").parse().unwrap_or(value);
        if v != 0.0 && !(1e-6..1e15).contains(&v.abs()) {
            format!("{v:e}{u}")
        } else {
            format!("{v}{u}")
        }
    }
}

/// The forward speed of a case.
pub const SPEED: Range = Range {
    field: "speed",
    input: "case",
    min: 0.0,
    max: 150.0,
    text: "0 to 540 km/h (0 to 150 m/s)",
    why: "above the fastest trains in service; 0 only with a duration",
};

/// The time step of a case.
pub const DT: Range = Range {
    field: "dt",
    input: "case",
    min: 1e-6,
    max: 1e-3,
    text: "1 µs to 1 ms",
    why: "below 1 µs a passage takes millions of steps; above 1 ms the contact and pad dynamics are not resolved",
};

/// The ballast stiffness per sleeper end.
pub const BALLAST_STIFFNESS: Range = Range {
    field: "ballast_stiffness",
    input: "case, site, study, static/receptance --ballast-stiffness",
    min: 1e6,
    max: 1e9,
    text: "1 to 1000 kN/mm",
    why: "soft formation is about 10 kN/mm, frozen or slab-like support a few hundred",
};

/// A void gap.
pub const GAP: Range = Range {
    field: "gap, voids[].gap",
    input: "case, site, study, layout CSV",
    min: 0.0,
    max: 0.1,
    text: "0 to 100 mm",
    why: "a void meter reads a few mm to a few tens of mm; 100 mm is a sleeper hanging free",
};

/// A duration (zero-speed runs).
pub const DURATION: Range = Range {
    field: "duration",
    input: "case",
    min: 1e-4,
    max: 60.0,
    text: "0.1 ms to 60 s",
    why: "one passage over a flexible section lasts a few seconds",
};

/// A curve radius.
pub const RADIUS: Range = Range {
    field: "radius",
    input: "case, site, study, check",
    min: 100.0,
    max: 1e5,
    text: "100 m to 100 km (or tangent)",
    why: "below 100 m is tramway or yard track outside the sleeper standards; above 100 km a curve is tangent track",
};

/// The cant of a curve.
pub const CANT: Range = Range {
    field: "cant",
    input: "case, site, study",
    min: 0.0,
    max: 0.2,
    text: "0 to 200 mm",
    why: "the largest cant in main-line service is 180 to 200 mm",
};

/// The length of a curve's transition.
pub const TRANSITION: Range = Range {
    field: "transition",
    input: "case",
    min: 0.0,
    max: 1000.0,
    text: "0 to 1000 m",
    why: "main-line transitions are tens to a few hundred metres",
};

/// The wheel-rail friction coefficient.
pub const FRICTION: Range = Range {
    field: "friction",
    input: "case, hunting --friction",
    min: 0.0,
    max: 1.0,
    text: "0 to 1",
    why: "dry steel on steel is about 0.3 to 0.6",
};

/// The lead-in of the rigid curved track before the flexible section.
pub const LEAD_IN: Range = Range {
    field: "lead_in",
    input: "case",
    min: 0.0,
    max: 1000.0,
    text: "0 to 1000 m",
    why: "enough to settle the curving; longer only costs time",
};

/// The initial lateral offset of the wheelsets.
pub const INITIAL_OFFSET: Range = Range {
    field: "initial_offset",
    input: "case",
    min: -0.01,
    max: 0.01,
    text: "-10 to 10 mm",
    why: "the flangeway clearance is about 7 to 10 mm",
};

/// The vehicle's start position relative to the first rail node.
pub const START_POSITION: Range = Range {
    field: "start_position",
    input: "case",
    min: -2000.0,
    max: 0.0,
    text: "at most 2000 m before the flexible section, and before the end of the run",
    why: "a start beyond the track runs no step; a start kilometres before it only runs rigid track",
};

/// The number of sleepers of the flexible section.
pub const SLEEPERS: Range = Range {
    field: "sleepers",
    input: "case, study, static/receptance --sleepers",
    min: 5.0,
    max: 2000.0,
    text: "5 to 2000",
    why: "the monitored zone needs the section longer than 2 × 1.25·π·L; 2000 sleepers is 1.3 km",
};

/// Rail elements per sleeper bay.
pub const ELEMENTS_PER_BAY: Range = Range {
    field: "elements_per_bay",
    input: "case, study, static/receptance --elements-per-bay",
    min: 1.0,
    max: 32.0,
    text: "1 to 32",
    why: "8 to 12 is the seed's FE rail; beyond 32 the mesh is finer than the contact patch",
};

/// A constant moving load (`--vehicle load:FORCE`).
pub const MOVING_LOAD: Range = Range {
    field: "load",
    input: "simulate --vehicle load:FORCE",
    min: 1.0,
    max: 1e6,
    text: "1 N to 1 MN per rail (> 0)",
    why: "a wheel load pushes the rail down; the heaviest wheel loads are about 200 kN",
};

/// A rail inclination.
pub const INCLINATION: Range = Range {
    field: "rail.inclination",
    input: "track",
    min: 0.0,
    max: 0.2,
    text: "0 to 0.2 rad (upright to 1:5; 1:20 and 1:40 are usual)",
    why: "rails are inclined 1:20 or 1:40, or set upright",
};

/// A line speed.
pub const LINE_SPEED: Range = Range {
    field: "line_speed",
    input: "site",
    min: 0.1,
    max: 150.0,
    text: "0.1 to 150 m/s (above 0, up to 540 km/h)",
    why: "a permissible speed is above zero and below the fastest lines",
};

/// A speed of the hunting search.
pub const HUNTING_SPEED: Range = Range {
    field: "from, to",
    input: "hunting",
    min: 1.0,
    max: 150.0,
    text: "1 to 150 m/s (3.6 to 540 km/h), from below to",
    why: "a critical speed is searched between a lower and a higher speed",
};

/// The ranges of cases, studies, sites and flags, in the order of the
/// README's table.
pub const ALL: &[Range] = &[
    SPEED,
    DT,
    DURATION,
    START_POSITION,
    BALLAST_STIFFNESS,
    GAP,
    SLEEPERS,
    ELEMENTS_PER_BAY,
    RADIUS,
    CANT,
    TRANSITION,
    LEAD_IN,
    INITIAL_OFFSET,
    FRICTION,
    MOVING_LOAD,
    LINE_SPEED,
    HUNTING_SPEED,
    WORK,
    CASES,
    TASKS,
    FREQUENCY,
    RECEPTANCE_WORK,
];

/// The most work one case may take unless raised: time steps × degrees
/// of freedom (DOF-steps). The seed's cases take 2·10⁷ (vertical) to 10⁸
/// (full 3D, 50 sleepers); 10¹⁰ is a hundred times the largest, about an
/// hour of one core.
pub const WORK: Range = Range {
    field: "max_work",
    input: "case, study, simulate --max-work",
    min: 1.0,
    max: 1e13,
    text: "1 to 1e13 DOF-steps (default 1e10)",
    why: "a case beyond the default is refused with its estimate before it starts; raise the limit for a deliberate long run",
};

/// The most cases a study may plan (`max_cases`): counted from its matrix
/// before any case is made. 5000 cases of the default section are about a
/// day on two cores (assumption of this program).
pub const CASES: Range = Range {
    field: "max_cases",
    input: "study",
    min: 1.0,
    max: 1e7,
    text: "1 to 10 000 000 cases (default 5000)",
    why: "counted from the matrix (points × layouts and nominal twin) before any case is made; a study beyond it is refused with its count",
};

/// The default of [`CASES`].
pub const DEFAULT_MAX_CASES: usize = 5000;

/// Slurm array tasks of `voidtrack slurm --tasks`: Slurm's `MaxArraySize`
/// may not exceed 4 000 001 (array indices 0 to 4 000 000; its default is
/// 1001).
pub const TASKS: Range = Range {
    field: "--tasks",
    input: "slurm",
    min: 1.0,
    max: 4_000_001.0,
    text: "1 to 4 000 001 array tasks",
    why: "Slurm's largest MaxArraySize; more tasks than cases leave some without a case (a note says how many)",
};

/// A frequency of the receptance sweep.
pub const FREQUENCY: Range = Range {
    field: "--from, --to, --step",
    input: "receptance",
    min: 0.01,
    max: 20000.0,
    text: "0.01 Hz to 20 kHz, --from below --to",
    why: "track receptance is measured from a few Hz to a few kHz; the beam model ends well below 20 kHz",
};

/// The most work of a receptance sweep unless raised: frequencies ×
/// degrees of freedom (one complex solve per frequency). The default sweep
/// (10 to 2000 Hz in 5 Hz steps on 50 sleepers) is 1e6.
pub const RECEPTANCE_WORK: Range = Range {
    field: "--max-work",
    input: "receptance",
    min: 1.0,
    max: 1e11,
    text: "1 to 1e11 frequency-DOFs (default 1e8)",
    why: "a sweep beyond the default is refused with its estimate before it starts",
};

/// The default of [`RECEPTANCE_WORK`].
pub const DEFAULT_RECEPTANCE_WORK: f64 = 1e8;

/// The default of [`WORK`].
pub const DEFAULT_MAX_WORK: f64 = 1e10;

/// Every range: [`ALL`], then the vehicle, track, standard and limits
/// files', the degradation's and the measured profiles'.
pub fn every() -> impl Iterator<Item = &'static Range> {
    ALL.iter()
        .chain(vehicle::ALL)
        .chain(track::ALL)
        .chain(standard::ALL)
        .chain(degrade::ALL)
        .chain(profile::ALL)
}

/// The README's table of [`every`] range (Markdown).
pub fn table() -> String {
    let mut out = String::from("| field | in | allowed | why |\n|---|---|---|---|\n");
    for r in every() {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            r.field, r.input, r.text, r.why
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_range_is_a_finite_interval_with_its_text() {
        for r in every() {
            assert!(
                r.min.is_finite() && r.max.is_finite() && r.min < r.max,
                "{r:?}"
            );
            assert!(r.contains(r.min) && r.contains(r.max), "{r:?}");
            assert!(!r.contains(f64::NAN) && !r.contains(f64::INFINITY), "{r:?}");
            assert!(!r.text.is_empty() && !r.why.is_empty(), "{r:?}");
        }
        assert!(WORK.contains(DEFAULT_MAX_WORK));
        assert!(CASES.contains(DEFAULT_MAX_CASES as f64));
        assert!(RECEPTANCE_WORK.contains(DEFAULT_RECEPTANCE_WORK));
    }

    #[test]
    fn a_shown_value_has_twelve_significant_digits_and_no_inf_or_nan() {
        assert_eq!(shown(40.00000000000001, "deg"), "40 deg");
        assert_eq!(shown(0.1 + 0.2, "mm"), "0.3 mm");
        assert_eq!(shown(-12.5, "mm"), "-12.5 mm");
        assert_eq!(shown(1e308, "mm"), "1e308 mm");
        assert_eq!(shown(2.5e-9, "m"), "2.5e-9 m");
        assert_eq!(shown(0.0, ""), "0");
        assert_eq!(shown(123456.789, "N"), "123456.789 N");
        assert_eq!(shown(f64::NAN, "mm"), "not a number");
        assert_eq!(
            shown(f64::NEG_INFINITY, "m"),
            "minus a value too large to represent m"
        );
    }

    #[test]
    fn the_readme_lists_exactly_these_ranges() {
        let readme = include_str!("../../README.md");
        assert!(
            readme.contains(&table()),
            "README.md's table of input ranges differs from src/ranges/; put this table there:\n{}",
            table()
        );
    }
}
