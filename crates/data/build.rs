// Build script: checks every file in data/ with the crate's own schema (the modules
// below, compiled into the script) before anything embeds them. A malformed table, a
// metadata file that disagrees with its table, or a file no schema knows fails the build
// with the file (and line and column) at fault.

#[path = "src/check.rs"]
#[allow(dead_code, unreachable_pub)]
mod check;
#[path = "src/materials.rs"]
#[allow(dead_code, unreachable_pub)]
mod materials;
#[path = "src/table/mod.rs"]
#[allow(dead_code, unreachable_pub)]
mod table;

use std::path::PathBuf;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        // Cargo shows the script's stderr when it fails; this line is the reason.
        println!("cargo::error={e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?);
    let data = manifest.join("../../data");
    println!("cargo:rerun-if-changed={}", data.display());
    for m in ["src/check.rs", "src/materials.rs", "src/table"] {
        println!("cargo:rerun-if-changed={m}");
    }
    let read = |name: &str| std::fs::read_to_string(data.join(name)).ok();
    let mut names: Vec<String> = std::fs::read_dir(&data)
        .map_err(|e| format!("cannot list {}: {e}", data.display()))?
        .filter_map(|entry| entry.ok())
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    for name in &names {
        println!("cargo:rerun-if-changed={}", data.join(name).display());
        let text = read(name).ok_or_else(|| format!("cannot read data/{name}"))?;
        check::check(name, &text, &read)?;
    }
    Ok(())
}
