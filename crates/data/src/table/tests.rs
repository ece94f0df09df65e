// Tests of the table schema: messages, round trips, and the committed files.

use super::*;

const HEADER: &str = "aspect,c_crit,c_err,f_crit,beta_crit,l_bl,w0_over_f,c_default\n";

fn table(rows: &[&str]) -> String {
    let mut s = HEADER.to_string();
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

fn good_rows() -> Vec<String> {
    (1..=9)
        .map(|k| format!("{k},1.5,1e-4,{},0.66,0.17,0.1,1.5001", 1.5 * k as f64))
        .chain(std::iter::once(
            "inf,1.4,1e-4,1.4,0.66,0.17,,1.4001".to_string(),
        ))
        .collect()
}

#[test]
fn accepts_a_well_formed_table() {
    let rows = good_rows();
    let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
    let t = parse_critical("t.csv", &table(&refs)).expect("valid");
    assert_eq!(t.len(), 10);
    assert!(t[9].aspect.is_infinite());
    assert_eq!(t[9].w0_over_f, None);
}

#[test]
fn names_file_line_and_column_of_a_nan_and_of_text() {
    let mut rows = good_rows();
    rows[3] = "4,NaN,1e-4,6,0.66,0.17,0.1,1.5".into();
    let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
    let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "t.csv, line 5, column `c_crit`: `NaN` is not a positive finite number"
    );
    rows[3] = "4,1.5,1e-4,6,big,0.17,0.1,1.5".into();
    let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
    let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "t.csv, line 5, column `beta_crit`: `big` is not a number in (0, 1)"
    );
}

#[test]
fn rejects_truncated_rows_missing_columns_and_disorder() {
    let mut rows = good_rows();
    rows[2] = "3,1.5,1e-4".into();
    let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
    let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
    assert!(
        matches!(
            e,
            TableError::FieldCount {
                line: 4,
                found: 3,
                expected: 8,
                ..
            }
        ),
        "{e}"
    );

    let e = parse_critical("t.csv", "aspect,c_crit\n1,2\n").unwrap_err();
    assert!(
        matches!(
            e,
            TableError::MissingColumn {
                column: "c_err",
                ..
            }
        ),
        "{e}"
    );

    let mut rows = good_rows();
    rows.swap(1, 2);
    let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
    let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
    assert!(matches!(e, TableError::Unsorted { line: 4, .. }), "{e}");

    let e = parse_critical("t.csv", "").unwrap_err();
    assert!(matches!(e, TableError::Empty { .. }), "{e}");
    let e = parse_critical("t.csv", &table(&["1,1.5,1e-4,1.5,0.66,0.17,0.1,1.5"])).unwrap_err();
    assert!(matches!(e, TableError::TooFewRows { rows: 1, .. }), "{e}");
}

#[test]
fn a_branch_flag_other_than_0_or_1_is_refused() {
    let mut text = column_names::<BranchRow>().collect::<Vec<_>>().join(",");
    text.push_str("\n2,4.2,8.4,4.2,1.0,0.66,0.34,0.5,0.1,2\n");
    let e = read::<BranchRow>("b.csv", &text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "b.csv, line 2, column `stable`: `2` is not 0 or 1"
    );
}

/// The declared columns are the struct's fields: a row written with serde's own
/// header has the header `write` puts first.
fn serde_header<T: TableRow>(row: &T) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(row).unwrap();
    let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
    text.lines().next().unwrap().to_string()
}

#[test]
fn every_schema_writes_what_it_reads() {
    let critical = CriticalRow {
        aspect: 8.57,
        c_crit: 1.4356960123,
        c_err: 5.9e-5,
        f_crit: 12.3039148254,
        beta_crit: 0.66,
        l_bl: 0.17,
        w0_over_f: None,
        c_default: 1.43575,
    };
    assert_eq!(
        serde_header(&critical),
        column_names::<CriticalRow>().collect::<Vec<_>>().join(",")
    );
    let text = write(&[critical]).unwrap();
    assert_eq!(
        text,
        "aspect,c_crit,c_err,f_crit,beta_crit,l_bl,w0_over_f,c_default\n8.57,1.4356960123,5.900e-5,12.3039148254,0.66000000,0.17000000,,1.4357500000\n"
    );
    assert_eq!(read::<CriticalRow>("t", &text).unwrap(), vec![critical]);

    let branch = BranchRow {
        aspect: f64::INFINITY,
        c_crit: 1.2,
        flux: 0.6,
        rim_flux: 0.6,
        flux_ratio: 0.5,
        bulge_height: 0.25,
        min_gap: 0.75,
        w0: Some(0.125),
        l_bl: 0.5,
        stable: true,
    };
    assert_eq!(
        serde_header(&branch),
        column_names::<BranchRow>().collect::<Vec<_>>().join(",")
    );
    let text = write(&[branch]).unwrap();
    assert!(text.ends_with("\ninf,1.2000000000,0.6000000000,0.6000000000,0.5000000000,0.2500000000,0.7500000000,0.1250000000,0.50000000,1\n"), "{text}");
    assert_eq!(read::<BranchRow>("t", &text).unwrap(), vec![branch]);

    let shift = ShiftRow {
        aspect: 1.0,
        kappa: 1e-6,
        delta: 1.25e-4,
        delta_err: 5.5e-7,
        c_crit: 13.9,
        beta_crit: 0.67,
        l_bl: 0.0575,
    };
    assert_eq!(
        serde_header(&shift),
        column_names::<ShiftRow>().collect::<Vec<_>>().join(",")
    );
    let text = write(&[shift]).unwrap();
    assert!(
        text.ends_with("\n1,1e-6,1.250000000e-4,5.500e-7,13.9000000000,0.67000000,0.05750000\n"),
        "{text}"
    );
    assert_eq!(read::<ShiftRow>("t", &text).unwrap(), vec![shift]);

    let cusp = CuspRow {
        aspect: 2.0,
        kappa_star: 2.0624432e-4,
        kappa_star_err: 9.756e-7,
        beta_cusp: 0.71655,
        lambda_cusp: 4.2331737,
    };
    assert_eq!(
        serde_header(&cusp),
        column_names::<CuspRow>().collect::<Vec<_>>().join(",")
    );
    let text = write(&[cusp]).unwrap();
    assert!(
        text.ends_with("\n2,2.0624432e-4,9.756e-7,0.716550,4.2331737\n"),
        "{text}"
    );
    assert_eq!(read::<CuspRow>("t", &text).unwrap(), vec![cusp]);

    let channel = ChannelRow {
        channel_length: 8.0,
        channel_width: 16.0,
        bonded: true,
        folds: true,
        c_crit: 1.56625408,
        c_err: 3.1e-2,
        beta: 0.717,
        bulge_from_outlet: 0.18,
        bulge_from_wall: 8.0,
        inlet_pressure: 20.5,
    };
    assert_eq!(
        serde_header(&channel),
        column_names::<ChannelRow>().collect::<Vec<_>>().join(",")
    );
    let text = write(&[channel]).unwrap();
    assert!(
        text.ends_with("\n8.000,16.000,1,1,1.56625408,3.100e-2,0.71700,0.18000,8.00000,20.50000\n"),
        "{text}"
    );
    assert_eq!(read::<ChannelRow>("t", &text).unwrap(), vec![channel]);
}

/// The committed tables are exactly what the schema writes: reading and writing them
/// again gives the same bytes (so `softfuse table` and the readers agree on every
/// column and every digit).
#[test]
fn the_committed_tables_are_what_the_schema_writes() {
    fn same<T: TableRow>(file: &str, text: &str) {
        let rows: Vec<T> = read(file, text).unwrap();
        assert!(rows.len() >= MIN_ROWS, "{file}");
        assert_eq!(write(&rows).unwrap(), text, "{file}");
    }
    same::<CriticalRow>("critical_constant.csv", crate::files::CRITICAL_CONSTANT_CSV);
    same::<BranchRow>("branches.csv", crate::files::BRANCHES_CSV);
    same::<ShiftRow>("compressibility.csv", crate::files::COMPRESSIBILITY_CSV);
    same::<CuspRow>(
        "critical_compressibility.csv",
        crate::files::CRITICAL_COMPRESSIBILITY_CSV,
    );
    same::<ChokeRow>("choke_time.csv", crate::files::CHOKE_TIME_CSV);
    same::<OffCentreRow>("offcentre.csv", crate::files::OFFCENTRE_CSV);
    same::<ChannelRow>("channel_constant.csv", crate::files::CHANNEL_CONSTANT_CSV);
}
