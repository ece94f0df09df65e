//! The form: the geometry it designs (`Geometry`: the radial cell or the channel fuse,
//! each with its fields in display order), its input fields (`FieldId`) and the editable
//! text of each (`Input`: characters, a cursor, a length limit). What the text means is
//! the design crate's business; how keys edit it is `app`'s.

use softfuse_design::calc::Param;
use softfuse_design::channel_size::ChannelParam;

/// The fuse the form designs; each has its own fields, and the fields they share (depth,
/// gap, modulus, viscosity, target, operating flux) hold one text for both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// The radial cell (Eq. 5 and the solver table).
    Radial,
    /// The channel fuse (the channel surrogate, bonded side walls).
    Channel,
}

impl Geometry {
    /// Every geometry, in the order the geometry key cycles through them.
    pub const ALL: [Geometry; 2] = [Geometry::Radial, Geometry::Channel];

    pub fn label(self) -> &'static str {
        match self {
            Geometry::Radial => "radial cell",
            Geometry::Channel => "channel fuse",
        }
    }

    pub fn next(self) -> Self {
        let k = Self::ALL.iter().position(|&g| g == self).unwrap_or(0);
        Self::ALL[(k + 1) % Self::ALL.len()]
    }

    /// The fields the form shows for this geometry, in display order.
    pub fn fields(self) -> &'static [FieldId] {
        match self {
            Geometry::Radial => &FieldId::RADIAL,
            Geometry::Channel => &FieldId::CHANNEL,
        }
    }
}

/// Every input field (the radial cell's first, in their display order, then the
/// channel's own); row 0 of the form is the solve-for selector, and the geometry's
/// fields follow it.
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
    /// The channel's length `L` along the flow.
    ChannelLength,
    /// The channel's width `W`.
    ChannelWidth,
    /// The supply of the time run at the operating flux (Ctrl-O): the pump or source and
    /// the state it starts from; empty: an ideal pump from the undeformed cell.
    Supply,
}

/// Rows of the tallest form that take the focus: the solve-for selector, then the
/// radial cell's fields (the geometry row above them is cycled by its key).
pub const FORM_ROWS: usize = FieldId::RADIAL.len() + 1;

impl FieldId {
    /// Every field, in the order of the app's text arrays.
    pub const ALL: [FieldId; 13] = [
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
        FieldId::ChannelLength,
        FieldId::ChannelWidth,
        FieldId::Supply,
    ];

    /// The radial cell's fields, in display order.
    pub const RADIAL: [FieldId; 11] = [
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
        FieldId::Supply,
    ];

    /// The channel fuse's fields, in display order.
    pub const CHANNEL: [FieldId; 8] = [
        FieldId::ChannelLength,
        FieldId::ChannelWidth,
        FieldId::Depth,
        FieldId::Gap,
        FieldId::Modulus,
        FieldId::Viscosity,
        FieldId::Target,
        FieldId::Flux,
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
            FieldId::ChannelLength => "length L",
            FieldId::ChannelWidth => "width W",
            FieldId::Supply => "supply",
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

    /// The channel fuse's input this field holds, if any.
    pub fn channel_param(self) -> Option<ChannelParam> {
        match self {
            FieldId::ChannelLength => Some(ChannelParam::Length),
            FieldId::ChannelWidth => Some(ChannelParam::Width),
            FieldId::Depth => Some(ChannelParam::Depth),
            FieldId::Gap => Some(ChannelParam::Gap),
            FieldId::Modulus => Some(ChannelParam::Modulus),
            FieldId::Viscosity => Some(ChannelParam::Viscosity),
            _ => None,
        }
    }

    /// Whether every geometry has this field (one text for all).
    pub fn is_shared(self) -> bool {
        Geometry::ALL.iter().all(|g| g.fields().contains(&self))
    }

    pub(crate) fn of_channel(p: ChannelParam) -> FieldId {
        match p {
            ChannelParam::Length => FieldId::ChannelLength,
            ChannelParam::Width => FieldId::ChannelWidth,
            ChannelParam::Depth => FieldId::Depth,
            ChannelParam::Gap => FieldId::Gap,
            ChannelParam::Modulus => FieldId::Modulus,
            ChannelParam::Viscosity => FieldId::Viscosity,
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
