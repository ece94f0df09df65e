//! What the TUI writes out: the report as the CLI's JSON (F4), every chart's data as CSV
//! beside it, and the charts as SVG figures through softfuse-plot (F9); never over an
//! existing file.

use super::*;

impl App {
    /// The report as the CLI's `--json` prints it, with the verification if it belongs
    /// to the current design.
    pub fn report_json(&self) -> Result<String, String> {
        let ev = self.evaluation.as_ref().map_err(Clone::clone)?;
        let mut report = ev.report.clone();
        if let VerifyState::Done(v) = &self.verify
            && self.verification_is_current()
        {
            report.verification = Some((**v).clone());
        }
        if let TripState::Done(t) = &self.trip
            && self.trip_is_current()
        {
            report.trip_check = Some((**t).clone());
        }
        if let TransientState::Done(t) = &self.transient
            && self.transient_is_current()
        {
            report.time_flux_curve = Some((**t).clone());
        }
        serde_json::to_string_pretty(&report).map_err(|e| e.to_string())
    }

    /// Every chart's data as CSV (`chart,x,y,x_unit,y_unit`, SI): the deflection profile
    /// or, for an off-centre inlet, the rim bulge and flux by angle (when solved), the bulge branch, the Q_c sweep of each parameter and the time-flux
    /// curve (when run for this design).
    pub fn charts_csv(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::from("chart,x,y,x_unit,y_unit\n");
        if let ProfileState::Ready(p) = &self.profile {
            for (r, w) in p.radius.iter().zip(&p.deflection) {
                let _ = writeln!(s, "profile,{r},{w},r/R_o,w/b");
            }
        }
        if let ProfileState::RimReady(r) = &self.profile {
            for (t, b) in r.bulge_by_angle() {
                let _ = writeln!(s, "rim_bulge,{t},{b},deg,beta/b");
            }
            for (t, q) in r.flux_by_angle() {
                let _ = writeln!(s, "rim_flux,{t},{q},deg,q/mean");
            }
        }
        if let Some(series) = &self.series {
            for (x, y) in &series.bulge_branch {
                let _ = writeln!(s, "bulge_branch,{x},{y},Q/Q_c*,beta/b");
            }
            for (p, sweep) in Param::ALL.iter().zip(&series.sweeps) {
                for (x, y) in sweep {
                    let _ = writeln!(s, "qc_vs_{},{x},{y},{},m^3/s", p.name(), p.kind().si_unit());
                }
            }
        }
        if let TransientState::Done(c) = &self.transient
            && self.transient_is_current()
        {
            for p in &c.points {
                let _ = writeln!(s, "time_to_choke,{},{},Q/Q_c,s", p.flux_ratio, p.choke_time);
            }
        }
        if let Ok(law) = &self.law {
            for p in &law.points {
                let _ = writeln!(s, "law_{:?},{},{},m^3/s,Pa", p.part, p.flux, p.pressure);
            }
        }
        s
    }

    /// Writes the report to `export_path`, or when that file exists to the first free
    /// `name-2.json`, `name-3.json`, ... (never overwriting), and says where in full.
    pub(super) fn export(&mut self) {
        let result = self.report_json().and_then(|text| {
            let path = free_path(&self.export_path);
            let charts = charts_path(&path);
            std::fs::write(&path, text + "\n")
                .and_then(|()| std::fs::write(&charts, self.charts_csv()))
                .map(|()| path.clone())
                .map_err(|e| format!("{}: {e}", path.display()))
        });
        self.notice = Some(match result {
            Ok(path) => {
                self.mark_saved(Geometry::Radial);
                self.last_export = Some(path.clone());
                let full = std::path::absolute(&path).unwrap_or(path);
                Notice::Info(format!(
                    "exported the design to {} (chart data: {})",
                    full.display(),
                    charts_path(&full).display()
                ))
            }
            Err(e) => Notice::Error(format!("export failed: {e}")),
        });
    }

    /// The charts the design has data for, as figures named by chart: the profile or the
    /// off-centre rim bulge (when solved), the branch, the Q_c sweep of the focused (or solved) parameter and the
    /// time-current curve with the F6 runs.
    pub fn chart_figures(&self) -> Vec<(&'static str, softfuse_plot::Figure)> {
        use softfuse_plot::figures;
        let sys = softfuse_design::units::UnitSystem::Engineering;
        let Ok(ev) = &self.evaluation else {
            return Vec::new();
        };
        let mut out = Vec::new();
        if let (ProfileState::Ready(p), Some(o)) = (&self.profile, &ev.operating) {
            out.push((
                "profile",
                figures::profile(p, &ev.design, o.flux_ratio, sys),
            ));
        }
        if let (ProfileState::RimReady(r), Some(o)) = (&self.profile, &ev.operating) {
            out.push((
                "profile",
                figures::rim_bulge(r, &ev.design, o.flux_ratio, sys),
            ));
        }
        if let Some(series) = &self.series {
            if let Some(&fold) = series.bulge_branch.last() {
                let branch = figures::Branch {
                    aspect_ratio: ev.cutoff.aspect_ratio,
                    points: series.bulge_branch.clone(),
                    fold,
                };
                out.push(("branch", figures::branch(&[branch], series.operating_bulge)));
            }
            let p = self
                .focused_field()
                .and_then(FieldId::param)
                .or(self.solve_for)
                .unwrap_or(Param::Gap);
            let k = Param::ALL.iter().position(|q| *q == p).unwrap_or(0);
            if series.sweeps[k].len() >= 2 {
                out.push((
                    "sweep",
                    figures::cutoff_sweep(
                        &series.sweeps[k],
                        p,
                        ev.design.get(p),
                        ev.cutoff.critical_flux,
                        sys,
                    ),
                ));
            }
        }
        // The F6 runs of this design, the finished ones of a run in progress too.
        let runs: Vec<(f64, f64)> = match &self.transient {
            TransientState::Done(c) if self.transient_is_current() => c
                .points
                .iter()
                .map(|p| (p.flux_ratio, p.choke_time))
                .collect(),
            TransientState::Running { points, .. } => points
                .iter()
                .map(|p| (p.flux_ratio, p.choke_time))
                .collect(),
            _ => Vec::new(),
        };
        match softfuse_design::calc::time_current_curve(
            &ev.design,
            &ev.cutoff,
            80,
            softfuse_design::surrogate::Surrogates::embedded(),
        ) {
            Ok(curve) => {
                let operating = ev.operating.as_ref().and_then(|o| o.choke_point());
                out.push((
                    "time-current",
                    figures::time_current(&curve, &runs, &ev.cutoff, operating, sys),
                ));
            }
            // A compressible slab has no surrogate curve: its F6 runs alone.
            Err(_) if !runs.is_empty() => out.push((
                "time-current",
                softfuse_plot::trip::trip_times(&runs, ev.cutoff.critical_flux, sys),
            )),
            Err(_) => {}
        }
        if let Ok(law) = &self.law {
            out.push(("law", softfuse_plot::trip::law(law, sys)));
        }
        match &self.simulation {
            SimulationState::Done(run) if self.simulation_is_current() => {
                out.push(("pressure", softfuse_plot::trip::time_run(run, sys)));
            }
            SimulationState::Running { samples, .. } if samples.len() >= 2 => {
                out.push((
                    "pressure",
                    softfuse_plot::trip::time_series(samples, None, None, sys),
                ));
            }
            _ => {}
        }
        out
    }

    /// Writes every chart with data as SVG beside the export path
    /// (`softfuse-design-profile.svg`, ...; never overwriting) and says where.
    pub(super) fn export_charts(&mut self) {
        let figures = self.chart_figures();
        if figures.is_empty() {
            self.notice = Some(Notice::Error(
                "no chart to export: the design is not valid".into(),
            ));
            return;
        }
        let stem = self.export_path.file_stem().map_or_else(
            || "softfuse-design".into(),
            |s| s.to_string_lossy().into_owned(),
        );
        let mut written = Vec::new();
        for (name, figure) in figures {
            let path = free_path(
                &self
                    .export_path
                    .with_file_name(format!("{stem}-{name}.svg")),
            );
            let result = softfuse_plot::render(&figure, softfuse_plot::Format::Svg)
                .map_err(|e| e.to_string())
                .and_then(|bytes| std::fs::write(&path, bytes).map_err(|e| e.to_string()));
            if let Err(e) = result {
                self.notice = Some(Notice::Error(format!(
                    "chart export failed: {}: {e}",
                    path.display()
                )));
                return;
            }
            written.push(std::path::absolute(&path).unwrap_or(path));
        }
        let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        self.notice = Some(Notice::Info(format!(
            "exported {} charts as SVG: {}",
            names.len(),
            names.join(", ")
        )));
    }
}

/// `path` if nothing is there yet, otherwise the first free `stem-N.ext` beside it.
pub(super) fn free_path(path: &std::path::Path) -> PathBuf {
    if !path.exists() {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = path.extension().map(|e| e.to_string_lossy().into_owned());
    (2..)
        .map(|n| {
            let name = match &ext {
                Some(e) => format!("{stem}-{n}.{e}"),
                None => format!("{stem}-{n}"),
            };
            path.with_file_name(name)
        })
        .find(|p| !p.exists())
        .unwrap_or_else(|| path.to_path_buf())
}

/// The chart data beside an export: `name.json` -> `name-charts.csv`.
fn charts_path(path: &std::path::Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}-charts.csv"))
}
