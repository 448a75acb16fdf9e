//! `voidtrack slurm`: a study or a route as a Slurm job array and a
//! dependent reduce job ([`voidtrack::pipeline::slurm`]).

use super::Verdict;
use anyhow::{Context, bail};
use std::path::{Path, PathBuf};
use voidtrack::pipeline::plan::Study;
use voidtrack::pipeline::route::{Route, is_route};
use voidtrack::pipeline::slurm::{SlurmJob, Target, check_time};

/// Arguments of `voidtrack slurm`.
#[derive(clap::Args, Debug)]
pub struct SlurmArgs {
    /// A study file or built-in study name, or a route file
    pub target: String,
    /// Array tasks: the case list is split into this many shards
    #[arg(long)]
    pub tasks: usize,
    /// The shared output folder (results/, tables/, report/ or the route's outputs; slurm/ for the scripts and logs)
    #[arg(long)]
    pub out: PathBuf,
    /// Slurm partition
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each job, HH:MM:SS
    #[arg(long)]
    pub time: Option<String>,
    /// CPUs of each array task (its cases run on that many threads)
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Submit with sbatch and print the job ids (otherwise only write the scripts)
    #[arg(long)]
    pub submit: bool,
}

fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("the absolute path of {}", p.display()))
}

/// Runs `voidtrack slurm`.
pub fn run(a: SlurmArgs) -> anyhow::Result<Verdict> {
    let tasks = voidtrack::ranges::TASKS;
    if !tasks.contains(a.tasks as f64) {
        bail!("--tasks {}", tasks.message(&a.tasks.to_string()));
    }
    if a.cpus_per_task == 0 {
        bail!("--cpus-per-task must be >= 1");
    }
    if let Some(t) = &a.time {
        check_time(t).map_err(anyhow::Error::msg)?;
    }
    // The partition goes into the scripts' #SBATCH lines: a name (or a
    // comma-separated list of names), so that no quote or line break can
    // end the directive and start a command in the job script.
    if let Some(p) = &a.partition {
        for part in p.split(',') {
            voidtrack::config::check_name(
                part,
                "Slurm partition",
                "it is written into the job scripts; several are separated by commas, e.g. short,long",
            )
            .map_err(|e| anyhow::anyhow!("--partition {}", e.replace('\n', "\\n")))?;
        }
    }
    let path = Path::new(&a.target);
    let target = if path.is_file()
        && is_route(
            &std::fs::read_to_string(path).with_context(|| format!("reading {}", a.target))?,
        ) {
        voidtrack::pipeline::stages::check_route_names(&Route::load(path)?)?;
        Target::Route(absolute(path)?)
    } else {
        // Checked now, so that a typo fails here and not on the cluster.
        let study = Study::resolve(&a.target)?;
        voidtrack::pipeline::stages::check_study_names(&study)?;
        let n = study.plan()?.cases.len();
        if a.tasks > n {
            say!(
                "note: {} tasks for {n} cases: {} tasks will find no case",
                a.tasks,
                a.tasks - n
            );
        }
        if path.is_file() {
            Target::Study(absolute(path)?.display().to_string())
        } else {
            Target::Study(a.target.clone())
        }
    };
    let job = SlurmJob {
        target,
        tasks: a.tasks,
        out: absolute(&a.out)?,
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus_per_task: a.cpus_per_task,
        exe: std::env::current_exe().context("the path of the running voidtrack binary")?,
    };
    let s = job.write()?;
    say!("wrote {}", s.array.display());
    say!("wrote {}", s.reduce.display());
    say!(
        "wrote {} (both submissions, to run by hand)",
        s.submit.display()
    );
    if a.submit {
        let ids = job.submit(&s)?;
        say!("submitted array job {} ({} tasks)", ids.array, a.tasks);
        say!(
            "submitted reduce job {} (afterok:{})",
            ids.reduce,
            ids.array
        );
    }
    Ok(Verdict::Pass)
}
