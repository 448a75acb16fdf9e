//! The binary's own contract: exit codes and the built-in file listing.

use std::process::Command;

pub fn voidtrack() -> Command {
    Command::new(env!("CARGO_BIN_EXE_voidtrack"))
}

#[test]
fn unknown_builtin_is_an_error_with_exit_code_2() {
    let out = voidtrack()
        .args(["files", "no-such-file"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no-such-file"), "{err}");
}

#[test]
fn usage_error_is_exit_code_2() {
    let out = voidtrack().args(["no-such-command"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn out_over_a_device_or_a_link_is_an_error_and_leaves_it_as_it_was() {
    // `--out FILE` never renames its temporary file over what is not a
    // regular file (a device node, a symbolic link): exit 2, the path and
    // the reason said once.
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("link.yaml");
    std::os::unix::fs::symlink(dir.path().join("elsewhere.yaml"), &link).unwrap();
    for out in [std::path::Path::new("/dev/full"), link.as_path()] {
        let run = voidtrack()
            .args([
                "layouts",
                "--standard",
                "network-rail",
                "--line-speed",
                "90 mph",
                "--radius",
                "tangent",
                "--sleepers",
                "20",
                "--out",
            ])
            .arg(out)
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2));
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(
            err.contains(&*out.to_string_lossy()) && err.matches("not a regular file").count() == 1,
            "{err}"
        );
    }
    assert!(!std::fs::metadata("/dev/full").unwrap().is_file());
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(!dir.path().join("elsewhere.yaml").exists());
}
