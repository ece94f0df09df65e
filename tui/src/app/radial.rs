//! The radial cell as the app sees it: the form parsed into a query (as the CLI does,
//! each bad field marked), its evaluation by softfuse-design, the solved value shown in
//! its field, and the profile worker asked for the new deflection profile.

use super::*;

/// How far above the cutoff the law's chart follows the throttled branch (`softfuse
/// law`'s default).
const LAW_MAX_RATIO: f64 = 3.0;

impl App {
    /// Parses the form into a query (`query::parse_inputs`, as the CLI does), recording
    /// each field's error. A bad tolerance marks its field only: the design is evaluated
    /// without the tolerances meanwhile, so one typo does not blank the screen.
    fn query(&mut self) -> Option<Query> {
        self.field_errors = Default::default();
        let text = |f: FieldId| Some(self.inputs[f.index()].text.as_str());
        let input = query::InputText {
            fields: Param::ALL.map(|p| {
                let f = FieldId::of(p);
                (!self.is_solved(f)).then(|| self.inputs[f.index()].text.as_str())
            }),
            preset: None,
            solve_for: self.solve_for,
            target: text(FieldId::Target),
            flux: text(FieldId::Flux),
            tolerances: vec![self.inputs[FieldId::Tolerances.index()].text.as_str()],
            slab: text(FieldId::Bulk),
            bulk_modulus: None,
            poisson: None,
            inlet_radius: None,
            inlet_offset: text(FieldId::InletOffset),
            density: None,
        };
        let (mut q, errors) = query::parse_inputs(&input);
        let mut ok = true;
        for (which, e) in errors {
            let f = match which {
                query::Input::Field(p) => FieldId::of(p),
                query::Input::Target => FieldId::Target,
                query::Input::Flux => FieldId::Flux,
                query::Input::Slab => FieldId::Bulk,
                query::Input::InletOffset => FieldId::InletOffset,
                query::Input::Tolerances => {
                    q.tolerances.clear();
                    q.slab_tolerance = None;
                    q.offset_tolerance = None;
                    FieldId::Tolerances
                }
                // The form has no preset, inlet or density field.
                query::Input::Preset | query::Input::InletRadius | query::Input::Density => {
                    continue;
                }
            };
            ok &= f == FieldId::Tolerances;
            self.field_errors[f.index()].get_or_insert(e.to_string());
        }
        ok.then_some(q)
    }

    /// Re-evaluates the radial cell (microseconds: the surrogate) and asks the profile
    /// worker for its deflection profile.
    pub(super) fn recompute_radial(&mut self) {
        let Some(q) = self.query() else {
            self.evaluation = Err("fix the fields marked ✗".into());
            self.profile_generation += 1;
            self.profile = ProfileState::None;
            self.series = None;
            return;
        };
        let s = softfuse_design::surrogate::Surrogates::embedded();
        self.evaluation = softfuse_design::evaluate(&q, s).map_err(|e| e.to_string());
        if let Err(e) = &self.evaluation
            && (!q.tolerances.is_empty() || q.slab_tolerance.is_some())
        {
            // If the design stands without its tolerances, they are what failed: mark
            // their field and show the design.
            let mut plain = q.clone();
            plain.tolerances.clear();
            plain.slab_tolerance = None;
            if let Ok(ev) = softfuse_design::evaluate(&plain, s) {
                self.field_errors[FieldId::Tolerances.index()] = Some(e.clone());
                self.evaluation = Ok(ev);
            }
        }
        self.series = self
            .evaluation
            .as_ref()
            .ok()
            .map(|ev| softfuse_design::series::design_series(ev, s));
        // The supply field is checked as it is typed (it is used by Ctrl-O's run only).
        if let Some(Err(e)) = self.supply() {
            self.field_errors[FieldId::Supply.index()] = Some(e);
        }
        self.law = match &self.evaluation {
            Ok(ev) if ev.design.inlet_offset > 0.0 => Err(
                "the fuse's law is the centred cell's (an off-centre inlet has none here)".into(),
            ),
            Ok(ev) => softfuse_design::law::law_from_surrogate(
                &ev.design,
                s,
                ev.operating
                    .as_ref()
                    .map_or(query::DEFAULT_INLET_RADIUS, |o| o.inlet_radius),
                LAW_MAX_RATIO,
            )
            .map_err(|e| e.to_string()),
            Err(e) => Err(e.clone()),
        };
        match &self.evaluation {
            Ok(ev) => {
                if let (Some(z), Some(p)) = (&ev.sizing, self.solve_for) {
                    // Eight figures: the value stays an exact-enough input when the
                    // user switches to solving for something else.
                    let text = units::format_digits(p.kind(), z.value, UnitSystem::Engineering, 8);
                    self.inputs[FieldId::of(p).index()] = Input::new(&text);
                }
                let too_long = too_long_for_the_ui(ev.cutoff.aspect_ratio);
                // A new generation for every design: a profile still being solved for an
                // earlier one is dropped when it arrives, whether or not this design asks
                // for one.
                self.profile_generation += 1;
                match &ev.operating {
                    _ if too_long.is_some() => {
                        self.profile = ProfileState::Unavailable(too_long.unwrap_or_default());
                    }
                    Some(op) if !op.chokes => match ev.design.slab.to_solver(ev.design.modulus) {
                        Ok(slab) => {
                            self.profile = ProfileState::Computing;
                            self.profile_worker.request(ProfileRequest {
                                generation: self.profile_generation,
                                aspect: ev.cutoff.aspect_ratio,
                                slab,
                                rim_flux: op.rim_flux,
                                inlet_offset: ev.design.offset_ratio(),
                            });
                        }
                        Err(e) => self.profile = ProfileState::Unavailable(e.to_string()),
                    },
                    Some(op) if op.throttles => {
                        self.profile = ProfileState::Unavailable(
                            "the operating flux is above Q_c: no open steady state; the cell trips to a throttled one (results: TRIPS; F5 solves it)".into(),
                        )
                    }
                    Some(_) => {
                        self.profile = ProfileState::Unavailable(
                            "the operating flux is above Q_c: no steady state (chokes)".into(),
                        )
                    }
                    None => self.profile = ProfileState::None,
                }
            }
            Err(_) => {
                self.profile_generation += 1;
                self.profile = ProfileState::None;
            }
        }
    }
}
