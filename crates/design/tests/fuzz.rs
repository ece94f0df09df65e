//! Fuzz of the unit parser and the tolerance parser: random byte strings, random mixes
//! of digits, signs, exponents and unit fragments, and mutations of valid inputs. Every
//! input must give a positive finite SI value or a one-line error naming the field;
//! never a panic, never NaN.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_design::Param;
use softfuse_design::calc::parse_tolerance;
use softfuse_design::query::parse_field;
use softfuse_design::units::{Kind, parse};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn pick<'a>(&mut self, v: &[&'a str]) -> &'a str {
        v[(self.next() % v.len() as u64) as usize]
    }
}

const FRAGMENTS: &[&str] = &[
    "0", "1", "2", "5", "9", ".", "-", "+", "e", "E", "e-", "e+", " ", "  ", "m", "mm", "um", "µm",
    "μm", "nm", "cm", "Pa", "kPa", "MPa", "bar", "psi", "Pa.s", "Pa*s", "mPa.s", "cP", "P",
    "m^3/s", "mL/min", "ml/min", "uL/s", "L/min", "mL/h", "/", "^", "*", "%", "=", "gap",
    "modulus", "inf", "NaN", "\u{0}", "\t", "\n", "é", "😀", "1e308", "1e-320",
];

const KINDS: [Kind; 5] = [
    Kind::Length,
    Kind::Pressure,
    Kind::Viscosity,
    Kind::Flux,
    Kind::Density,
];

fn check(kind: Kind, text: &str) {
    match parse("field", kind, text) {
        Ok(v) => assert!(v.is_finite() && v > 0.0, "{text:?} -> {v}"),
        Err(e) => {
            let m = e.to_string();
            assert!(m.starts_with("field: "), "{text:?}: {m}");
            assert!(!m.contains('\n') && m.len() < 400, "{text:?}: {m}");
        }
    }
}

#[test]
fn random_strings_never_panic_or_give_nan() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut tried = 0usize;
    let mut accepted = 0usize;
    // Fragment soups.
    for _ in 0..60_000 {
        let n = 1 + rng.next() % 6;
        let s: String = (0..n).map(|_| rng.pick(FRAGMENTS)).collect();
        let kind = KINDS[(rng.next() % 5) as usize];
        check(kind, &s);
        accepted += usize::from(parse("field", kind, &s).is_ok());
        tried += 1;
    }
    // Raw bytes (lossily decoded).
    for _ in 0..40_000 {
        let n = (rng.next() % 24) as usize;
        let bytes: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
        let s = String::from_utf8_lossy(&bytes);
        check(KINDS[(rng.next() % 5) as usize], &s);
        tried += 1;
    }
    // Mutations of valid inputs: delete, duplicate or replace one character.
    let valid = [
        "100um",
        "0.1 mm",
        "880Pa",
        "1.2 kPa",
        "1 mPa.s",
        "0.5 Pa*s",
        "20 mL/min",
        "3.3e-7 m^3/s",
    ];
    for _ in 0..20_000 {
        let v: Vec<char> = rng.pick(&valid).chars().collect();
        let i = (rng.next() % v.len() as u64) as usize;
        let mut m = v.clone();
        match rng.next() % 3 {
            0 => {
                m.remove(i);
            }
            1 => m.insert(i, v[i]),
            _ => m[i] = rng.pick(FRAGMENTS).chars().next().unwrap_or('x'),
        }
        let s: String = m.into_iter().collect();
        check(KINDS[(rng.next() % 5) as usize], &s);
        tried += 1;
    }
    // Tolerances and material-aware fields on the same soups.
    for _ in 0..20_000 {
        let s: String = (0..1 + rng.next() % 5)
            .map(|_| rng.pick(FRAGMENTS))
            .collect();
        if let Ok((_, spec)) = parse_tolerance(&s) {
            let _ = spec;
        }
        let p = Param::ALL[(rng.next() % 5) as usize];
        if let Ok(f) = parse_field(p, &s) {
            assert!(f.value.is_finite() && f.value > 0.0, "{s:?}");
        }
        tried += 1;
    }
    assert_eq!(tried, 140_000);
    // The soups do contain valid quantities: the fuzz reaches the accepting paths.
    assert!(accepted > 50, "{accepted}");
    eprintln!("unit parser fuzz: {tried} inputs, {accepted} accepted soups");
}
