//! `voidtrack simulate`: one case from a case file or from flags, or a
//! study's sweep (`simulate STUDY.yaml --out DIR [--shard K/N]`).

use super::Verdict;
use super::progress::Progress;
use super::track::VoidArg;
use anyhow::bail;
use std::path::PathBuf;
use voidtrack::case::{CaseFile, SimMode, TrackModelKind, VoidEnd, VoidSpec, run_case};
use voidtrack::frame::Rail;
use voidtrack::pipeline::plan::Study;
use voidtrack::pipeline::stages::{self, Stage};
use voidtrack::pipeline::sweep::Shard;
use voidtrack::solver::contact_law::ContactLaw;
use voidtrack::solver::curve::CurveDirection;
use voidtrack::units::{Length, Speed, Stiffness, Time};

/// Arguments of `voidtrack simulate`.
#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// A case file (YAML); without it the case comes from the flags.
    pub file: Option<PathBuf>,
    /// Vehicle: built-in name (class91, manchester-coach, single-wheelset), a path, or load:FORCE (one constant force per rail).
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Track file or built-in name.
    #[arg(long)]
    pub track: Option<String>,
    /// Forward speed, e.g. 161km/h or 100mph.
    #[arg(long)]
    pub speed: Option<Speed>,
    /// Vertical ballast stiffness per sleeper end, e.g. 60kN/mm.
    #[arg(long)]
    pub ballast_stiffness: Option<Stiffness>,
    /// A void layout: S/V string (sleeper 0 first) or a CSV of measured voids.
    #[arg(long, conflicts_with = "voids")]
    pub layout: Option<String>,
    /// A voided sleeper SLEEPER:GAP (e.g. 25:7mm; 25L:7mm for one end); repeatable.
    #[arg(long = "void")]
    pub voids: Vec<VoidArg>,
    /// Gap of the V sleepers of --layout.
    #[arg(long)]
    pub gap: Option<Length>,
    /// Sleepers of the flexible section.
    #[arg(long)]
    pub sleepers: Option<usize>,
    /// Rail elements per sleeper bay (1-32; 8-12 is the seed's FE rail).
    #[arg(long)]
    pub elements_per_bay: Option<usize>,
    /// Time step, e.g. 1e-4s.
    #[arg(long)]
    pub dt: Option<Time>,
    /// Normal contact law.
    #[arg(long, value_enum)]
    pub contact: Option<ContactLaw>,
    /// Track model: the flexible track or the seed's moving track.
    #[arg(long, value_enum)]
    pub track_model: Option<TrackModelKind>,
    /// How the flexible rails end: elastic (on the continuing track,
    /// vertically and in full mode laterally and in roll; default) or
    /// pinned (the seed's).
    #[arg(long, value_enum)]
    pub rail_ends: Option<voidtrack::track::RailEnds>,
    /// Vertical rail irregularity CSV (position_m, vertical_mm).
    #[arg(long)]
    pub irregularity: Option<String>,
    /// Dynamics: vertical (default on tangent track) or full 3D (default on curves).
    #[arg(long, value_enum)]
    pub mode: Option<SimMode>,
    /// Curve radius, e.g. 1200m (tangent track without it).
    #[arg(long)]
    pub radius: Option<Length>,
    /// Cant of the high rail, e.g. 150mm.
    #[arg(long)]
    pub cant: Option<Length>,
    /// Transition (clothoid, linear cant ramp) into the curve, e.g. 60m.
    #[arg(long)]
    pub transition: Option<Length>,
    /// Which way the curve turns (the outer rail is the high rail).
    #[arg(long, value_enum)]
    pub curve_direction: Option<CurveDirection>,
    /// Wheel-rail friction coefficient (full mode; default 0.3).
    #[arg(long)]
    pub friction: Option<f64>,
    /// Wheel profile: s1002 or a profile file (full mode).
    #[arg(long)]
    pub wheel_profile: Option<String>,
    /// Rail profile: 60e1 or a profile file (full mode).
    #[arg(long)]
    pub rail_profile: Option<String>,
    /// Lateral rail irregularity CSV (position_m, lateral_mm), full mode.
    #[arg(long)]
    pub lateral_irregularity: Option<String>,
    /// Rigid track run before the flexible section (full mode; default 15 m).
    #[arg(long)]
    pub lead_in: Option<Length>,
    /// Skip the Parquet time histories (summary.json only).
    #[arg(long)]
    pub no_histories: bool,
    /// The most work a case may take, DOF-steps (time steps × degrees of
    /// freedom; default 1e10): a case estimated above it is refused before
    /// it starts.
    #[arg(long)]
    pub max_work: Option<f64>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Run only the K-th of N slices of a study's case list, e.g. 2/8 (a study file only)
    #[arg(long)]
    pub shard: Option<Shard>,
}

impl SimulateArgs {
    /// The flags given that set one case's inputs: a study sets them in
    /// its `case:` and `matrix:`, so they are refused with one.
    pub fn single_case_flags(&self) -> Vec<&'static str> {
        let flags = [
            ("--vehicle", self.vehicle.is_some()),
            ("--track", self.track.is_some()),
            ("--speed", self.speed.is_some()),
            ("--ballast-stiffness", self.ballast_stiffness.is_some()),
            ("--layout", self.layout.is_some()),
            ("--void", !self.voids.is_empty()),
            ("--gap", self.gap.is_some()),
            ("--sleepers", self.sleepers.is_some()),
            ("--elements-per-bay", self.elements_per_bay.is_some()),
            ("--dt", self.dt.is_some()),
            ("--contact", self.contact.is_some()),
            ("--track-model", self.track_model.is_some()),
            ("--rail-ends", self.rail_ends.is_some()),
            ("--irregularity", self.irregularity.is_some()),
            ("--no-histories", self.no_histories),
            ("--max-work", self.max_work.is_some()),
        ];
        flags.iter().filter(|f| f.1).map(|f| f.0).collect()
    }

    /// Sets the fields of `case` that flags give (the flags override the
    /// case file; `--void` adds to its voids).
    pub fn apply_to(&self, case: &mut CaseFile) {
        if let Some(v) = &self.vehicle {
            case.vehicle = v.clone();
        }
        if let Some(t) = &self.track {
            case.track = t.clone();
        }
        if let Some(s) = self.speed {
            case.speed = s;
        }
        if let Some(k) = self.ballast_stiffness {
            case.ballast_stiffness = Some(k);
        }
        if let Some(l) = &self.layout {
            case.layout = Some(l.clone());
        }
        for v in &self.voids {
            let end = match v.ends.as_slice() {
                [Rail::Left] => VoidEnd::Left,
                [Rail::Right] => VoidEnd::Right,
                _ => VoidEnd::Both,
            };
            case.voids.push(VoidSpec {
                sleeper: v.sleeper,
                gap: Length(v.gap),
                end,
            });
        }
        if let Some(g) = self.gap {
            case.gap = g;
        }
        if let Some(n) = self.sleepers {
            case.sleepers = Some(n);
        }
        if let Some(e) = self.elements_per_bay {
            case.elements_per_bay = Some(e);
        }
        if let Some(dt) = self.dt {
            case.dt = dt;
        }
        if let Some(c) = self.contact {
            case.contact = c;
        }
        if let Some(t) = self.track_model {
            case.track_model = t;
        }
        if let Some(e) = self.rail_ends {
            case.rail_ends = Some(e);
        }
        if let Some(i) = &self.irregularity {
            case.irregularity = Some(i.clone());
        }
        if self.no_histories {
            case.outputs.histories = false;
        }
        if let Some(w) = self.max_work {
            case.max_work = Some(w);
        }
        if let Some(m) = self.mode {
            case.mode = Some(m);
        }
        if let Some(r) = self.radius {
            case.radius = Some(r);
        }
        if let Some(c) = self.cant {
            case.cant = c;
        }
        if let Some(t) = self.transition {
            case.transition = Some(t);
        }
        if let Some(d) = self.curve_direction {
            case.curve_direction = d;
        }
        if let Some(f) = self.friction {
            case.friction = f;
        }
        if let Some(w) = &self.wheel_profile {
            case.wheel_profile = w.clone();
        }
        if let Some(r) = &self.rail_profile {
            case.rail_profile = r.clone();
        }
        if let Some(l) = &self.lateral_irregularity {
            case.lateral_irregularity = Some(l.clone());
        }
        if let Some(l) = self.lead_in {
            case.lead_in = Some(l);
        }
    }
}

/// `voidtrack simulate STUDY.yaml --out DIR [--shard K/N]`.
fn simulate_study(study: Study, args: &SimulateArgs) -> anyhow::Result<Verdict> {
    let given = args.single_case_flags();
    if !given.is_empty() {
        bail!(
            "{} set one case's inputs; a study sets them in its `case:` and `matrix:` ({})",
            given.join(", "),
            study.origin
        );
    }
    let shard = args.shard.unwrap_or(Shard::ALL);
    let progress = Progress::bar();
    let (_, s) = stages::simulate_study(&study, &args.out, shard, &|e| {
        progress.stage(e);
        if let Stage::Planned { .. } = e {
            say!("  shard {shard}");
        }
    })?;
    if s.none_finished() {
        bail!(
            "{}",
            s.none_finished_message(&format!("the study {} (shard {shard})", study.file.study))
        );
    }
    Ok(Verdict::from_ok(s.all_ok()))
}

/// Runs `voidtrack simulate` for one case.
pub fn run(args: SimulateArgs) -> anyhow::Result<Verdict> {
    // A study file (it has a top-level `study:` key) runs the sweep.
    if let Some(path) = &args.file
        && let Some(study) = Study::from_argument(path)?
    {
        return simulate_study(study, &args);
    }
    if args.shard.is_some() {
        bail!("--shard splits a study's case list; give a study file");
    }
    let (mut case, base) = match &args.file {
        Some(path) => {
            let text = voidtrack::fsio::read_input(path)?;
            let case = CaseFile::from_yaml(&text, &path.display().to_string())?;
            (case, path.parent().map(|p| p.to_path_buf()))
        }
        None => {
            let (Some(vehicle), Some(speed)) = (&args.vehicle, args.speed) else {
                bail!(
                    "give a case file, or at least --vehicle and --speed (e.g. --vehicle class91 --speed 161km/h)"
                );
            };
            (CaseFile::new(vehicle, speed), None)
        }
    };
    // Flags override the file.
    args.apply_to(&mut case);
    case.validate("simulate")?;
    // The output folder before the run, not after it.
    if args.out.exists() && !args.out.is_dir() {
        bail!(
            "{}: exists and is not a folder: give the case's results a folder (--out)",
            args.out.display()
        );
    }
    let out = run_case(&case, base.as_deref())?;
    out.write(&args.out, case.outputs.histories)?;
    print_case(&case, &out.summary);
    println!("  written to {}", args.out.display());
    Ok(Verdict::Pass)
}

/// Prints what a case found: the run, the curve, the maxima it recorded.
fn print_case(case: &voidtrack::case::CaseFile, s: &voidtrack::case::CaseSummary) {
    use voidtrack::case::summary::ExtremeSummary as Extreme;
    let m = &s.max;
    // A case without a name is called after its vehicle and speed: print that once.
    let named = case
        .name
        .as_deref()
        .map_or(String::new(), |n| format!("{n}: "));
    println!(
        "{}{} at {:.0} km/h on {} ({} track, {} contact), {} DOFs, {} steps of {} s in {:.2} s",
        named,
        s.vehicle,
        s.speed_kmh,
        s.track,
        track_model_name(s.track_model),
        s.contact,
        s.dofs,
        s.steps,
        serde_json::to_string(&s.dt_s).unwrap_or_default(),
        s.wall_time_s
    );
    let line = |label: &str, e: Option<&Extreme>, unit: &str| {
        let Some(e) = e else { return };
        let (at, index) = match (e.wheel, e.bay, e.sleeper) {
            (Some(w), _, _) => ("wheel", w),
            (None, Some(b), _) => ("bay", b),
            (None, None, Some(i)) => ("sleeper", i),
            (None, None, None) => return,
        };
        let x = if e.bay.is_some() {
            format!(" x = {:.3} m", e.position_m)
        } else {
            String::new()
        };
        println!(
            "  max {label:<22} {:>8.2} {unit:<4} at {at} {index}{x} ({} rail), t = {:.4} s",
            e.value, e.rail, e.time_s
        );
    };
    if let Some(radius) = s.radius_m {
        println!(
            "  curve R {radius:.0} m, cant {:.0} mm: cant deficiency {:.0} mm; high rail {}",
            s.cant_mm,
            s.cant_deficiency_mm,
            if s.rails.left == "high" {
                "left"
            } else {
                "right"
            }
        );
    }
    fn lateral(e: &Option<Option<Extreme>>) -> Option<&Extreme> {
        e.as_ref().and_then(Option::as_ref)
    }
    line("wheel-rail force", m.wheel_rail_force_kn.as_ref(), "kN");
    line("Y/Q", lateral(&m.y_over_q), "");
    line("lateral wheel force", lateral(&m.lateral_force_kn), "kN");
    line("pad force", m.pad_force_kn.as_ref(), "kN");
    line("ballast force", m.ballast_force_kn.as_ref(), "kN");
    line("rail foot stress", m.rail_foot_stress_mpa.as_ref(), "MPa");
    line("lateral pad force", lateral(&m.lateral_pad_force_kn), "kN");
    line(
        "lateral ballast force",
        lateral(&m.lateral_ballast_force_kn),
        "kN",
    );
    line(
        "rail foot-edge stress",
        lateral(&m.rail_lateral_stress_mpa),
        "MPa",
    );
}

/// The name of a track model as the summary writes it.
fn track_model_name(kind: TrackModelKind) -> &'static str {
    match kind {
        TrackModelKind::Flexible => "flexible",
        TrackModelKind::Moving => "moving",
    }
}
