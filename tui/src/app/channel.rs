//! The channel fuse as the app sees it: its fields parsed (each bad one marked), the
//! cutoff or the sizing from softfuse-design's `channel` and `channel_size` with the
//! channel surrogate, the operating flux against the cutoff, the channel's export, and
//! the command lines of its full solves (the TUI runs none of them).

use super::*;
use softfuse_design::DesignError;
use softfuse_design::channel::{ChannelCutoff, ChannelDesign, ChannelText};
use softfuse_design::channel_size::ChannelSizing;
use softfuse_design::surrogate::channel::ChannelSurrogate;

/// The channel's own fields as the app starts: the README's wide channel, `L/d = 8` and
/// `W/d = 32` at the shared 2 mm depth.
pub(super) const DEFAULT_LENGTH: &str = "16mm";
pub(super) const DEFAULT_WIDTH: &str = "64mm";

/// The channel's solve-for choices, in the order the selector cycles through them.
pub const CHANNEL_SOLVE_CHOICES: [Option<ChannelParam>; 7] = [
    None,
    Some(ChannelParam::Gap),
    Some(ChannelParam::Depth),
    Some(ChannelParam::Modulus),
    Some(ChannelParam::Viscosity),
    Some(ChannelParam::Width),
    Some(ChannelParam::Length),
];

/// The channel's inputs in the order of `ChannelText` and the CLI's flags.
const INPUTS: [ChannelParam; 6] = [
    ChannelParam::Length,
    ChannelParam::Width,
    ChannelParam::Depth,
    ChannelParam::Gap,
    ChannelParam::Modulus,
    ChannelParam::Viscosity,
];

/// The operating flux against the channel's cutoff.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelOperating {
    /// `Q` (m^3/s).
    pub flux: f64,
    /// `Q/Q_c`.
    pub flux_ratio: f64,
    /// `Lambda = 12 mu (Q/W) d^2/(G b^4)`.
    pub flux_parameter: f64,
}

/// The channel fuse's evaluation: its cutoff (the first solution's when sizing), the
/// sizing with every solution, the operating flux and the validity warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelEvaluation {
    pub cutoff: ChannelCutoff,
    pub sizing: Option<ChannelSizing>,
    pub operating: Option<ChannelOperating>,
    pub warnings: Vec<String>,
}

/// The units of a channel input.
pub fn channel_kind(p: ChannelParam) -> Kind {
    match p {
        ChannelParam::Modulus => Kind::Pressure,
        ChannelParam::Viscosity => Kind::Viscosity,
        _ => Kind::Length,
    }
}

/// The symbol of a channel input.
pub fn channel_symbol(p: ChannelParam) -> &'static str {
    match p {
        ChannelParam::Gap => "b",
        ChannelParam::Modulus => "G",
        ChannelParam::Viscosity => "mu",
        ChannelParam::Depth => "d",
        ChannelParam::Width => "W",
        ChannelParam::Length => "L",
    }
}

/// Parses one channel input as `ChannelDesign::parse` does, for marking its field.
fn check(p: ChannelParam, text: &str) -> Result<f64, DesignError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(DesignError::Conflict {
            field: p.name(),
            reason: format!("missing; give {}", channel_kind(p).accepted()),
        });
    }
    let radial = |q: Param| query::parse_field(q, t).map(|f| f.value);
    match p {
        ChannelParam::Length | ChannelParam::Width => units::parse(p.name(), Kind::Length, t),
        ChannelParam::Depth => radial(Param::Depth),
        ChannelParam::Gap => radial(Param::Gap),
        ChannelParam::Modulus => radial(Param::Modulus),
        ChannelParam::Viscosity => radial(Param::Viscosity),
    }
}

/// The field an error names, if it names one of the channel's.
fn field_named(name: &str) -> Option<FieldId> {
    match name {
        "target" => Some(FieldId::Target),
        "flux" => Some(FieldId::Flux),
        _ => INPUTS
            .into_iter()
            .find(|p| p.name() == name)
            .map(FieldId::of_channel),
    }
}

/// `text` as one shell word.
fn shell_word(text: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "._/%+=:,@-".contains(c);
    if !text.is_empty() && text.chars().all(plain) {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
}

impl App {
    /// Re-evaluates the channel fuse from the form (the channel surrogate: microseconds
    /// for the cutoff, a few milliseconds for a sizing across the table); the solved
    /// field shows the first (the closest) solution.
    pub(super) fn recompute_channel(&mut self) {
        self.field_errors = Default::default();
        self.channel = self.evaluate_channel();
        if let (Ok(ev), Some(p)) = (&self.channel, self.channel_solve_for)
            && let Some(z) = ev.sizing.as_ref().and_then(|z| z.solutions.first())
        {
            // Eight figures, as the radial cell's solved values.
            let text = units::format_digits(channel_kind(p), z.value, UnitSystem::Engineering, 8);
            self.inputs[FieldId::of_channel(p).index()] = Input::new(&text);
        }
    }

    /// Marks the field an error names and gives its one line.
    fn mark(&mut self, e: DesignError) -> String {
        let name = match &e {
            DesignError::Input { field, .. }
            | DesignError::Missing { field }
            | DesignError::Conflict { field, .. } => Some(*field),
            _ => None,
        };
        let text = e.to_string();
        if let Some(f) = name.and_then(field_named)
            && !self.is_solved(f)
        {
            self.field_errors[f.index()] = Some(text.clone());
        }
        text
    }

    fn evaluate_channel(&mut self) -> Result<ChannelEvaluation, String> {
        let solved = self.channel_solve_for;
        let mut texts: Vec<String> = Vec::with_capacity(INPUTS.len());
        let mut fine = true;
        for p in INPUTS {
            let f = FieldId::of_channel(p);
            let text = if solved == Some(p) {
                // The user's own value orders the solutions; any value does.
                let own = self.typed_text(f);
                if check(p, own).is_ok() {
                    own.to_string()
                } else {
                    p.stand_in().to_string()
                }
            } else {
                let own = self.inputs[f.index()].text.clone();
                if let Err(e) = check(p, &own) {
                    self.mark(e);
                    fine = false;
                }
                own
            };
            texts.push(text);
        }
        let mut flux_of = |this: &mut Self, f: FieldId, name: &'static str, needed: bool| {
            let text = this.inputs[f.index()].text.trim().to_string();
            if text.is_empty() {
                if needed {
                    this.field_errors[f.index()] = Some(format!(
                        "{name}: missing; give the target Q_c to solve for ({})",
                        Kind::Flux.accepted()
                    ));
                    fine = false;
                }
                return None;
            }
            match units::parse(name, Kind::Flux, &text) {
                Ok(v) => Some(v),
                Err(e) => {
                    this.mark(e);
                    fine = false;
                    None
                }
            }
        };
        let target = match solved {
            Some(_) => flux_of(self, FieldId::Target, "target", true),
            None => None,
        };
        let flux = flux_of(self, FieldId::Flux, "flux", false);
        if !fine {
            return Err("fix the fields marked ✗".into());
        }
        let design = ChannelDesign::parse(&ChannelText {
            length: Some(&texts[0]),
            width: Some(&texts[1]),
            depth: Some(&texts[2]),
            gap: Some(&texts[3]),
            modulus: Some(&texts[4]),
            viscosity: Some(&texts[5]),
        })
        .map_err(|e| self.mark(e))?;
        let s = ChannelSurrogate::embedded()
            .as_ref()
            .map_err(|e| format!("the channel surrogate: {e}"))?;
        let (cutoff, sizing) = match (solved, target) {
            (Some(p), Some(t)) => {
                let z = design.size(p, t, s).map_err(|e| self.mark(e))?;
                let first = z
                    .solutions
                    .first()
                    .map(|x| x.cutoff)
                    .ok_or_else(|| format!("{}: no solution", p.name()))?;
                (first, Some(z))
            }
            _ => (design.cutoff(s).map_err(|e| self.mark(e))?, None),
        };
        let operating = flux.map(|q| ChannelOperating {
            flux: q,
            flux_ratio: q / cutoff.cutoff,
            flux_parameter: cutoff.design.flux_parameter(q),
        });
        Ok(ChannelEvaluation {
            warnings: cutoff.warnings(),
            cutoff,
            sizing,
            operating,
        })
    }

    /// The channel's result as JSON: the CLI's `qc --json` and `size --json` fields
    /// (`cutoff`, `sizing`), the form's text, the operating point and the time scale.
    pub fn channel_report_json(&self) -> Result<String, String> {
        let ev = self.channel.as_ref().map_err(Clone::clone)?;
        let form: serde_json::Map<String, serde_json::Value> = FieldId::CHANNEL
            .iter()
            .map(|f| {
                let key = match f.channel_param() {
                    Some(p) => p.name().replace('-', "_"),
                    None if *f == FieldId::Target => "target".into(),
                    None => "flux".into(),
                };
                (key, self.typed_text(*f).into())
            })
            .collect();
        let report = serde_json::json!({
            "geometry": "channel",
            "side_walls": "bonded",
            "form": form,
            "solve_for": self.channel_solve_for.map_or("cutoff", ChannelParam::name),
            "cutoff": ev.cutoff,
            "sizing": ev.sizing,
            "operating_point": ev.operating.map(|o| serde_json::json!({
                "flux": o.flux,
                "flux_ratio": o.flux_ratio,
                "flux_parameter": o.flux_parameter,
            })),
            "time_scale": { "value": ev.cutoff.design.time_scale(), "unit": "s" },
            "warnings": ev.warnings,
            "units": "SI (m, Pa, Pa s, m^3/s)",
        });
        serde_json::to_string_pretty(&report).map_err(|e| e.to_string())
    }

    /// Writes the channel's result to the export path, or beside it under a free
    /// numbered name (never overwriting); a design with no result is not written and
    /// the message says why.
    pub(super) fn export_channel(&mut self) {
        let result = self.channel_report_json().and_then(|text| {
            let path = export::free_path(&self.export_path);
            std::fs::write(&path, text + "\n")
                .map(|()| path.clone())
                .map_err(|e| format!("{}: {e}", path.display()))
        });
        self.notice = Some(match result {
            Ok(path) => {
                self.mark_saved(Geometry::Channel);
                self.last_export = Some(path.clone());
                let full = std::path::absolute(&path).unwrap_or(path);
                Notice::Info(format!("exported the channel fuse to {}", full.display()))
            }
            Err(e) => Notice::Error(format!("export failed: {e}")),
        });
    }

    /// The command line of the channel's full solve with the form's values: `softfuse
    /// verify ...`, or for a time run `softfuse simulate ... --flux Q` (the operating
    /// flux, else 1.2 Q_c).
    pub fn channel_command(&self, time_run: bool) -> String {
        let mut words = vec![
            "softfuse".to_string(),
            if time_run { "simulate" } else { "verify" }.to_string(),
        ];
        for p in INPUTS {
            let text = self.inputs[FieldId::of_channel(p).index()].text.trim();
            words.push(format!("--{}", p.name()));
            words.push(shell_word(text));
        }
        if time_run {
            let flux = self.inputs[FieldId::Flux.index()].text.trim();
            if flux.is_empty() {
                words.extend(["--flux-ratio".to_string(), "1.2".to_string()]);
            } else {
                words.extend(["--flux".to_string(), shell_word(flux)]);
            }
        }
        words.join(" ")
    }

    /// F5 and F6 on the channel: the TUI runs no channel solve; the message line says
    /// which command does (the panel below shows it whole).
    pub(super) fn refuse_channel_solve(&mut self, time_run: bool) {
        self.notice = Some(Notice::Info(format!(
            "the channel's full {} is `softfuse {} --channel-length ...` (the whole command is below; the TUI does not run it)",
            if time_run { "time run" } else { "solve" },
            if time_run { "simulate" } else { "verify" },
        )));
    }

    /// F7 and F9 on the channel: the TUI draws no channel chart.
    pub(super) fn refuse_channel_charts(&mut self, export: bool) {
        self.notice = Some(Notice::Error(if export {
            "no chart to export: the TUI draws no chart of the channel fuse (`softfuse fold --channel-length L/d --channel-width W/d --plot FILE` draws its fold)".into()
        } else {
            "the TUI draws no chart of the channel fuse: its full solves are the commands below"
                .into()
        }));
    }
}
