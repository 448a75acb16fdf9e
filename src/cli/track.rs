//! `voidtrack static` and `voidtrack receptance`: the flexible track alone.

use super::Verdict;
use anyhow::{Context, bail};
use std::path::PathBuf;
use voidtrack::case::build::{VoidError, void_gaps};
use voidtrack::case::{VoidEnd, VoidSpec};
use voidtrack::embedded::{Kind, resolve};
use voidtrack::frame::Rail;
use voidtrack::fsio::write_atomic;
use voidtrack::track::receptance::{
    Direction, Excitation, Position, frequency_grid, peaks, receptance,
};
use voidtrack::track::statics::StaticLoad;
use voidtrack::track::{TrackModel, TrackOptions, TrackParams};
use voidtrack::units::{At, Force, Frequency, Length, Stiffness};

/// Which rails a load acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RailChoice {
    /// The left rail.
    Left,
    /// The right rail.
    Right,
    /// Both rails (the same load on each).
    Both,
}

impl RailChoice {
    fn rails(self) -> &'static [Rail] {
        match self {
            RailChoice::Left => &[Rail::Left],
            RailChoice::Right => &[Rail::Right],
            RailChoice::Both => &Rail::BOTH,
        }
    }
}

/// Track model options shared by `static` and `receptance`.
#[derive(clap::Args, Debug)]
pub struct TrackArgs {
    /// Track file (path or built-in name).
    #[arg(long, default_value = voidtrack::embedded::DEFAULT_TRACK)]
    pub track: String,
    /// Number of sleepers of the flexible section (default: the track file's).
    #[arg(long)]
    pub sleepers: Option<usize>,
    /// Rail elements per sleeper bay, 1 (the seed's discrete rail) to 32; 8-12 is the seed's FE rail (default: the track file's).
    #[arg(long)]
    pub elements_per_bay: Option<usize>,
    /// Vertical ballast stiffness per sleeper end, e.g. 60kN/mm (default: the track file's).
    #[arg(long)]
    pub ballast_stiffness: Option<Stiffness>,
}

impl TrackArgs {
    fn load(&self) -> anyhow::Result<(TrackParams, TrackOptions)> {
        let src = resolve(Kind::Track, &self.track)?;
        let params = TrackParams::from_yaml(&src.text, &src.origin)?;
        let mut o = TrackOptions::defaults(&params);
        // Each flag within the range the same field of a case has
        // (`voidtrack::ranges`), checked here, naming the flag.
        use voidtrack::ranges::{BALLAST_STIFFNESS, ELEMENTS_PER_BAY, SLEEPERS, shown};
        if let Some(n) = self.sleepers {
            if !SLEEPERS.contains(n as f64) {
                anyhow::bail!("--sleepers {}", SLEEPERS.message(&n.to_string()));
            }
            o.sleepers = n;
        }
        if let Some(e) = self.elements_per_bay {
            if !ELEMENTS_PER_BAY.contains(e as f64) {
                anyhow::bail!(
                    "--elements-per-bay {}",
                    ELEMENTS_PER_BAY.message(&e.to_string())
                );
            }
            o.elements_per_bay = e;
        }
        if let Some(k) = self.ballast_stiffness {
            if !BALLAST_STIFFNESS.contains(k.0) {
                anyhow::bail!(
                    "--ballast-stiffness {}",
                    BALLAST_STIFFNESS.message(&shown(k.0 * 1e-6, "kN/mm"))
                );
            }
            o.ballast_stiffness = k.0;
        }
        Ok((params, o))
    }
}

/// A void on one sleeper: `INDEX:GAP` (both ends) or `INDEXL:GAP` / `INDEXR:GAP` (one end).
#[derive(Clone, Debug, PartialEq)]
pub struct VoidArg {
    /// Sleeper index.
    pub sleeper: usize,
    /// The ends it applies to.
    pub ends: Vec<Rail>,
    /// Gap, m.
    pub gap: f64,
}

impl std::str::FromStr for VoidArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            format!(
                "\"{s}\": write a void as SLEEPER:GAP (both ends, e.g. 31:7mm) or SLEEPERL:GAP / SLEEPERR:GAP (one end)"
            )
        };
        let (idx, gap) = s.split_once(':').ok_or_else(bad)?;
        let idx = idx.trim();
        let (num, ends) = if let Some(n) = idx.strip_suffix(['L', 'l']) {
            (n, vec![Rail::Left])
        } else if let Some(n) = idx.strip_suffix(['R', 'r']) {
            (n, vec![Rail::Right])
        } else {
            (idx, Rail::BOTH.to_vec())
        };
        let sleeper = num.parse::<usize>().map_err(|_| bad())?;
        let gap: Length = gap
            .parse()
            .map_err(|e: voidtrack::units::UnitError| e.to_string())?;
        if gap.0 < 0.0 {
            return Err(format!("\"{s}\": a void gap cannot be negative"));
        }
        Ok(VoidArg {
            sleeper,
            ends,
            gap: gap.0,
        })
    }
}

/// Arguments of `voidtrack static`.
#[derive(clap::Args, Debug)]
pub struct StaticArgs {
    #[command(flatten)]
    pub track: TrackArgs,
    /// A vertical wheel load FORCE@POSITION (sleeper 0 at x = 0), e.g. 107.5kN@20.15m; repeatable.
    #[arg(long = "load")]
    pub loads: Vec<At<Force>>,
    /// A lateral load FORCE@POSITION, positive to the right, e.g. 30kN@20.15m; repeatable.
    #[arg(long = "lateral-load")]
    pub lateral_loads: Vec<At<Force>>,
    /// Which rail(s) the loads act on.
    #[arg(long, value_enum, default_value = "both")]
    pub rail: RailChoice,
    /// A voided sleeper SLEEPER:GAP (e.g. 31:7mm; 31L:7mm for the left end only); repeatable.
    #[arg(long = "void")]
    pub voids: Vec<VoidArg>,
    /// A void layout: a string of S (sound) and V (voided), sleeper 0 first,
    /// or a CSV of measured voids (sleeper,position_m,gap_mm[,status]).
    #[arg(long)]
    pub layout: Option<String>,
    /// The gap of the V sleepers of --layout.
    #[arg(long, default_value = "7mm")]
    pub gap: Length,
    /// Leave out the track's self-weight.
    #[arg(long)]
    pub no_gravity: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn apply_voids(
    o: &mut TrackOptions,
    voids: &[VoidArg],
    layout: Option<&str>,
    gap: f64,
    spacing: f64,
) -> anyhow::Result<()> {
    let specs: Vec<VoidSpec> = voids
        .iter()
        .map(|v| VoidSpec {
            sleeper: v.sleeper,
            gap: Length(v.gap),
            end: match v.ends[..] {
                [Rail::Left] => VoidEnd::Left,
                [Rail::Right] => VoidEnd::Right,
                _ => VoidEnd::Both,
            },
        })
        .collect();
    o.gaps = void_gaps(
        o.sleepers,
        Length(spacing),
        layout,
        Length(gap),
        &specs,
        None,
    )
    .map_err(|e| match e {
        VoidError::LayoutTooLong { .. } => anyhow::anyhow!("--layout: {e} (use --sleepers)"),
        VoidError::NoSuchSleeper { sleeper, .. } => anyhow::anyhow!("--void {sleeper}: {e}"),
        VoidError::Layout(_) => anyhow::anyhow!("--layout: {e}"),
    })?;
    Ok(())
}

/// Runs `voidtrack static`.
pub fn run_static(args: StaticArgs) -> anyhow::Result<Verdict> {
    let (params, mut o) = args.track.load()?;
    apply_voids(
        &mut o,
        &args.voids,
        args.layout.as_deref(),
        args.gap.0,
        params.sleeper.spacing.0,
    )?;
    let model = TrackModel::new(&params, &o)?;
    let mut loads = Vec::new();
    for &rail in args.rail.rails() {
        for l in &args.loads {
            loads.push(StaticLoad {
                rail,
                x: l.position.0,
                vertical: l.value.0,
                lateral: 0.0,
            });
        }
        for l in &args.lateral_loads {
            loads.push(StaticLoad {
                rail,
                x: l.position.0,
                vertical: 0.0,
                lateral: l.value.0,
            });
        }
    }
    let sol = model.solve_static(&loads, !args.no_gravity)?;
    let max_lat = sol
        .nodes
        .iter()
        .flat_map(|n| n.foot_edge_stress)
        .fold(0.0f64, f64::max);
    if args.json {
        let sleepers: Vec<serde_json::Value> = sol
            .sleepers
            .iter()
            .map(|s| {
                serde_json::json!({
                    "index": s.index,
                    "position_m": s.x,
                    "displacement_mm": s.displacement * 1e3,
                    "pad_force_kn": s.pad_vertical.map(|f| f * 1e-3),
                    "ballast_force_kn": s.ballast_vertical.map(|f| f * 1e-3),
                    "lateral_pad_force_kn": s.pad_lateral.map(|f| f * 1e-3),
                    "lateral_ballast_force_kn": s.ballast_lateral.map(|f| f * 1e-3),
                })
            })
            .collect();
        let out = serde_json::json!({
            "track": params.name,
            "sleepers_count": model.n_sleepers(),
            "elements_per_bay": o.elements_per_bay,
            "ballast_stiffness_kn_per_mm": o.ballast_stiffness * 1e-6,
            "dofs": model.n_dof,
            "gravity": !args.no_gravity,
            "gap_iterations": sol.iterations,
            "max_rail_deflection_mm": sol.max_rail_deflection() * 1e3,
            "max_rail_foot_stress_mpa": sol.max_rail_foot_stress() * 1e-6,
            "max_rail_foot_edge_stress_mpa": max_lat * 1e-6,
            "characteristic_length_m": params.characteristic_length(o.ballast_stiffness),
            "end_zone_m": params.end_zone_length(o.ballast_stiffness),
            "sleepers": sleepers,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(Verdict::Pass);
    }
    println!(
        "{}: {} sleepers at {:.3} m, {} elements per bay, ballast {:.0} kN/mm per sleeper end, {} DOFs{}",
        params.name,
        model.n_sleepers(),
        model.spacing,
        o.elements_per_bay,
        o.ballast_stiffness * 1e-6,
        model.n_dof,
        if args.no_gravity {
            ""
        } else {
            ", with self-weight"
        }
    );
    println!(
        "characteristic length L = {:.3} m; discard 1.25·π·L = {:.2} m at each end",
        params.characteristic_length(o.ballast_stiffness),
        params.end_zone_length(o.ballast_stiffness)
    );
    println!(
        "max rail deflection {:.3} mm, max rail foot stress {:.1} MPa, max foot-edge stress {:.1} MPa ({} gap iteration{})",
        sol.max_rail_deflection() * 1e3,
        sol.max_rail_foot_stress() * 1e-6,
        max_lat * 1e-6,
        sol.iterations,
        if sol.iterations == 1 { "" } else { "s" }
    );
    // Sleepers near the loads (all, if there are none).
    let xs: Vec<f64> = loads.iter().map(|l| l.x).collect();
    println!(
        "{:>7} {:>8} {:>9} {:>9} {:>9} {:>11} {:>11}  void",
        "sleeper", "x [m]", "disp [mm]", "pad L", "pad R", "ballast L", "ballast R"
    );
    println!("{:>36} {:>9} {:>11} {:>11}", "[kN]", "[kN]", "[kN]", "[kN]");
    for s in &sol.sleepers {
        if !xs.is_empty()
            && !xs
                .iter()
                .any(|x| (s.x - x).abs() <= 3.0 * model.spacing + 1e-9)
        {
            continue;
        }
        let g = o.gaps[s.index];
        let void = if g == [0.0, 0.0] {
            String::new()
        } else {
            format!("{:.1}/{:.1} mm", g[0] * 1e3, g[1] * 1e3)
        };
        println!(
            "{:>7} {:>8.3} {:>9.3} {:>9.2} {:>9.2} {:>11.2} {:>11.2}  {void}",
            s.index,
            s.x,
            s.displacement * 1e3,
            s.pad_vertical[0] * 1e-3,
            s.pad_vertical[1] * 1e-3,
            s.ballast_vertical[0] * 1e-3,
            s.ballast_vertical[1] * 1e-3
        );
    }
    Ok(Verdict::Pass)
}

/// Arguments of `voidtrack receptance`.
#[derive(clap::Args, Debug)]
pub struct ReceptanceArgs {
    #[command(flatten)]
    pub track: TrackArgs,
    /// Direction of force and displacement.
    #[arg(long, value_enum, default_value = "vertical")]
    pub direction: Direction,
    /// Where the force acts: above the middle sleeper or at mid-span.
    #[arg(long = "at", value_enum, default_value = "sleeper")]
    pub at: Position,
    /// Which rail is excited (both: in phase).
    #[arg(long, value_enum, default_value = "both")]
    pub rail: Excitation,
    /// Lowest frequency.
    #[arg(long, default_value = "10Hz")]
    pub from: Frequency,
    /// Highest frequency.
    #[arg(long, default_value = "2000Hz")]
    pub to: Frequency,
    /// Frequency step.
    #[arg(long, default_value = "5Hz")]
    pub step: Frequency,
    /// Output CSV (freq_hz,receptance_m_per_n,phase_deg).
    #[arg(long)]
    pub out: PathBuf,
    /// The most work of the sweep, frequencies × degrees of freedom
    /// (default 1e8): a sweep estimated above it is refused before it starts.
    #[arg(long)]
    pub max_work: Option<f64>,
}

/// Runs `voidtrack receptance`.
pub fn run_receptance(args: ReceptanceArgs) -> anyhow::Result<Verdict> {
    let (params, o) = args.track.load()?;
    let (from, to, step) = (args.from.0, args.to.0, args.step.0);
    let r = &voidtrack::ranges::FREQUENCY;
    let shown = |v: f64| voidtrack::ranges::shown(v, "Hz");
    for (flag, v) in [("--from", from), ("--to", to)] {
        if !r.contains(v) {
            bail!("{flag} {}", r.message(&shown(v)));
        }
    }
    if !(to >= from && step.is_finite() && step > 0.0) {
        bail!(
            "the frequency range needs --from <= --to and --step > 0; got {} to {} step {}",
            shown(from),
            shown(to),
            shown(step)
        );
    }
    // The work before it starts: frequencies × DOFs.
    let n = ((to - from) / step).floor() + 1.0;
    let dofs = voidtrack::track::TrackModel::new(&params, &o)?.n_dof;
    let work = n * dofs as f64;
    let limit = args
        .max_work
        .unwrap_or(voidtrack::ranges::DEFAULT_RECEPTANCE_WORK);
    if !voidtrack::ranges::RECEPTANCE_WORK.contains(limit) {
        bail!(
            "--max-work {}",
            voidtrack::ranges::RECEPTANCE_WORK.message(&voidtrack::ranges::shown(limit, ""))
        );
    }
    if work > limit {
        bail!(
            "the sweep would solve {n:.3e} frequencies × {dofs} degrees of freedom = {work:.2e}, above the limit of {limit:.2e}: take a larger --step or a narrower --from/--to, or raise the limit with --max-work"
        );
    }
    let freqs = frequency_grid(from, to, step);
    let t0 = std::time::Instant::now();
    let curve = receptance(&params, &o, args.direction, args.at, args.rail, &freqs)?;
    let elapsed = t0.elapsed().as_secs_f64();
    write_atomic(&args.out, |w| {
        writeln!(w, "freq_hz,receptance_m_per_n,phase_deg")?;
        for p in &curve {
            writeln!(
                w,
                "{},{:.6e},{:.3}",
                p.freq_hz,
                p.magnitude(),
                p.phase_deg()
            )?;
        }
        Ok(())
    })
    .with_context(|| format!("writing {}", args.out.display()))?;
    println!(
        "{:?} receptance {} ({:?} rail excitation), {} frequencies {from}-{to} Hz in {:.2} s -> {}",
        args.direction,
        match args.at {
            Position::Sleeper => "above a sleeper",
            Position::Midspan => "at mid-span",
        },
        args.rail,
        curve.len(),
        elapsed,
        args.out.display()
    );
    let pk = peaks(&curve);
    if pk.is_empty() {
        println!("no interior peak in the range");
    }
    for p in pk {
        println!(
            "peak at {:.0} Hz: {:.3e} m/N ({:.1} mm/MN), phase {:.0} deg",
            p.freq_hz,
            p.magnitude(),
            p.magnitude() * 1e9,
            p.phase_deg()
        );
    }
    Ok(Verdict::Pass)
}
