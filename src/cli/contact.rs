//! `voidtrack contact geometry|hertz|creep`: the wheel–rail contact module
//! on its own (see `voidtrack::contact`).

use super::Verdict;
use anyhow::{Context, bail};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;
use std::str::FromStr;
use voidtrack::contact::ContactCandidate;
use voidtrack::contact::fastsim::{self, Creepage, FastsimGrid, TangentialPatch};
use voidtrack::contact::geometry::{
    GeometryConfig, Slot, TrackLayout, WheelsetGeometry, WheelsetLayout, WheelsetRow,
    equivalent_conicity,
};
use voidtrack::contact::hertz::{self, Elastic};
use voidtrack::contact::profile::{Profile, ProfileKind, resolve_profile};
use voidtrack::frame::Rail;
use voidtrack::fsio;
use voidtrack::units::{Curvature, Force, Inclination, Length, Pressure};

/// Arguments of `voidtrack contact`.
#[derive(clap::Args)]
pub struct ContactArgs {
    #[command(subcommand)]
    command: ContactCommand,
}

// A negative number after a flag (`--mu -1`, `--xi -0.001`) is its value,
// for its parser to judge, not an unknown flag (the binary joins such
// values only for the first level of subcommands).
#[derive(clap::Subcommand)]
enum ContactCommand {
    /// Contact geometry of a wheelset on its rails over a range of lateral
    /// shifts: a CSV table and the equivalent conicity
    #[command(allow_negative_numbers = true)]
    Geometry(GeometryArgs),
    /// Hertz contact ellipse, approach, maximum pressure and C_H
    #[command(allow_negative_numbers = true)]
    Hertz(HertzArgs),
    /// Creep forces on an elliptic patch (FASTSIM or Kalker's linear theory)
    #[command(allow_negative_numbers = true)]
    Creep(CreepArgs),
}

/// Runs `voidtrack contact`.
pub fn run(args: ContactArgs) -> anyhow::Result<Verdict> {
    match args.command {
        ContactCommand::Geometry(a) => geometry(a),
        ContactCommand::Hertz(a) => hertz(a),
        ContactCommand::Creep(a) => creep(a),
    }
}

// ------------------------------------------------------------ geometry

/// A range of lengths written `FROM..TO`, e.g. `-15mm..15mm`.
#[derive(Clone, Copy, Debug)]
struct LengthRange {
    from: Length,
    to: Length,
}

impl FromStr for LengthRange {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (a, b) = s.split_once("..").ok_or_else(|| {
            format!("\"{s}\" is not a range: write FROM..TO, for example -15mm..15mm")
        })?;
        let from: Length = a.parse().map_err(|e| format!("{e}"))?;
        let to: Length = b.parse().map_err(|e| format!("{e}"))?;
        if to.0 < from.0 {
            return Err(format!(
                "\"{s}\": the end of the range must not be below its start"
            ));
        }
        Ok(LengthRange { from, to })
    }
}

#[derive(clap::Args)]
struct GeometryArgs {
    /// Wheel profile: `s1002` (generated from EN 13715) or a profile file
    /// (.prw SIMPACK, .whl MiniProf, else CSV of lateral,vertical in mm)
    #[arg(long)]
    wheel: String,
    /// Rail profile: `60e1` (generated from EN 13674-1, upright) or a profile
    /// file (.prr SIMPACK, .ban MiniProf, else CSV); a file already inclined
    /// needs `--inclination 0`
    #[arg(long)]
    rail: String,
    /// Rail inclination toward the track centre (1:40, 1 in 20, 0, or an angle)
    #[arg(long, default_value = "1:40")]
    inclination: Inclination,
    /// Track gauge, measured 14 mm below the top of the rails
    #[arg(long, default_value = "1435mm")]
    gauge: Length,
    /// Back-to-back distance of the wheels
    #[arg(long, default_value = "1360mm")]
    back_to_back: Length,
    /// Rolling radius at the taping line
    #[arg(long, default_value = "0.46m")]
    wheel_radius: Length,
    /// Lateral shifts of the wheelset, FROM..TO (track frame: positive to the right)
    #[arg(long, allow_hyphen_values = true)]
    shift: LengthRange,
    /// Step between shifts
    #[arg(long)]
    step: Length,
    /// Amplitude for the printed equivalent conicity
    #[arg(long, default_value = "3mm")]
    amplitude: Length,
    /// The CSV table to write (one row per shift)
    #[arg(long)]
    out: PathBuf,
}

fn load_profile(arg: &str, kind: ProfileKind) -> anyhow::Result<Profile> {
    let flag = if kind == ProfileKind::Wheel {
        "--wheel"
    } else {
        "--rail"
    };
    resolve_profile(arg, kind).with_context(|| format!("{flag} {arg}"))
}

fn geometry(a: GeometryArgs) -> anyhow::Result<Verdict> {
    let wheel = load_profile(&a.wheel, ProfileKind::Wheel)?;
    let rail = load_profile(&a.rail, ProfileKind::Rail)?;
    for p in [&wheel, &rail] {
        for n in &p.notes {
            eprintln!("note: {}: {n}", p.name);
        }
    }
    let config = GeometryConfig {
        track: TrackLayout {
            gauge: a.gauge.0,
            inclination: a.inclination.0,
            ..TrackLayout::default()
        },
        wheelset: WheelsetLayout {
            back_to_back: a.back_to_back.0,
            nominal_radius: a.wheel_radius.0,
            ..WheelsetLayout::default()
        },
        ..GeometryConfig::default()
    };
    let ws = WheelsetGeometry::symmetric(&wheel, &rail, &config)
        .context("setting up the contact geometry")?;
    let rows = ws
        .rigid_table(a.shift.from.0, a.shift.to.0, a.step.0)
        .context("computing the wheelset table")?;
    fsio::write_atomic(&a.out, |w| write_geometry_csv(w, &rows))?;
    println!(
        "wheel {} on rail {} at {}, gauge {:.1} mm, back-to-back {:.1} mm: {} rows written to {}",
        wheel.name,
        rail.name,
        inclination_text(a.inclination.0),
        a.gauge.mm(),
        a.back_to_back.mm(),
        rows.len(),
        a.out.display()
    );
    match equivalent_conicity(&rows, a.amplitude.0) {
        Ok(l) => println!(
            "equivalent conicity at {:.1} mm amplitude: {l:.4}",
            a.amplitude.mm()
        ),
        Err(e) => println!(
            "equivalent conicity at {:.1} mm amplitude: not available ({e})",
            a.amplitude.mm()
        ),
    }
    match rows
        .iter()
        .find(|r| r.shift > 0.0 && r.right.closest().is_some_and(|c| c.slot == Slot::Flange))
    {
        Some(r) => println!(
            "flange contact (right wheel) from a shift of {:.2} mm",
            r.shift * 1e3
        ),
        None => println!("no flange contact in the shifted range"),
    }
    Ok(Verdict::Pass)
}

fn inclination_text(angle: f64) -> String {
    if angle <= 0.0 {
        "no inclination".to_string()
    } else {
        format!("inclination 1:{:.0}", 1.0 / angle.tan())
    }
}

/// CSV columns (lengths on profiles in each wheel's pair frame: lateral
/// positive toward the field side, see `voidtrack::contact`).
fn write_geometry_csv(w: &mut dyn Write, rows: &[WheelsetRow]) -> std::io::Result<()> {
    let mut header = vec![
        "shift_mm".to_string(),
        "roll_mrad".to_string(),
        "vertical_mm".to_string(),
        "delta_r_mm".to_string(),
    ];
    for side in ["left", "right"] {
        for col in [
            "contact",
            "wheel_y_mm",
            "rail_y_mm",
            "radius_mm",
            "angle_deg",
            "curv_a_per_m",
            "curv_b_per_m",
            "rail_curv_per_m",
            "wheel_curv_per_m",
            "c_h_n_per_m1p5",
            "second_contact",
            "second_clearance_mm",
            "second_wheel_y_mm",
            "second_angle_deg",
        ] {
            header.push(format!("{side}_{col}"));
        }
    }
    let mut out = csv::Writer::from_writer(w);
    out.write_record(&header)?;
    for r in rows {
        let mut rec = vec![
            format!("{:.4}", r.shift * 1e3),
            format!("{:.6}", r.roll * 1e3),
            format!("{:.6}", r.vertical * 1e3),
            r.rolling_radius_difference()
                .map_or(String::new(), |d| format!("{:.6}", d * 1e3)),
        ];
        for rail in Rail::BOTH {
            let c = r.side(rail);
            let main = c.closest();
            rec.extend(candidate_fields(main));
            match c.second() {
                Some(s) => rec.extend([
                    s.slot.name().to_string(),
                    format!("{:.6}", s.gap * 1e3),
                    format!("{:.4}", s.wheel_lateral * 1e3),
                    format!("{:.4}", s.contact_angle.to_degrees()),
                ]),
                None => rec.extend([String::new(), String::new(), String::new(), String::new()]),
            }
        }
        out.write_record(&rec)?;
    }
    out.flush()
}

fn candidate_fields(c: Option<&ContactCandidate>) -> Vec<String> {
    match c {
        None => vec![String::new(); 10],
        Some(c) => vec![
            c.slot.name().to_string(),
            format!("{:.4}", c.wheel_lateral * 1e3),
            format!("{:.4}", c.rail_lateral * 1e3),
            format!("{:.5}", c.rolling_radius * 1e3),
            format!("{:.4}", c.contact_angle.to_degrees()),
            format!("{:.5}", c.curvature_a),
            format!("{:.5}", c.curvature_b),
            format!("{:.5}", c.rail_curvature),
            format!("{:.5}", c.wheel_curvature),
            format!("{:.6e}", c.c_h),
        ],
    }
}

// --------------------------------------------------------------- hertz

/// A wheel lateral radius: a length (negative: concave) or `flat`.
#[derive(Clone, Copy, Debug)]
struct LateralRadius(Option<f64>);

impl FromStr for LateralRadius {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.trim().eq_ignore_ascii_case("flat") {
            return Ok(LateralRadius(None));
        }
        let l: Length = s
            .parse()
            .map_err(|e| format!("{e}; or write `flat` for a flat (conical) tread"))?;
        Ok(LateralRadius(Some(l.0)))
    }
}

#[derive(clap::Args)]
struct HertzArgs {
    /// Wheel rolling radius
    #[arg(long)]
    wheel_radius: Length,
    /// Rail crown (lateral) radius
    #[arg(long)]
    rail_radius: Length,
    /// Wheel lateral (profile) radius: convex positive, concave negative, or `flat`
    #[arg(long, default_value = "flat", allow_hyphen_values = true)]
    wheel_lateral_radius: LateralRadius,
    /// Normal load
    #[arg(long)]
    load: Force,
    /// Young's modulus of wheel and rail
    #[arg(long, default_value = "210GPa")]
    young: Pressure,
    /// Poisson's ratio of wheel and rail
    #[arg(long, default_value_t = 0.3)]
    poisson: f64,
    /// Print JSON {"a_mm", "b_mm", "approach_mm", "p0_mpa", "c_h_n_per_m1p5"}
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct HertzJson {
    a_mm: f64,
    b_mm: f64,
    approach_mm: f64,
    p0_mpa: f64,
    c_h_n_per_m1p5: f64,
}

fn hertz(a: HertzArgs) -> anyhow::Result<Verdict> {
    let elastic = Elastic {
        young: a.young.0,
        poisson: a.poisson,
    };
    // Validates radii and materials with their messages.
    hertz::hertz_constant_radii(
        a.wheel_radius.0,
        a.rail_radius.0,
        a.wheel_lateral_radius.0,
        &elastic,
    )?;
    let (ca, cb) =
        hertz::curvatures_from_radii(a.wheel_radius.0, a.rail_radius.0, a.wheel_lateral_radius.0);
    let p = hertz::hertz_patch(ca, cb, a.load.0, &elastic)?;
    let out = HertzJson {
        a_mm: p.a * 1e3,
        b_mm: p.b * 1e3,
        approach_mm: p.approach * 1e3,
        p0_mpa: p.p0 * 1e-6,
        c_h_n_per_m1p5: p.c_h,
    };
    if a.json {
        println!("{}", serde_json::to_string(&out)?);
    } else {
        println!("semi-axis a (rolling direction) {:.4} mm", out.a_mm);
        println!("semi-axis b (lateral)           {:.4} mm", out.b_mm);
        println!("approach                        {:.5} mm", out.approach_mm);
        println!("maximum pressure p0             {:.1} MPa", out.p0_mpa);
        println!(
            "C_H (N = C_H δ^1.5)             {:.4e} N/m^1.5",
            out.c_h_n_per_m1p5
        );
    }
    Ok(Verdict::Pass)
}

// --------------------------------------------------------------- creep

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum CreepMethod {
    /// Kalker's FASTSIM (simplified theory, saturates at μN)
    Fastsim,
    /// Kalker's linear theory (no saturation)
    Linear,
}

#[derive(clap::Args)]
struct CreepArgs {
    /// Contact ellipse semi-axis along the rolling direction
    #[arg(long)]
    a: Length,
    /// Contact ellipse semi-axis across
    #[arg(long)]
    b: Length,
    /// Normal load
    #[arg(long)]
    load: Force,
    /// Coefficient of friction
    #[arg(long)]
    mu: f64,
    /// Poisson's ratio
    #[arg(long, default_value_t = 0.28)]
    poisson: f64,
    /// Shear modulus
    #[arg(long, default_value = "82GPa")]
    shear_modulus: Pressure,
    /// Longitudinal creepage ξ
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    xi: f64,
    /// Lateral creepage η
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    eta: f64,
    /// Spin creepage φ (1/m)
    #[arg(long, default_value = "0/m", allow_hyphen_values = true)]
    spin: Curvature,
    /// Method
    #[arg(long, value_enum, default_value_t = CreepMethod::Fastsim)]
    method: CreepMethod,
    /// FASTSIM grid, NXxNY: elements per strip along the rolling direction x strips
    #[arg(long)]
    grid: Option<FastsimGrid>,
    /// Print JSON {"fx_n", "fy_n", "mz_nm"}
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct CreepJson {
    fx_n: f64,
    fy_n: f64,
    mz_nm: f64,
}

fn creep(a: CreepArgs) -> anyhow::Result<Verdict> {
    let patch = TangentialPatch {
        a: a.a.0,
        b: a.b.0,
        normal_load: a.load.0,
        friction: a.mu,
        shear_modulus: a.shear_modulus.0,
        poisson: a.poisson,
    };
    let c = Creepage {
        longitudinal: a.xi,
        lateral: a.eta,
        spin: a.spin.0,
    };
    patch.validate()?;
    c.validate()?;
    if a.method == CreepMethod::Linear && a.grid.is_some() {
        bail!("--grid applies to --method fastsim only");
    }
    let f = match a.method {
        CreepMethod::Fastsim => fastsim::fastsim_checked(&patch, &c, &a.grid.unwrap_or_default())?,
        CreepMethod::Linear => fastsim::linear(&patch, &c),
    };
    let out = CreepJson {
        fx_n: f.fx,
        fy_n: f.fy,
        mz_nm: f.mz,
    };
    if a.json {
        println!("{}", serde_json::to_string(&out)?);
    } else {
        println!("F_x {:.2} N", out.fx_n);
        println!("F_y {:.2} N", out.fy_n);
        println!("M_z {:.4} N m", out.mz_nm);
    }
    Ok(Verdict::Pass)
}
