//! `voidtrack slurm` (issue 14): the batch scripts of a job array and its
//! dependent reduce job, run here without Slurm (each array task by hand,
//! as Slurm would start it), and `--submit` against a stand-in `sbatch`
//! that records its arguments. The real cluster test is
//! `scripts/slurm-e2e.sh`.

use crate::cli::voidtrack;
use std::path::Path;
use std::process::Command;

fn run(cmd: &mut Command) -> (i32, String, String) {
    let o = cmd.output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn bash(script: &Path, task: Option<usize>) -> (i32, String, String) {
    let mut c = Command::new("bash");
    c.arg(script).env("SLURM_CPUS_PER_TASK", "1");
    if let Some(k) = task {
        c.env("SLURM_ARRAY_TASK_ID", k.to_string());
    }
    run(&mut c)
}

#[test]
fn the_scripts_run_each_shard_then_reduce_and_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("job");
    let (code, stdout, err) = run(voidtrack()
        .args([
            "slurm",
            "quick",
            "--tasks",
            "2",
            "--time",
            "00:10:00",
            "--partition",
            "short",
            "--out",
        ])
        .arg(&out));
    assert_eq!(code, 0, "{stdout}{err}");
    let array = std::fs::read_to_string(out.join("slurm/array.sh")).unwrap();
    let exe = std::fs::canonicalize(env!("CARGO_BIN_EXE_voidtrack")).unwrap();
    assert!(
        array.contains(&format!("exec {} simulate quick", exe.display())),
        "{array}"
    );
    assert!(
        array.contains("#SBATCH --array=0-1\n") && array.contains("#SBATCH --partition=short\n")
    );
    assert!(
        array.contains("--shard \"$((SLURM_ARRAY_TASK_ID+1))/2\""),
        "{array}"
    );
    // Task 1 first: the order of the tasks does not matter.
    for k in [1, 0] {
        let (code, o, e) = bash(&out.join("slurm/array.sh"), Some(k));
        assert_eq!(code, 0, "task {k}: {o}{e}");
        assert!(
            o.contains(&format!("shard {}/2", k + 1)) && o.contains("1 of 1 cases run"),
            "{o}"
        );
    }
    // A task run again finds its case finished (a resubmission resumes).
    let (_, o, _) = bash(&out.join("slurm/array.sh"), Some(0));
    assert!(
        o.contains("0 of 1 cases run") && o.contains("1 finished earlier and skipped"),
        "{o}"
    );
    let (code, o, e) = bash(&out.join("slurm/reduce.sh"), None);
    assert_eq!(code, 0, "{o}{e}");
    assert!(out.join("tables/maxima.parquet").is_file());
    assert!(out.join("report/index.html").is_file());

    // Bad arguments are errors (exit 2).
    for (args, msg) in [
        (&["slurm", "quick", "--tasks", "0"][..], "--tasks"),
        (
            &["slurm", "quick", "--tasks", "1000000000"][..],
            "1 to 4 000 001",
        ),
        (
            &["slurm", "quick", "--tasks", "2", "--time", "1:00"][..],
            "HH:MM:SS",
        ),
        (
            &["slurm", "no-such-study", "--tasks", "2"][..],
            "no-such-study",
        ),
    ] {
        let (code, _, err) = run(voidtrack()
            .args(args)
            .arg("--out")
            .arg(tmp.path().join("x")));
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
}

#[test]
fn submit_calls_sbatch_for_the_array_and_the_dependent_reduce_job() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = tmp.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    let calls = tmp.path().join("calls.txt");
    // A stand-in sbatch: records its arguments, answers as --parsable does.
    let fake = format!(
        "#!/bin/sh\necho \"$@\" >> {}\nn=$(wc -l < {})\necho \"$((40 + n));cluster\"\n",
        calls.display(),
        calls.display()
    );
    let sbatch = bin.join("sbatch");
    std::fs::write(&sbatch, fake).unwrap();
    Command::new("chmod")
        .arg("+x")
        .arg(&sbatch)
        .status()
        .unwrap();
    let out = tmp.path().join("job");
    let path = format!("{}:/usr/bin:/bin", bin.display());
    let (code, stdout, err) = run(voidtrack()
        .env("PATH", &path)
        .args(["slurm", "quick", "--tasks", "4", "--submit", "--out"])
        .arg(&out));
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(
        stdout.contains("submitted array job 41 (4 tasks)"),
        "{stdout}"
    );
    assert!(
        stdout.contains("submitted reduce job 42 (afterok:41)"),
        "{stdout}"
    );
    let c = std::fs::read_to_string(&calls).unwrap();
    let lines: Vec<&str> = c.lines().collect();
    assert_eq!(lines.len(), 2);
    assert!(
        lines[0].starts_with("--parsable ") && lines[0].ends_with("slurm/array.sh"),
        "{c}"
    );
    assert!(
        lines[1].contains("--dependency=afterok:41 --kill-on-invalid-dep=yes")
            && lines[1].ends_with("slurm/reduce.sh"),
        "{c}"
    );

    // No sbatch on PATH: an error (exit 2) that says so.
    let (code, _, err) = run(voidtrack()
        .env("PATH", tmp.path().join("none"))
        .args(["slurm", "quick", "--tasks", "2", "--submit", "--out"])
        .arg(&out));
    assert_eq!(code, 2);
    assert!(err.contains("cannot run sbatch"), "{err}");
}
