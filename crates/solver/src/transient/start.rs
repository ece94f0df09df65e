//! A run that starts from a steady state instead of the undeformed cell: an overload, or a
//! drop, on a working device.

use super::*;

impl Transient<'_> {
    /// Starts from the steady state `deflection` at flux `from_flux` instead of the
    /// undeformed cell: an overload (or a drop) on a working device, the supply switched
    /// at `t = 0` from `from_flux` to the run's. The samples' volumes count from that
    /// state; the fluid fills the cell (no front).
    pub fn starting_from(
        mut self,
        deflection: &[f64],
        from_flux: f64,
    ) -> Result<Self, SolverError> {
        if !self.problem.geometry().is_axisymmetric() {
            return Err(SolverError::InvalidParameter {
                name: "from-flux",
                value: from_flux,
                accepted: "a start from a steady state for the axisymmetric cell only".into(),
            });
        }
        if deflection.len() != self.w.len() || deflection.iter().any(|w| !w.is_finite()) {
            return Err(SolverError::InvalidParameter {
                name: "start",
                value: deflection.len() as f64,
                accepted: format!("a finite deflection at the {} surface nodes", self.w.len()),
            });
        }
        if !(from_flux.is_finite() && from_flux >= 0.0) {
            return Err(SolverError::InvalidParameter {
                name: "from-flux",
                value: from_flux,
                accepted: "a flux F >= 0".into(),
            });
        }
        let nodes = self.problem.nodes();
        let g = self.problem.geometry();
        let mid = self.mid_index;
        let (w_min, s_min) = deflection_minimum(nodes, deflection);
        if 1.0 + w_min <= 0.0 {
            return Err(SolverError::GapClosed {
                context: "in the state a run was to start from".into(),
                min_gap: 1.0 + w_min,
            });
        }
        self.w = deflection.to_vec();
        self.volume_origin = (
            deflection_volume(&g, nodes, deflection),
            deflection_volume(&g, &nodes[..=mid], &deflection[..=mid]),
        );
        self.started_full = true;
        self.flux = match self.supply {
            Supply::Flux(f) => f,
            _ => from_flux,
        };
        self.last_inner_flux = from_flux;
        let rate = vec![0.0; self.w.len()];
        if self.supply.pressure_driven() {
            let np = self.quad.position.len();
            let (mut c, mut dc, mut q) = (vec![0.0; np], vec![0.0; np], vec![0.0; np]);
            self.point_values(deflection, &rate, from_flux, &mut c, &mut dc, &mut q)
                .map_err(|context| SolverError::GapClosed {
                    context,
                    min_gap: 1.0 + w_min,
                })?;
            self.pressure = c.iter().zip(&q).map(|(c, q)| c * q).sum();
        }
        self.last = Sample {
            flux_in: from_flux,
            outflux: from_flux,
            central_deflection: g.is_axisymmetric().then(|| deflection[0]),
            min_gap: 1.0 + w_min.min(0.0),
            min_gap_distance_from_rim: g.length() - s_min,
            front: None,
            inlet_pressure: self.inlet_pressure(deflection, &rate, from_flux),
            ..self.last
        };
        Ok(self)
    }
}
