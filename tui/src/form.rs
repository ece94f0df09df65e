//! The form: its input fields (`FieldId`, in display order) and the editable text of
//! each (`Input`: characters, a cursor, a length limit). What the text means is the
//! design crate's business; how keys edit it is `app`'s.

use softfuse_design::calc::Param;

/// The form's input fields, in display order (row 0 of the form is the solve-for
/// selector).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldId {
    Radius,
    Depth,
    Gap,
    Modulus,
    Viscosity,
    Target,
    Flux,
    Tolerances,
    /// The slab's bulk modulus `K` (or `nu=...`); empty: incompressible assumed.
    Bulk,
    /// The inlet's distance from the centre; empty: centred.
    InletOffset,
}

/// Rows of the form: the solve-for selector, then every field.
pub const FORM_ROWS: usize = FieldId::ALL.len() + 1;

impl FieldId {
    pub const ALL: [FieldId; 10] = [
        FieldId::Radius,
        FieldId::Depth,
        FieldId::Gap,
        FieldId::Modulus,
        FieldId::Viscosity,
        FieldId::Target,
        FieldId::Flux,
        FieldId::Tolerances,
        FieldId::Bulk,
        FieldId::InletOffset,
    ];

    pub fn label(self) -> &'static str {
        match self {
            FieldId::Radius => "radius R_o",
            FieldId::Depth => "depth d",
            FieldId::Gap => "gap b",
            FieldId::Modulus => "modulus G",
            FieldId::Viscosity => "viscosity mu",
            FieldId::Target => "target Q_c",
            FieldId::Flux => "operating Q",
            FieldId::Tolerances => "tolerances",
            FieldId::Bulk => "bulk modulus",
            FieldId::InletOffset => "inlet offset",
        }
    }

    pub fn param(self) -> Option<Param> {
        match self {
            FieldId::Radius => Some(Param::Radius),
            FieldId::Depth => Some(Param::Depth),
            FieldId::Gap => Some(Param::Gap),
            FieldId::Modulus => Some(Param::Modulus),
            FieldId::Viscosity => Some(Param::Viscosity),
            _ => None,
        }
    }

    pub(crate) fn of(p: Param) -> FieldId {
        match p {
            Param::Radius => FieldId::Radius,
            Param::Depth => FieldId::Depth,
            Param::Gap => FieldId::Gap,
            Param::Modulus => FieldId::Modulus,
            Param::Viscosity => FieldId::Viscosity,
        }
    }

    pub(crate) fn index(self) -> usize {
        FieldId::ALL.iter().position(|f| *f == self).unwrap_or(0)
    }
}

/// Longest text a field holds (pasting a novel stops here).
pub const MAX_FIELD_CHARS: usize = 64;

/// One editable line of text with a cursor (in characters).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Input {
    pub text: String,
    pub cursor: usize,
}

impl Input {
    pub(crate) fn new(text: &str) -> Self {
        Self {
            text: text.to_string(),
            cursor: text.chars().count(),
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.text.chars().count()
    }

    pub(crate) fn byte_at(&self, char_index: usize) -> usize {
        self.text
            .char_indices()
            .nth(char_index)
            .map_or(self.text.len(), |(i, _)| i)
    }

    /// Inserts what fits; returns how many characters were dropped.
    pub(crate) fn insert(&mut self, s: &str) -> usize {
        let mut dropped = 0;
        for c in s.chars() {
            if c.is_control() {
                continue;
            }
            if self.len() >= MAX_FIELD_CHARS {
                dropped += 1;
                continue;
            }
            let at = self.byte_at(self.cursor);
            self.text.insert(at, c);
            self.cursor += 1;
        }
        dropped
    }

    pub(crate) fn backspace(&mut self) {
        if self.cursor > 0 {
            let at = self.byte_at(self.cursor - 1);
            self.text.remove(at);
            self.cursor -= 1;
        }
    }

    pub(crate) fn delete(&mut self) {
        if self.cursor < self.len() {
            let at = self.byte_at(self.cursor);
            self.text.remove(at);
        }
    }
}
