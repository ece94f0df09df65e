//! The embedded files are the files of `data/`, each passes its check, and the check
//! refuses what it must: a file no schema knows, a metadata file that disagrees with its
//! table, a table with a bad value.

use crate::check::check;
use crate::files::{self, FILES};

fn embedded(name: &str) -> Option<String> {
    FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| t.to_string())
}

#[test]
fn every_file_of_data_is_embedded_and_passes_its_check() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");
    let mut on_disk: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let listed: Vec<String> = FILES.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(
        listed, on_disk,
        "files.rs lists every file of data/, sorted"
    );
    for (name, text) in FILES {
        let on_disk = std::fs::read_to_string(format!("{dir}/{name}")).unwrap();
        assert_eq!(text, on_disk, "{name} is embedded as it is on disk");
        check(name, text, &embedded).unwrap();
    }
}

#[test]
fn the_check_refuses_unknown_files_and_metadata_that_disagrees_with_its_table() {
    let e = check("notes.txt", "", &embedded).unwrap_err();
    assert!(
        e.contains("data/notes.txt") && e.contains("no schema"),
        "{e}"
    );

    // The stated row count must be the table's.
    let rows = files::OFFCENTRE_META.replacen("\"rows\": 345", "\"rows\": 344", 1);
    assert_ne!(rows, files::OFFCENTRE_META);
    let e = check("offcentre.meta.json", &rows, &embedded).unwrap_err();
    assert!(
        e.contains("states 344 rows") && e.contains("has 345"),
        "{e}"
    );

    // A documented column the table lacks (the time-to-choke table's `t_err` renamed).
    let columns = files::CHOKE_TIME_META.replacen("\"t_err\"", "\"t_error\"", 1);
    assert_ne!(columns, files::CHOKE_TIME_META);
    let e = check("choke_time.meta.json", &columns, &embedded).unwrap_err();
    assert!(e.contains("t_error") && e.contains("header"), "{e}");

    // A table the metadata documents must exist.
    let gone = |name: &str| {
        (name != "critical_compressibility.csv")
            .then(|| embedded(name))
            .flatten()
    };
    let e = check(
        "compressibility.meta.json",
        files::COMPRESSIBILITY_META,
        &gone,
    )
    .unwrap_err();
    assert!(
        e.contains("critical_compressibility.csv") && e.contains("does not exist"),
        "{e}"
    );

    // The provenance must be complete.
    let no_commit = files::CRITICAL_CONSTANT_META.replacen("\"solver_version\"", "\"version\"", 1);
    let e = check("critical_constant.meta.json", &no_commit, &embedded).unwrap_err();
    assert!(
        e.contains("provenance") && e.contains("solver_version"),
        "{e}"
    );

    // A table row with a bad value names file, line and column.
    let mut lines: Vec<&str> = files::OFFCENTRE_CSV.lines().collect();
    let bad_row = lines[2].replacen(|c: char| c.is_ascii_digit(), "x", 1);
    lines[2] = &bad_row;
    let e = check("offcentre.csv", &(lines.join("\n") + "\n"), &embedded).unwrap_err();
    assert!(
        e.contains("data/offcentre.csv") && e.contains("line 3"),
        "{e}"
    );
}

#[test]
fn bad_material_entries_are_refused_with_the_material_named() {
    use crate::materials::parse_materials;
    let bad = files::MATERIALS_JSON.replacen("\"nominal\": 1150.0", "\"nominal\": 5000.0", 1);
    let e = parse_materials(&bad).unwrap_err();
    assert!(e.contains("sylgard527") && e.contains("range"), "{e}");
    let no_source = r#"{"materials":[{"name":"x","kind":"modulus","nominal":1.0,"range":null,"bulk_modulus":null,"density":null,"source":""}]}"#;
    assert!(parse_materials(no_source).unwrap_err().contains("source"));
}
