//! Build script: a fingerprint of the source that computes results.
//!
//! `VOIDTRACK_SOURCE_FINGERPRINT` is a 64-bit FNV-1a hash of every file
//! under `src/` (paths and contents, in sorted order) except `src/report/`,
//! `src/verdict/` and `src/cli/`, which only draw, judge the reduced tables
//! and parse (nothing of theirs is stored in a case's results), and of
//! `Cargo.lock` (the dependency versions). A results folder records it per
//! case, and a rerun of a study repeats a finished case whose fingerprint
//! differs, so a changed solver never leaves stale results in a report.

use std::path::{Path, PathBuf};

const SKIP: [&str; 3] = ["src/report", "src/verdict", "src/cli"];

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if SKIP.iter().any(|s| p.starts_with(s)) {
            continue;
        }
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn fnv1a(hash: &mut u64, bytes: &[u8]) {
    for b in bytes {
        *hash ^= u64::from(*b);
        *hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
}

fn main() {
    let mut list = Vec::new();
    files(Path::new("src"), &mut list);
    list.push(PathBuf::from("Cargo.lock"));
    list.sort();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for p in &list {
        fnv1a(&mut hash, p.to_string_lossy().replace('\\', "/").as_bytes());
        fnv1a(&mut hash, &[0]);
        if let Ok(bytes) = std::fs::read(p) {
            fnv1a(&mut hash, &bytes);
        }
        fnv1a(&mut hash, &[0]);
    }
    println!("cargo:rustc-env=VOIDTRACK_SOURCE_FINGERPRINT={hash:016x}");
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=Cargo.lock");
    println!("cargo:rerun-if-changed=build.rs");
}
