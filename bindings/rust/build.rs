//! Links libtopomatch.so. The folder holding it comes from TOPOMATCH_LIB_DIR, else from
//! `pkg-config --variable=libdir topomatch` (an installed tree), else the project's build/release.
//! The crate's own tests and examples get an rpath to that folder so they run without
//! LD_LIBRARY_PATH.
use std::env;
use std::path::PathBuf;
use std::process::Command;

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

fn main() {
    println!("cargo:rerun-if-env-changed=TOPOMATCH_LIB_DIR");
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");
    let manifest = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let dir = env::var_os("TOPOMATCH_LIB_DIR")
        .map(PathBuf::from)
        .or_else(pkg_config_libdir)
        .unwrap_or_else(|| manifest.join("../../build/release"));
    if !dir.join("libtopomatch.so").exists() {
        panic!(
            "libtopomatch.so is not in {}: build the library and set TOPOMATCH_LIB_DIR to its folder",
            dir.display()
        );
    }
    println!("cargo:rerun-if-changed={}", dir.join("libtopomatch.so").display());
    println!("cargo:rustc-link-search=native={}", dir.display());
    println!("cargo:rustc-link-lib=dylib=topomatch");
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", dir.display());
}
