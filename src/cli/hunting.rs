//! `voidtrack hunting`: the linear and nonlinear critical (hunting) speeds
//! of a vehicle on straight track by the EN 14363 criterion on ΣY
//! (`voidtrack::solver::stability`), the limit-cycle amplitude and ΣY
//! r.m.s. against speed (a table, `--json`, and with `--out` a CSV and two
//! SVG figures), and the equivalent conicity of its wheel-rail pair.

use super::Verdict;
use anyhow::Context;
use std::path::PathBuf;
use voidtrack::case::build::stability_setup;
use voidtrack::contact::ProfileKind;
use voidtrack::contact::profile::resolve_profile;
use voidtrack::embedded::{Kind, resolve};
use voidtrack::fsio::{write_atomic, write_bytes_atomic};
use voidtrack::report::plot::{self, Chart, Line, Marker, Series};
use voidtrack::solver::stability::{
    HuntingRun, SMALL_OFFSET, Search, equivalent_conicities, flange_contact_shift, search,
};
use voidtrack::track::TrackParams;
use voidtrack::units::Speed;
use voidtrack::vehicle::Vehicle;

/// Arguments of `voidtrack hunting`.
#[derive(clap::Args, Debug)]
pub struct HuntingArgs {
    /// Vehicle (built-in name or path).
    #[arg(long, default_value = "class91")]
    pub vehicle: String,
    /// Track file (for the rail inclination and head height).
    #[arg(long, default_value = voidtrack::embedded::DEFAULT_TRACK)]
    pub track: String,
    /// Wheel profile: s1002 or a profile file.
    #[arg(long, default_value = voidtrack::embedded::DEFAULT_WHEEL_PROFILE)]
    pub wheel: String,
    /// Rail profile: 60e1 or a profile file.
    #[arg(long, default_value = voidtrack::embedded::DEFAULT_RAIL_PROFILE)]
    pub rail: String,
    /// Friction coefficient.
    #[arg(long, default_value_t = voidtrack::case::DEFAULT_FRICTION)]
    pub friction: f64,
    /// Lowest speed searched.
    #[arg(long, default_value = "60km/h")]
    pub from: Speed,
    /// Highest speed searched.
    #[arg(long, default_value = "400km/h")]
    pub to: Speed,
    /// Spacing of the speeds of the sweep (from --from to --to); each
    /// critical speed is then refined by bisection to 1 km/h.
    #[arg(long, default_value = "20km/h")]
    pub step: Speed,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Folder for hunting.csv (one row per run of the sweeps) and the
    /// figures hunting-amplitude.svg and hunting-sum-y.svg.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One run as the JSON and the CSV give it.
#[derive(serde::Serialize)]
struct RunRow {
    speed_kmh: f64,
    offset_mm: f64,
    amplitude_mm: f64,
    sum_y_rms_kn: f64,
    limit_kn: f64,
    frequency_hz: Option<f64>,
    growth: f64,
    decays: bool,
    stable: bool,
}

impl RunRow {
    fn of(r: &HuntingRun) -> RunRow {
        RunRow {
            speed_kmh: r.speed * 3.6,
            offset_mm: r.offset * 1e3,
            amplitude_mm: r.amplitude * 1e3,
            sum_y_rms_kn: r.sum_y_rms * 1e-3,
            limit_kn: r.limit * 1e-3,
            frequency_hz: r.frequency,
            growth: r.growth,
            decays: r.decays,
            stable: r.stable,
        }
    }
}

/// One conicity value of the JSON.
#[derive(serde::Serialize)]
struct ConicityRow {
    amplitude_mm: f64,
    conicity: f64,
}

/// The `--json` object.
#[derive(serde::Serialize)]
struct HuntingJson {
    vehicle: String,
    wheel: String,
    rail: String,
    rail_inclination: String,
    conicity: Vec<ConicityRow>,
    flange_contact_mm: f64,
    small_offset_mm: f64,
    limit_kn: f64,
    linear_critical_speed_kmh: Option<f64>,
    critical_speed_kmh: Option<f64>,
    /// Every run: the two sweeps and the bisections, by offset then speed.
    runs: Vec<RunRow>,
}

/// Runs `voidtrack hunting`.
pub fn run(a: HuntingArgs) -> anyhow::Result<Verdict> {
    let r = &voidtrack::ranges::HUNTING_SPEED;
    for (flag, v) in [("--from", a.from), ("--to", a.to)] {
        if !r.contains(v.0) {
            anyhow::bail!("{flag} {}", r.message(&format!("{:.1} km/h", v.kmh())));
        }
    }
    let f = &voidtrack::ranges::FRICTION;
    if !f.contains(a.friction) {
        anyhow::bail!(
            "--friction {}",
            f.message(&voidtrack::ranges::shown(a.friction, ""))
        );
    }
    if a.from.0 >= a.to.0 {
        anyhow::bail!(
            "--from {:.1} km/h must be below --to {:.1} km/h: the search runs from the lower speed up",
            a.from.kmh(),
            a.to.kmh()
        );
    }
    let steps = (a.to.0 - a.from.0) / a.step.0;
    if !(a.step.0 > 0.0 && steps <= 100.0) {
        anyhow::bail!(
            "--step {:.1} km/h: give a positive speed step of at most 1/100 of --to minus --from ({:.1} km/h), so the sweep has at most 100 speeds",
            a.step.kmh(),
            (a.to.0 - a.from.0) * 3.6
        );
    }
    let tsrc = resolve(Kind::Track, &a.track)?;
    let params = TrackParams::from_yaml(&tsrc.text, &tsrc.origin)?;
    let vehicle = Vehicle::resolve(&a.vehicle)?;
    let wheel = resolve_profile(&a.wheel, ProfileKind::Wheel)
        .with_context(|| format!("--wheel {}", a.wheel))?;
    let rail = resolve_profile(&a.rail, ProfileKind::Rail)
        .with_context(|| format!("--rail {}", a.rail))?;
    let setup = stability_setup(&vehicle, &params, &wheel, &rail, a.friction)?;
    let fv = &setup.vehicle;
    let inclination = format!("1:{:.0}", 1.0 / params.rail.inclination.0.tan());
    let amplitudes = [1.0, 2.0, 3.0, 4.0, 6.0];
    let conicity =
        equivalent_conicities(fv, &wheel, &rail, &params, &amplitudes.map(|a| a * 1e-3))?;
    let flange = flange_contact_shift(fv, &wheel, &rail, &params)?.with_context(|| {
        format!(
            "{} on {}: the wheel does not reach its flange within 15 mm of lateral shift; no flange-contact offset for the nonlinear test",
            wheel.name, rail.name
        )
    })?;
    let n = steps.floor() as usize;
    let mut speeds: Vec<f64> = (0..=n).map(|k| a.from.0 + k as f64 * a.step.0).collect();
    if a.to.0 - speeds[n] > 1e-9 {
        speeds.push(a.to.0);
    }
    let s = search(fv, &setup.contact, &setup.track, flange, &speeds, 1.0 / 3.6)?;
    let limit = s.large.first().map_or(f64::NAN, |r| r.limit);
    if let Some(dir) = &a.out {
        write_outputs(dir, &fv.name, &s, limit)?;
    }
    if a.json {
        let out = HuntingJson {
            vehicle: fv.name.clone(),
            wheel: wheel.name.clone(),
            rail: rail.name.clone(),
            rail_inclination: inclination,
            conicity: amplitudes
                .iter()
                .zip(&conicity)
                .map(|(&amplitude_mm, &conicity)| ConicityRow {
                    amplitude_mm,
                    conicity,
                })
                .collect(),
            flange_contact_mm: flange * 1e3,
            small_offset_mm: SMALL_OFFSET * 1e3,
            limit_kn: limit * 1e-3,
            linear_critical_speed_kmh: s.linear.map(|v| v * 3.6),
            critical_speed_kmh: s.nonlinear.map(|v| v * 3.6),
            runs: {
                let mut all: Vec<&HuntingRun> = s
                    .small
                    .iter()
                    .chain(&s.large)
                    .chain(&s.refinements)
                    .collect();
                all.sort_by(|a, b| {
                    a.offset
                        .total_cmp(&b.offset)
                        .then(a.speed.total_cmp(&b.speed))
                });
                all.into_iter().map(RunRow::of).collect()
            },
        };
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(Verdict::Pass);
    }
    print!(
        "equivalent conicity of {} on {} at {inclination}:",
        wheel.name, rail.name
    );
    for (amp, c) in amplitudes.iter().zip(conicity) {
        print!("  {amp:.0} mm {c:.3}");
    }
    println!();
    print_table(&s, flange, limit, &fv.name);
    Ok(Verdict::Pass)
}

/// The readable table and the two critical speeds.
fn print_table(s: &Search, flange: f64, limit: f64, name: &str) {
    println!(
        "flange contact at {:.1} mm of lateral shift; EN 14363 limit of the 100 m r.m.s. of the sum of guiding forces: {:.1} kN",
        flange * 1e3,
        limit * 1e-3
    );
    println!(
        "   speed | from {:.1} mm: growth      | from {:.1} mm: amplitude  ΣY rms    f0   EN 14363",
        SMALL_OFFSET * 1e3,
        flange * 1e3
    );
    for (sm, lg) in s.small.iter().zip(&s.large) {
        println!(
            "  {:>6.1} | {:>6.2} {:<13} | {:>7.2} mm {:>6.1} kN {:>5} {}",
            sm.speed * 3.6,
            sm.growth,
            if sm.decays {
                "decays"
            } else {
                "does not decay"
            },
            lg.amplitude * 1e3,
            lg.sum_y_rms * 1e-3,
            lg.frequency.map_or("-".into(), |f| format!("{f:.1}")),
            if lg.stable { "stable" } else { "unstable" }
        );
    }
    match s.linear {
        Some(v) => println!(
            "linear critical speed of {name} (a {:.1} mm offset no longer decays): {:.0} km/h ({:.0} mph)",
            SMALL_OFFSET * 1e3,
            v * 3.6,
            v / 0.44704
        ),
        None => println!("linear critical speed of {name}: not within the speeds searched"),
    }
    match s.nonlinear {
        Some(v) => println!(
            "critical (hunting) speed of {name} by EN 14363 (a limit cycle from flange contact exceeds the ΣY limit): {:.0} km/h ({:.0} mph)",
            v * 3.6,
            v / 0.44704
        ),
        None if s.large.first().is_some_and(|r| !r.stable) => {
            println!(
                "critical (hunting) speed of {name} by EN 14363: below the lowest speed searched"
            )
        }
        None => println!(
            "critical (hunting) speed of {name} by EN 14363: above {:.0} km/h (stable at every speed searched)",
            s.large.last().map_or(0.0, |r| r.speed * 3.6)
        ),
    }
}

/// hunting.csv and the two figures in `dir`.
fn write_outputs(dir: &std::path::Path, name: &str, s: &Search, limit: f64) -> anyhow::Result<()> {
    write_atomic(&dir.join("hunting.csv"), |w| {
        writeln!(
            w,
            "speed_kmh,offset_mm,amplitude_mm,sum_y_rms_kn,limit_kn,frequency_hz,growth,decays,stable"
        )?;
        for r in s.small.iter().chain(&s.large).map(RunRow::of) {
            writeln!(
                w,
                "{:.3},{:.3},{:.4},{:.3},{:.3},{},{:.4},{},{}",
                r.speed_kmh,
                r.offset_mm,
                r.amplitude_mm,
                r.sum_y_rms_kn,
                r.limit_kn,
                r.frequency_hz.map_or(String::new(), |f| format!("{f:.3}")),
                r.growth,
                r.decays,
                r.stable
            )?;
        }
        Ok(())
    })?;
    let series = |runs: &[HuntingRun], f: fn(&HuntingRun) -> f64, label: String, i: usize| {
        let mut s = Series::points(
            Some(label),
            runs.iter().map(|r| (r.speed * 3.6, f(r))).collect(),
            plot::colour(i),
            Marker::nth(i),
            true,
        );
        s.line = Line::Solid;
        s
    };
    let offset = |runs: &[HuntingRun]| runs.first().map_or(0.0, |r| r.offset * 1e3);
    let mut amp = Chart::new(
        format!("{name}: limit-cycle amplitude on straight track (last 100 m of the run)"),
        "speed (km/h)",
        "largest wheelset lateral displacement (mm)",
    );
    amp.series.push(series(
        &s.large,
        |r| r.amplitude * 1e3,
        format!("from {:.1} mm (flange contact)", offset(&s.large)),
        0,
    ));
    amp.series.push(series(
        &s.small,
        |r| r.amplitude * 1e3,
        format!("from {:.1} mm", offset(&s.small)),
        1,
    ));
    let mut sum_y = Chart::new(
        format!("{name}: EN 14363 instability criterion, 100 m r.m.s. of ΣY (f0 ± 2 Hz)"),
        "speed (km/h)",
        "ΣY r.m.s. (kN)",
    );
    sum_y.series.push(series(
        &s.large,
        |r| r.sum_y_rms * 1e-3,
        format!("from {:.1} mm (flange contact)", offset(&s.large)),
        0,
    ));
    sum_y.series.push(series(
        &s.small,
        |r| r.sum_y_rms * 1e-3,
        format!("from {:.1} mm", offset(&s.small)),
        1,
    ));
    let xs: Vec<f64> = s.large.iter().map(|r| r.speed * 3.6).collect();
    if let (Some(&x0), Some(&x1)) = (xs.first(), xs.last()) {
        sum_y.series.push(Series::line(
            Some(format!("limit (10 + 2Q0/3)/2 = {:.1} kN", limit * 1e-3)),
            vec![(x0, limit * 1e-3), (x1, limit * 1e-3)],
            plot::GREY,
            Line::Dashed,
        ));
    }
    for (chart, file) in [(amp, "hunting-amplitude.svg"), (sum_y, "hunting-sum-y.svg")] {
        let text = plot::svg(&chart).map_err(|e| anyhow::anyhow!("{}: {}", e.title, e.message))?;
        write_bytes_atomic(&dir.join(file), text.as_bytes())?;
    }
    Ok(())
}
