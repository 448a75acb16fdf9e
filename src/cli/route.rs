//! `voidtrack assess-route`: its arguments, and the printing of what
//! [`voidtrack::pipeline::route`] did.

use super::Verdict;
use super::progress::Progress;
use std::path::PathBuf;
use std::time::Instant;
use voidtrack::pipeline::route::{self, Route};
use voidtrack::pipeline::stages::Stage;
use voidtrack::pipeline::sweep::Shard;

/// Arguments of `voidtrack assess-route`.
#[derive(clap::Args, Debug)]
pub struct AssessRouteArgs {
    /// A route file (YAML: route, sites + readings CSVs or sites_dir, defaults)
    pub route: PathBuf,
    /// Output folder: sites/, results/ (resumable), route.parquet|csv, route.json, report/ (default: routes/ROUTE)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only the K-th of N slices of the route's sweep and stop (a batch array task); a run without it assesses
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Print one JSON object ({route, sites_read, assessed, not_assessed, sites}) instead of the table
    #[arg(long)]
    pub json: bool,
}

/// Runs `voidtrack assess-route`: exit 0 when every site is fine at its
/// line speed, 1 when a site needs a restriction (or repair) or could not
/// be assessed, 2 on an error, and when no site could be assessed or no
/// case of the sweep finished (nothing was judged).
pub fn run(a: AssessRouteArgs) -> anyhow::Result<Verdict> {
    let t0 = Instant::now();
    let route = Route::load(&a.route)?;
    voidtrack::pipeline::stages::check_route_names(&route)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("routes").join(&route.file.route));
    let progress = if a.json {
        Progress::lines()
    } else {
        Progress::bar()
    };
    // With --json, stdout holds the JSON only: the stages print to stderr
    // through the case lines alone.
    let on_stage = |e: &Stage<'_>| {
        if !a.json || matches!(e, Stage::Case(_)) {
            progress.stage(e)
        }
    };
    if let Some(shard) = a.shard {
        let (rp, s) = route::simulate_route(&route, &out, shard, &on_stage)?;
        if !a.json {
            say!(
                "  shard {shard}: {} sites planned, {} not assessed; the run without --shard assesses them",
                rp.sites.iter().filter(|s| s.state.is_ok()).count(),
                rp.sites.iter().filter(|s| s.state.is_err()).count()
            );
        }
        if s.none_finished() {
            anyhow::bail!(
                "{}",
                s.none_finished_message(&format!("the route {} (shard {shard})", route.file.route))
            );
        }
        return Ok(Verdict::from_ok(s.all_ok()));
    }
    let mut command = format!("voidtrack assess-route {}", a.route.display());
    if let Some(o) = &a.out {
        command.push_str(&format!(" --out {}", o.display()));
    }
    let o = route::assess_route(&route, &out, command, &on_stage)?;
    // A route that judged nothing is an error (exit 2): the table still
    // shows each site's reason, --json prints nothing.
    let nothing = voidtrack::pipeline::stages::route_judged_nothing(&o);
    if a.json {
        if nothing.is_none() {
            say!("{}", serde_json::to_string_pretty(&o.json)?);
        }
    } else {
        print_table(&o);
        say!(
            "route {}: {} sites read, {} assessed, {} not assessed; {} need action; {} cases in one sweep (the sites' own cases add up to {}); written to {} in {:.1} s",
            o.json.route,
            o.json.sites_read,
            o.json.assessed,
            o.json.not_assessed.len(),
            o.json.restrictions,
            o.json.cases,
            o.json.site_cases,
            o.out.display(),
            t0.elapsed().as_secs_f64()
        );
    }
    if let Some(why) = nothing {
        anyhow::bail!("{why}");
    }
    Ok(Verdict::from_ok(!o.needs_action()))
}

/// The route table, one line per site, by urgency.
fn print_table(o: &route::RouteOutcome) {
    let f = |v: Option<f64>, d: usize| v.map_or("–".to_string(), |x| format!("{x:.d$}"));
    say!(
        "{:>3} {:<20} {:>9} {:>5} {:<13} {:>5} {:>6}  governing reason",
        "#",
        "site",
        "km",
        "line",
        "verdict",
        "rec.",
        "util."
    );
    for r in &o.rows {
        say!(
            "{:>3} {:<20} {:>9} {:>5} {:<13} {:>5} {:>6}  {}",
            r.urgency,
            r.site,
            f(r.position_km, 3),
            f(r.line_speed_mph, 0),
            r.verdict.as_str(),
            f(r.recommended_speed_mph, 0),
            f(r.utilisation, 2),
            r.governing_reason
        );
    }
}
