// The schemas of the trip tables (`trip.csv`, `trip_reset.csv`): the throttled states
// and the reset of a compressible slab, each row with its pressures at eight ports.

use super::*;

/// The inlet ports of the trip tables' pressure columns, as fractions `r_in/R_o`, in
/// column order (`p_0002` ... `p_05`): each holds the steady pressure per unit FSI
/// parameter there, `P(r_in)/F` (units of `G b/d` per unit `F`, the rim at zero).
pub const TRIP_PORTS: [f64; 8] = [0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5];
const PORT_NAMES: [&str; 8] = [
    "p_0002", "p_0005", "p_001", "p_002", "p_005", "p_01", "p_02", "p_05",
];

/// The first port whose pressure is not positive and finite.
fn invalid_port(values: [f64; 8]) -> Option<&'static str> {
    PORT_NAMES
        .iter()
        .zip(values)
        .find(|(_, v)| !positive(*v))
        .map(|(n, _)| *n)
}

/// The eight pressure fields of a trip row and its accessors.
macro_rules! port_fields {
    ($(#[$meta:meta])* pub struct $name:ident { $($(#[$fmeta:meta])* pub $field:ident: $ty:ty,)* }) => {
        $(#[$meta])*
        pub struct $name {
            $($(#[$fmeta])* pub $field: $ty,)*
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_0002: f64,
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_0005: f64,
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_001: f64,
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_002: f64,
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_005: f64,
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_01: f64,
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_02: f64,
            #[serde(serialize_with = "digits::sci::<9, _>")]
            pub p_05: f64,
            /// Largest `|table mesh / error mesh - 1|` of the pressures.
            #[serde(serialize_with = "digits::sci::<3, _>")]
            pub pressure_err: f64,
        }

        impl $name {
            /// The pressures per unit flux at [`TRIP_PORTS`], in order.
            pub fn pressures(&self) -> [f64; 8] {
                [
                    self.p_0002, self.p_0005, self.p_001, self.p_002,
                    self.p_005, self.p_01, self.p_02, self.p_05,
                ]
            }

            /// Sets the pressures per unit flux at [`TRIP_PORTS`], in order.
            pub fn with_pressures(mut self, v: [f64; 8]) -> Self {
                [
                    self.p_0002, self.p_0005, self.p_001, self.p_002,
                    self.p_005, self.p_01, self.p_02, self.p_05,
                ] = v;
                self
            }
        }
    };
}

/// The pressure columns' meanings (shared by both trip tables).
macro_rules! port_columns {
    ($what:literal) => {
        [
            (
                "p_0002",
                concat!(
                    "P/F of ",
                    $what,
                    " at the port r_in/R_o = 0.002 (units of G b/d per F)"
                ),
            ),
            ("p_0005", concat!("P/F of ", $what, " at r_in/R_o = 0.005")),
            ("p_001", concat!("P/F of ", $what, " at r_in/R_o = 0.01")),
            ("p_002", concat!("P/F of ", $what, " at r_in/R_o = 0.02")),
            ("p_005", concat!("P/F of ", $what, " at r_in/R_o = 0.05")),
            ("p_01", concat!("P/F of ", $what, " at r_in/R_o = 0.1")),
            ("p_02", concat!("P/F of ", $what, " at r_in/R_o = 0.2")),
            ("p_05", concat!("P/F of ", $what, " at r_in/R_o = 0.5")),
        ]
    };
}

port_fields! {
    /// One row of `trip.csv`: the throttled steady state of a compressible slab at one
    /// `(A, kappa, Q/Q_c)`, on the table mesh.
    #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
    pub struct TripRow {
        /// `A = R_o/d`.
        #[serde(serialize_with = "digits::aspect")]
        pub aspect: f64,
        /// `kappa/kappa*(A)` (the grid's coordinate).
        #[serde(serialize_with = "digits::fixed::<4, _>")]
        pub kappa_fraction: f64,
        /// `kappa = G/K`.
        #[serde(serialize_with = "digits::sci::<6, _>")]
        pub kappa: f64,
        /// `Q/Q_c`, `Q_c` the fold on the same mesh.
        #[serde(serialize_with = "digits::fixed::<4, _>")]
        pub flux_ratio: f64,
        /// Minimum gap (units of b).
        #[serde(serialize_with = "digits::sci::<6, _>")]
        pub min_gap: f64,
        /// `|table mesh - error mesh|` of the minimum gap.
        #[serde(serialize_with = "digits::sci::<3, _>")]
        pub min_gap_err: f64,
        /// Where the minimum gap is, `A - r` (slab depths).
        #[serde(serialize_with = "digits::sci::<4, _>")]
        pub neck: f64,
        /// Gap at the axis (units of b).
        #[serde(serialize_with = "digits::fixed::<6, _>")]
        pub central_gap: f64,
    }
}

const TRIP_COLUMNS: [Column; 17] = {
    let ports = port_columns!("the throttled state");
    [
        ("aspect", "A = R_o/d"),
        (
            "kappa_fraction",
            "kappa/kappa*(A), kappa* from critical_compressibility.csv",
        ),
        ("kappa", "G/K"),
        ("flux_ratio", "Q/Q_c, Q_c the fold on the same mesh"),
        (
            "min_gap",
            "minimum gap of the throttled state (units of b), table mesh",
        ),
        ("min_gap_err", "|min_gap(table mesh) - min_gap(error mesh)|"),
        ("neck", "A - r of the minimum gap (slab depths)"),
        ("central_gap", "gap at the axis 1 + w(0) (units of b)"),
        ports[0],
        ports[1],
        ports[2],
        ports[3],
        ports[4],
        ports[5],
        ports[6],
        ports[7],
        (
            "pressure_err",
            "largest |P(table mesh)/P(error mesh) - 1| over the ports",
        ),
    ]
};

impl TableRow for TripRow {
    const COLUMNS: &'static [Column] = &TRIP_COLUMNS;
    fn accepted(column: &str) -> &'static str {
        match column {
            "kappa_fraction" | "min_gap" => UNIT,
            "min_gap_err" | "pressure_err" => NON_NEGATIVE,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            ("kappa_fraction", unit_interval(self.kappa_fraction)),
            ("kappa", positive(self.kappa)),
            (
                "flux_ratio",
                positive(self.flux_ratio) && self.flux_ratio > 1.0,
            ),
            ("min_gap", unit_interval(self.min_gap)),
            ("min_gap_err", non_negative(self.min_gap_err)),
            ("neck", positive(self.neck)),
            ("central_gap", positive(self.central_gap)),
            ("pressure_err", non_negative(self.pressure_err)),
        ])
        .or_else(|| invalid_port(self.pressures()))
    }
}

port_fields! {
    /// One row of `trip_reset.csv`: the fold and the lower turning point (the reset) of a
    /// compressible slab at one `(A, kappa)`, on the table mesh; its pressures are the
    /// fold's (the open state just below the trip).
    #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
    pub struct ResetRow {
        /// `A = R_o/d`.
        #[serde(serialize_with = "digits::aspect")]
        pub aspect: f64,
        /// `kappa/kappa*(A)`.
        #[serde(serialize_with = "digits::fixed::<4, _>")]
        pub kappa_fraction: f64,
        /// `kappa = G/K`.
        #[serde(serialize_with = "digits::sci::<6, _>")]
        pub kappa: f64,
        /// `C(A, kappa)` on the table mesh.
        #[serde(serialize_with = "digits::fixed::<10, _>")]
        pub c_crit: f64,
        /// `Q_r/Q_c`: the lower turning point over the fold.
        #[serde(serialize_with = "digits::fixed::<9, _>")]
        pub reset_ratio: f64,
        /// `|table mesh - error mesh|` of the reset ratio.
        #[serde(serialize_with = "digits::sci::<3, _>")]
        pub reset_err: f64,
        /// Minimum gap at the fold (units of b).
        #[serde(serialize_with = "digits::fixed::<6, _>")]
        pub fold_min_gap: f64,
        /// Minimum gap at the reset (units of b).
        #[serde(serialize_with = "digits::fixed::<6, _>")]
        pub reset_min_gap: f64,
    }
}

const RESET_COLUMNS: [Column; 17] = {
    let ports = port_columns!("the fold (the open state just below the trip)");
    [
        ("aspect", "A = R_o/d"),
        (
            "kappa_fraction",
            "kappa/kappa*(A), kappa* from critical_compressibility.csv",
        ),
        ("kappa", "G/K"),
        ("c_crit", "C(A, kappa) on the table mesh"),
        (
            "reset_ratio",
            "Q_r/Q_c: the branch's lower turning point over its fold, table mesh",
        ),
        (
            "reset_err",
            "|reset_ratio(table mesh) - reset_ratio(error mesh)|",
        ),
        ("fold_min_gap", "minimum gap at the fold (units of b)"),
        ("reset_min_gap", "minimum gap at the reset (units of b)"),
        ports[0],
        ports[1],
        ports[2],
        ports[3],
        ports[4],
        ports[5],
        ports[6],
        ports[7],
        (
            "pressure_err",
            "largest |P(table mesh)/P(error mesh) - 1| over the ports",
        ),
    ]
};

impl TableRow for ResetRow {
    const COLUMNS: &'static [Column] = &RESET_COLUMNS;
    fn accepted(column: &str) -> &'static str {
        match column {
            "kappa_fraction" | "reset_ratio" | "fold_min_gap" | "reset_min_gap" => UNIT,
            "reset_err" | "pressure_err" => NON_NEGATIVE,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            ("kappa_fraction", unit_interval(self.kappa_fraction)),
            ("kappa", positive(self.kappa)),
            ("c_crit", positive(self.c_crit)),
            ("reset_ratio", unit_interval(self.reset_ratio)),
            ("reset_err", non_negative(self.reset_err)),
            ("fold_min_gap", unit_interval(self.fold_min_gap)),
            ("reset_min_gap", unit_interval(self.reset_min_gap)),
            ("pressure_err", non_negative(self.pressure_err)),
        ])
        .or_else(|| invalid_port(self.pressures()))
    }
}

port_fields! {
    /// One row of `trip_law.csv`: a state of the fuse's law not in `trip.csv`, on the table
    /// mesh: an open state below the trip (`throttled` 0, `flux_ratio` in [0, 1], 1 the
    /// fold) or the reset, the throttled branch's lowest state (`throttled` 1,
    /// `flux_ratio` = Q_r/Q_c). `kappa_fraction` 0 is the incompressible slab (open
    /// states only).
    #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
    pub struct LawRow {
        /// `A = R_o/d`.
        #[serde(serialize_with = "digits::aspect")]
        pub aspect: f64,
        /// `kappa/kappa*(A)`; 0 for the incompressible slab.
        #[serde(serialize_with = "digits::fixed::<4, _>")]
        pub kappa_fraction: f64,
        /// `kappa = G/K`.
        #[serde(serialize_with = "digits::sci::<6, _>")]
        pub kappa: f64,
        /// On the throttled branch (its reset) rather than the open one.
        #[serde(
            serialize_with = "digits::flag",
            deserialize_with = "digits::read_flag"
        )]
        pub throttled: bool,
        /// `Q/Q_c`, `Q_c` the fold on the same mesh.
        #[serde(serialize_with = "digits::fixed::<9, _>")]
        pub flux_ratio: f64,
        /// Minimum gap (units of b).
        #[serde(serialize_with = "digits::sci::<6, _>")]
        pub min_gap: f64,
        /// `|table mesh - error mesh|` of the minimum gap.
        #[serde(serialize_with = "digits::sci::<3, _>")]
        pub min_gap_err: f64,
    }
}

const LAW_COLUMNS: [Column; 16] = {
    let ports = port_columns!("the state");
    [
        ("aspect", "A = R_o/d"),
        (
            "kappa_fraction",
            "kappa/kappa*(A), kappa* from critical_compressibility.csv; 0: incompressible",
        ),
        ("kappa", "G/K (0: incompressible)"),
        (
            "throttled",
            "0: an open state below the trip; 1: the reset (the throttled branch's lowest state)",
        ),
        (
            "flux_ratio",
            "Q/Q_c, Q_c the fold on the same mesh (1: the fold; the reset: Q_r/Q_c)",
        ),
        (
            "min_gap",
            "minimum gap of the state (units of b), table mesh",
        ),
        ("min_gap_err", "|min_gap(table mesh) - min_gap(error mesh)|"),
        ports[0],
        ports[1],
        ports[2],
        ports[3],
        ports[4],
        ports[5],
        ports[6],
        ports[7],
        (
            "pressure_err",
            "largest |P(table mesh)/P(error mesh) - 1| over the ports",
        ),
    ]
};

impl TableRow for LawRow {
    const COLUMNS: &'static [Column] = &LAW_COLUMNS;
    fn accepted(column: &str) -> &'static str {
        match column {
            "throttled" => FLAG,
            "kappa_fraction" => "a number in [0, 1)",
            "kappa" | "min_gap_err" | "pressure_err" => NON_NEGATIVE,
            "flux_ratio" => "a number in [0, 1]",
            "min_gap" => "a number in (0, 1]",
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            (
                "kappa_fraction",
                self.kappa_fraction >= 0.0 && self.kappa_fraction < 1.0,
            ),
            ("kappa", non_negative(self.kappa)),
            ("flux_ratio", (0.0..=1.0).contains(&self.flux_ratio)),
            ("min_gap", self.min_gap > 0.0 && self.min_gap <= 1.0),
            ("min_gap_err", non_negative(self.min_gap_err)),
            ("pressure_err", non_negative(self.pressure_err)),
        ])
        .or_else(|| invalid_port(self.pressures()))
    }
}
