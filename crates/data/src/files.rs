//! Every file in `data/`, embedded at compile time. The build script checks each one
//! ([`crate::check`]) and fails on a file it does not know, so a constant here is a file
//! that parsed.

/// `data/branches.csv`: the steady branches at the table's aspect ratios (`softfuse table`).
pub const BRANCHES_CSV: &str = include_str!("../../../data/branches.csv");
/// `data/channel_constant.csv`: the channel fuse's limiting flux over (L/d, W/d) (`softfuse table --channel`).
pub const CHANNEL_CONSTANT_CSV: &str = include_str!("../../../data/channel_constant.csv");
/// `data/channel_constant.meta.json`: its provenance and column documentation.
pub const CHANNEL_CONSTANT_META: &str = include_str!("../../../data/channel_constant.meta.json");
/// `data/choke_time.csv`: the time to choke over (A, Q/Q_c) (`softfuse table --choke`).
pub const CHOKE_TIME_CSV: &str = include_str!("../../../data/choke_time.csv");
/// `data/choke_time.meta.json`: its provenance and column documentation.
pub const CHOKE_TIME_META: &str = include_str!("../../../data/choke_time.meta.json");
/// `data/compressibility.csv`: the cutoff's shift with the compressibility G/K (`softfuse table --compressible`).
pub const COMPRESSIBILITY_CSV: &str = include_str!("../../../data/compressibility.csv");
/// `data/compressibility.meta.json`: its provenance and column documentation (with the cusp table's).
pub const COMPRESSIBILITY_META: &str = include_str!("../../../data/compressibility.meta.json");
/// `data/critical_compressibility.csv`: the compressibility kappa*(A) beyond which the fold is gone.
pub const CRITICAL_COMPRESSIBILITY_CSV: &str =
    include_str!("../../../data/critical_compressibility.csv");
/// `data/critical_constant.csv`: the critical constant C(A) with its error bar (`softfuse table`).
pub const CRITICAL_CONSTANT_CSV: &str = include_str!("../../../data/critical_constant.csv");
/// `data/critical_constant.meta.json`: its provenance and column documentation (with the branches').
pub const CRITICAL_CONSTANT_META: &str = include_str!("../../../data/critical_constant.meta.json");
/// `data/materials.json`: the named elastomers and fluids, each number with its source.
pub const MATERIALS_JSON: &str = include_str!("../../../data/materials.json");
/// `data/offcentre.csv`: the off-centre inlet's cutoff ratio over (A, e/R_o) (`softfuse table --offcentre`).
pub const OFFCENTRE_CSV: &str = include_str!("../../../data/offcentre.csv");
/// `data/offcentre.meta.json`: its provenance and column documentation.
pub const OFFCENTRE_META: &str = include_str!("../../../data/offcentre.meta.json");
/// `data/trip.csv`: the compressible slab's throttled states over (A, kappa/kappa*, Q/Q_c) (`softfuse table --trip`).
pub const TRIP_CSV: &str = include_str!("../../../data/trip.csv");
/// `data/trip_reset.csv`: its fold and reset over (A, kappa/kappa*).
pub const TRIP_RESET_CSV: &str = include_str!("../../../data/trip_reset.csv");
/// `data/trip.meta.json`: their provenance and column documentation.
pub const TRIP_META: &str = include_str!("../../../data/trip.meta.json");
/// `data/trip_law.csv`: the open states below the trip and the reset, the fuse's law's
/// lower branch over (A, kappa/kappa*, Q/Q_c) (`softfuse table --trip-law`).
pub const TRIP_LAW_CSV: &str = include_str!("../../../data/trip_law.csv");
/// `data/trip_law.meta.json`: its provenance and column documentation.
pub const TRIP_LAW_META: &str = include_str!("../../../data/trip_law.meta.json");

/// Every file of `data/` by name, with its text.
pub const FILES: [(&str, &str); 18] = [
    ("branches.csv", BRANCHES_CSV),
    ("channel_constant.csv", CHANNEL_CONSTANT_CSV),
    ("channel_constant.meta.json", CHANNEL_CONSTANT_META),
    ("choke_time.csv", CHOKE_TIME_CSV),
    ("choke_time.meta.json", CHOKE_TIME_META),
    ("compressibility.csv", COMPRESSIBILITY_CSV),
    ("compressibility.meta.json", COMPRESSIBILITY_META),
    ("critical_compressibility.csv", CRITICAL_COMPRESSIBILITY_CSV),
    ("critical_constant.csv", CRITICAL_CONSTANT_CSV),
    ("critical_constant.meta.json", CRITICAL_CONSTANT_META),
    ("materials.json", MATERIALS_JSON),
    ("offcentre.csv", OFFCENTRE_CSV),
    ("offcentre.meta.json", OFFCENTRE_META),
    ("trip.csv", TRIP_CSV),
    ("trip.meta.json", TRIP_META),
    ("trip_law.csv", TRIP_LAW_CSV),
    ("trip_law.meta.json", TRIP_LAW_META),
    ("trip_reset.csv", TRIP_RESET_CSV),
];
