//! The channel fuse's solver (its operator's manufactured solution is in
//! `channel_compressible.rs`): the slab's compliance (reciprocity, the trailing-block
//! route against one solve per node), the Reynolds solve's rigid-gap limit, the confined slab's volume, frictionless side walls
//! against the plane-strain channel at every width, and the bonded walls' branch.

use softfuse_solver::Slab;
use softfuse_solver::channel::elastic::ChannelSlab;
use softfuse_solver::channel::{
    ChannelGeometry, ChannelMesh, ChannelMeshSpec, ChannelOutcome, ChannelProblem, SideWalls,
};
use softfuse_solver::observe::unobserved;

#[test]
fn the_compliance_is_reciprocal_and_its_trailing_block_is_one_solve_per_node() {
    for walls in [SideWalls::Bonded, SideWalls::Frictionless] {
        let g = ChannelGeometry::new(4.0, 2.0, walls).expect("valid");
        let mesh = ChannelMesh::new(g, ChannelMeshSpec::coarse()).expect("mesh");
        let op = ChannelSlab::new(mesh, Slab::INCOMPRESSIBLE).expect("factorises");
        let (k, by_solves) = (op.surface_compliance(), op.surface_compliance_by_solves());
        let n = k.nrows();
        let scale = (0..n).map(|i| k[(i, i)].abs()).fold(0.0, f64::max);
        let (mut asym, mut diff) = (0.0f64, 0.0f64);
        for i in 0..n {
            for j in 0..n {
                assert!(k[(i, j)].is_finite());
                asym = asym.max((k[(i, j)] - k[(j, i)]).abs());
                diff = diff.max((k[(i, j)] - by_solves[(i, j)]).abs());
            }
            // A load pushes its own node into the slab.
            assert!(k[(i, i)] > 0.0);
        }
        eprintln!(
            "{walls:?}: asymmetry {:.2e}, trailing block against solves {:.2e}",
            asym / scale,
            diff / scale
        );
        assert!(asym < 1e-10 * scale);
        assert!(diff < 1e-10 * scale);
    }
}

#[test]
fn the_rigid_gap_gives_the_slit_law() {
    // Q = W b^3 dp/(12 mu L): in the scaling, P(x, y) = Lambda (L - x) exactly.
    for walls in [SideWalls::Bonded, SideWalls::Frictionless] {
        let g = ChannelGeometry::new(8.0, 2.0, walls).expect("valid");
        let problem = ChannelProblem::new(g, ChannelMeshSpec::coarse(), Slab::INCOMPRESSIBLE)
            .expect("set up");
        let p = problem.rigid_pressure().expect("solves");
        let (xs, ys) = problem.surface_nodes();
        let mut err = 0.0f64;
        for j in 0..ys.len() {
            for (i, x) in xs.iter().enumerate() {
                err = err.max((p[j * xs.len() + i] - (8.0 - x)).abs());
            }
        }
        assert!(err < 1e-11, "{walls:?}: {err:.2e}");
    }
}

fn fold_of(
    length: f64,
    width: f64,
    walls: SideWalls,
    level: u32,
    slab: Slab,
) -> (ChannelOutcome, f64, [usize; 2]) {
    let g = ChannelGeometry::new(length, width, walls).expect("valid");
    let spec = ChannelMeshSpec {
        level,
        ..ChannelMeshSpec::coarse()
    };
    let problem = ChannelProblem::new(g, spec, slab).expect("set up");
    let out = problem.fold(&mut unobserved).expect("the branch is traced");
    let volume = match &out {
        ChannelOutcome::Fold(f) => problem.deflection_volume(&f.state.deflection),
        ChannelOutcome::NoFold { last, .. } => problem.deflection_volume(&last.deflection),
    };
    (out, volume, problem.surface_shape())
}

#[test]
fn frictionless_side_walls_give_the_plane_strain_channel_at_every_width() {
    let soft = Slab::compressible(2e-4).expect("kappa");
    let mut folds = Vec::new();
    for slab in [Slab::INCOMPRESSIBLE, soft] {
        let mut values = Vec::new();
        for width in [0.5, 2.0, 8.0, 50.0] {
            let (out, volume, [nqx, nqy]) = fold_of(8.0, width, SideWalls::Frictionless, 1, slab);
            let fold = out.fold().expect("the plane-strain channel folds");
            eprintln!(
                "kappa = {:e}, W/d = {width}: Lambda_c = {:.10}, beta = {:.6}, volume {volume:.3e}",
                slab.compressibility, fold.point.flux, fold.point.bulge_height
            );
            if slab.is_incompressible() {
                // The slab is confined: the surface deflection has no net volume.
                assert!(volume.abs() < 1e-10, "volume {volume}");
            } else {
                // The compressed slab loses volume: its surface sinks on the whole,
                // opening the gap (`h = 1 + w`), by more than the linear profile's layer
                // law `int P/(lambda + 2G) dA` with `P = Lambda_c (L - x)`, since the
                // bulge at the outlet raises the pressure upstream of it.
                let layer = fold.point.flux * 32.0 * (width / 2.0) / (slab.lame_ratio() + 2.0);
                assert!(
                    volume > layer && volume < 4.0 * layer,
                    "volume {volume}, layer law {layer}"
                );
            }
            // The deflection is the same at every y.
            let w = &fold.state.deflection;
            for j in 1..nqy {
                for i in 0..nqx {
                    assert!(
                        (w[j * nqx + i] - w[i]).abs() < 1e-9,
                        "row {j} differs at {i}"
                    );
                }
            }
            values.push(fold.point.flux);
        }
        for v in &values {
            assert!((v - values[0]).abs() < 1e-6 * values[0], "{values:?}");
        }
        folds.push(values[0]);
    }
    // Compressibility raises the cutoff (the slab yields under the mean pressure too).
    assert!(folds[1] > folds[0], "{folds:?}");
}

#[test]
fn bonded_side_walls_stiffen_the_channel_and_a_narrow_one_throttles_without_a_fold() {
    let (plane, _, _) = fold_of(8.0, 2.0, SideWalls::Frictionless, 0, Slab::INCOMPRESSIBLE);
    let plane = plane.fold().expect("plane strain folds").point.flux;
    // A narrow bonded channel: the flux rises all the way to near contact.
    let (narrow, volume, _) = fold_of(8.0, 2.0, SideWalls::Bonded, 0, Slab::INCOMPRESSIBLE);
    assert!(volume.abs() < 1e-10, "volume {volume}");
    let ChannelOutcome::NoFold {
        branch, max_bulge, ..
    } = &narrow
    else {
        panic!("W/d = 2 folded: {:?}", narrow.fold().map(|f| f.point));
    };
    assert!(*max_bulge > 0.95);
    assert!(branch.windows(2).all(|w| w[1].flux > w[0].flux));
    assert!(branch.last().expect("points").flux > 1.5 * plane);
    // The gap at the side wall stays open (the wall pins the surface).
    assert!(branch.iter().all(|p| (p.wall_gap - 1.0).abs() < 1e-12));
}

fn plane_strain_fold(length: f64, mesh: &str) -> f64 {
    let g = ChannelGeometry::new(length, 1.0, SideWalls::Frictionless).expect("valid");
    let spec = ChannelMeshSpec::parse(mesh).expect("mesh name");
    let problem = ChannelProblem::new(g, spec, Slab::INCOMPRESSIBLE).expect("set up");
    let out = problem.fold(&mut unobserved).expect("traced");
    out.fold().expect("plane strain folds").point.flux
}

#[test]
fn the_long_plane_strain_channel_tends_to_the_2d_boundary_layer() {
    // The radial solver's 2D layer (A = inf row of data/critical_constant.csv).
    let layer = 1.4034193181;
    let (c8, c32) = (
        plane_strain_fold(8.0, "default"),
        plane_strain_fold(32.0, "default"),
    );
    eprintln!("L/d = 8: {c8:.7}, L/d = 32: {c32:.7}, 2D layer {layer}");
    assert!((c32 - layer).abs() < 5e-4, "{c32}");
    assert!((c8 - layer).abs() > 10.0 * (c32 - layer).abs());
}

#[test]
fn the_plane_strain_fold_converges_in_the_spacing_and_in_the_corner_grading() {
    let v: Vec<(&str, f64)> = [
        "default",
        "default-corners1",
        "default-corners2",
        "fine",
        "fine-corners1",
    ]
    .into_iter()
    .map(|m| (m, plane_strain_fold(8.0, m)))
    .collect();
    eprintln!("{v:?}");
    let c = |name: &str| v.iter().find(|(m, _)| *m == name).expect("solved").1;
    // Refining the corner converges: the second refinement changes less than the first.
    let (d1, d2) = (
        (c("default-corners1") - c("default")).abs(),
        (c("default-corners2") - c("default-corners1")).abs(),
    );
    assert!(d2 < 0.5 * d1, "{d1:.2e} then {d2:.2e}");
    // Both refinements reach the same value: the corner-refined default mesh and the fine
    // meshes agree to 1e-4, and the default mesh's bar (against the fine mesh) bounds its
    // distance to the best value.
    for name in ["fine", "fine-corners1"] {
        assert!((c(name) - c("default-corners2")).abs() < 1e-4, "{name}");
    }
    let bar = (c("default") - c("fine")).abs();
    assert!(
        (c("default") - c("fine-corners1")).abs() <= bar,
        "bar {bar:.2e}"
    );
}
