//! Links libtopomatch.so. The library is, in this order:
//! 1. in TOPOMATCH_LIB_DIR, when it is set;
//! 2. the installed one, `pkg-config --variable=libdir topomatch`;
//! 3. the project's build/release, when it holds one;
//! 4. built here from the repository this crate sits in (CMake, the shared library only, in
//!    OUT_DIR), when none of the above has it or TOPOMATCH_BUILD_FROM_SOURCE=1.
//! The crate's own tests and examples get an rpath to that folder, so they run without
//! LD_LIBRARY_PATH.
use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

const LIBRARY: &str = "libtopomatch.so";

fn pkg_config_libdir() -> Option<PathBuf> {
    let out = Command::new("pkg-config")
        .args(["--variable=libdir", "topomatch"])
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let dir = String::from_utf8(out.stdout).ok()?.trim().to_string();
    if dir.is_empty() {
        None
    } else {
        Some(PathBuf::from(dir))
    }
}

fn run(command: &mut Command) {
    eprintln!("topomatch build.rs: {:?}", command);
    let status = command
        .status()
        .unwrap_or_else(|e| panic!("cannot run {:?}: {} (is cmake installed? scripts/setup.sh installs it)", command, e));
    if !status.success() {
        panic!("{:?} failed with {}", command, status);
    }
}

/// Configures and builds the shared library alone from `source` in `OUT_DIR/topomatch-build`
/// (no tests, tools, examples or install) and returns the folder holding it.
fn build_from_source(source: &Path) -> PathBuf {
    if !source.join("CMakeLists.txt").is_file() || !source.join("src").is_dir() {
        panic!(
            "no {} was found (TOPOMATCH_LIB_DIR, pkg-config, build/release) and the C++ source is not at {}: \
             install topomatch or set TOPOMATCH_LIB_DIR",
            LIBRARY,
            source.display()
        );
    }
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    let build = out.join("topomatch-build");
    let cmake = env::var_os("CMAKE").unwrap_or_else(|| "cmake".into());
    run(Command::new(&cmake)
        .arg("-S")
        .arg(source)
        .arg("-B")
        .arg(&build)
        .args([
            "-DCMAKE_BUILD_TYPE=Release",
            "-DTOPOMATCH_BUILD_TESTS=OFF",
            "-DTOPOMATCH_BUILD_BENCH=OFF",
            "-DTOPOMATCH_BUILD_TOOLS=OFF",
            "-DTOPOMATCH_BUILD_EXAMPLES=OFF",
            "-DTOPOMATCH_INSTALL=OFF",
        ]));
    let jobs = env::var("NUM_JOBS").unwrap_or_else(|_| "1".to_string());
    run(Command::new(&cmake)
        .arg("--build")
        .arg(&build)
        .args(["--target", "topomatch", "--parallel", &jobs]));
    // The sources the library is made of: a change there builds it again.
    for part in ["CMakeLists.txt", "cmake", "include", "src"] {
        println!("cargo:rerun-if-changed={}", source.join(part).display());
    }
    build
}

fn main() {
    println!("cargo:rerun-if-env-changed=TOPOMATCH_LIB_DIR");
    println!("cargo:rerun-if-env-changed=TOPOMATCH_BUILD_FROM_SOURCE");
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");
    let manifest = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let source = manifest.join("../..");
    let from_source = env::var("TOPOMATCH_BUILD_FROM_SOURCE").map(|v| v == "1").unwrap_or(false);
    let dir = if from_source {
        build_from_source(&source)
    } else if let Some(dir) = env::var_os("TOPOMATCH_LIB_DIR").map(PathBuf::from) {
        if !dir.join(LIBRARY).exists() {
            panic!("{} is not in TOPOMATCH_LIB_DIR={}", LIBRARY, dir.display());
        }
        dir
    } else {
        let release = source.join("build/release");
        match pkg_config_libdir().filter(|d| d.join(LIBRARY).exists()) {
            Some(dir) => dir,
            None if release.join(LIBRARY).exists() => release,
            None => build_from_source(&source),
        }
    };
    println!("cargo:rerun-if-changed={}", dir.join(LIBRARY).display());
    println!("cargo:rustc-link-search=native={}", dir.display());
    println!("cargo:rustc-link-lib=dylib=topomatch");
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", dir.display());
}
