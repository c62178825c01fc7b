//! Records the Cargo profile the extension is built in, as `m16ib.BUILD_PROFILE`:
//! `wheel` for the published wheel (what the speed figures are of), `ci` for the
//! test suite's build. Cargo names no custom profile to a build script; the profile
//! is the folder of the target directory that `OUT_DIR` lies in:
//! `<target>/[<triple>/]<profile>/build/<package>-<hash>/out` (`debug` for `dev`).

fn main() {
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let profile = std::path::Path::new(&out)
        .ancestors()
        .nth(3)
        .and_then(|p| p.file_name())
        .and_then(|p| p.to_str())
        .unwrap_or("unknown")
        .to_owned();
    println!("cargo:rustc-env=M16IB_BUILD_PROFILE={profile}");
    println!("cargo:rerun-if-changed=build.rs");
}
