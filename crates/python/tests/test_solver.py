"""The solver from Python equals `softfuse fold/branch/profile/simulate/characteristic --json`,
and its series are numpy arrays."""

import numpy as np
import pytest

import softfuse
from conftest import assert_same, cli


@pytest.mark.parametrize(
    "aspect,kwargs,argv",
    [
        (8.57, dict(), []),
        (8.57, dict(mesh="coarse", error=False), ["--mesh", "coarse", "--no-error"]),
        ("inf", dict(mesh="coarse"), ["--mesh", "coarse"]),
        (4.0, dict(poisson=0.4999, error=False), ["--poisson", "0.4999", "--no-error"]),
        (
            15.0,
            dict(mesh="coarse", compressibility=1e-4, error=False),
            ["--mesh", "coarse", "--compressibility", "0.0001", "--no-error"],
        ),
    ],
)
def test_fold_equals_the_cli(aspect, kwargs, argv):
    r = softfuse.fold(aspect, **kwargs)
    a = aspect if isinstance(aspect, str) else repr(float(aspect))
    assert_same(r.to_dict(), cli("fold", "--aspect", a, *argv))
    assert r.c_crit > 1.0
    if kwargs.get("error", True):
        assert r.c_err > 0


def test_fold_with_timing_reports_the_phases():
    r = softfuse.fold(8.57, mesh="coarse", error=False, timing=True)
    assert r.timing.factorisation_s >= 0 and r.timing.continuation_s > 0


def test_branch_equals_the_cli_and_its_points_are_arrays():
    r = softfuse.branch(8.57, mesh="coarse", max_bulge=0.7)
    assert_same(r.to_dict(), cli("branch", "--aspect", "8.57", "--mesh", "coarse",
                                 "--max-bulge", "0.7"))
    pts = r.points
    assert isinstance(pts, softfuse.Table) and len(pts) > 5
    assert isinstance(pts.beta, np.ndarray) and pts.beta.dtype == np.float64
    # The branch rises in the bulge height, and its fold is the largest F traced.
    assert np.all(np.diff(pts.beta) > 0)
    assert r.fold.f_crit >= pts.F.max() * (1 - 1e-9)
    assert pts[0].beta == pts.beta[0]


def test_profile_equals_the_cli():
    r = softfuse.profile(preset="pnas-small", flux="20mL/min", mesh="coarse")
    assert_same(r.to_dict(), cli("profile", "--preset", "pnas-small", "--flux", "20mL/min",
                                 "--mesh", "coarse"))


def test_profile_with_an_inlet_offset_is_the_rim_bulge():
    r = softfuse.profile(preset="pnas-small", flux="20mL/min", inlet_offset=3e-3, mesh="coarse")
    assert isinstance(r, softfuse.RimBulge)
    assert_same(r.to_dict(), cli("profile", "--preset", "pnas-small", "--flux", "20mL/min",
                                 "--inlet-offset", "3mm", "--mesh", "coarse"))
    b = r.rim_bulge
    assert b.inlet_offset == 0.1 and len(b.angle_deg) == b.rays == 17
    # The inlet's side bulges most; the minimum gap is one less the largest bulge.
    assert b.bulge_angle_deg == 0.0 and b.bulge[0] > b.bulge[-1]
    assert abs(b.min_gap - (1.0 - b.bulge_height)) < 1e-15


def test_simulate_in_design_units_equals_the_cli():
    r = softfuse.simulate(preset="pnas-small", flux_ratio=2.0, mesh="coarse")
    assert_same(r.to_dict(), cli("simulate", "--preset", "pnas-small", "--flux-ratio", "2.0",
                                 "--mesh", "coarse"))
    s = r.run.samples
    assert isinstance(s.time, np.ndarray) and len(s) > 10
    assert r.run.outcome.kind == "choked"
    # The series is the run's: time increases, the injected volume is Q t.
    assert np.all(np.diff(s.time) > 0)
    assert np.allclose(s.injected, r.run.flux * s.time, rtol=1e-9, atol=0.0)


def test_simulate_scaled_and_with_a_pressure_drop_equal_the_cli():
    r = softfuse.simulate(aspect=8.57, fsi_parameter=5.0, scaled_end_time=0.01, mesh="coarse")
    assert_same(r.to_dict(), cli("simulate", "--aspect", "8.57", "--fsi-parameter", "5.0",
                                 "--scaled-end-time", "0.01", "--mesh", "coarse"))
    r = softfuse.simulate(preset="pnas-small", pressure_drop="500Pa", end_time=0.5,
                          mesh="coarse")
    assert_same(r.to_dict(), cli("simulate", "--preset", "pnas-small", "--pressure-drop",
                                 "500Pa", "--end-time", "0.5s", "--mesh", "coarse"))


def test_characteristic_equals_the_cli():
    r = softfuse.characteristic(preset="pnas-small", ratios=[1.5, 3.0], flux="60mL/min",
                                mesh="coarse")
    assert_same(r.to_dict(), cli("characteristic", "--preset", "pnas-small", "--ratios",
                                 "1.5,3.0", "--flux", "60mL/min", "--mesh", "coarse"))
    p = r.curve.points
    assert len(p) == 3 and np.all(np.isfinite(p.choke_time))
    # Higher overloads choke sooner.
    order = np.argsort(p.flux_ratio)
    assert np.all(np.diff(p.choke_time[order]) < 0)


def test_channel_fold_equals_the_cli():
    r = softfuse.channel_fold(8.0, 2.0, side_walls="frictionless", mesh="coarse")
    assert_same(
        r.to_dict(),
        cli(
            "fold", "--channel-length", "8.0", "--channel-width", "2.0",
            "--side-walls", "frictionless", "--mesh", "coarse",
        ),
    )
    assert r.folds and r.c_crit > 1.4 and r.c_err > 0
    narrow = softfuse.channel_fold(8.0, 2.0, mesh="coarse", error=False)
    assert not narrow.folds and narrow.c_crit is None
    soft = softfuse.channel_fold(
        8.0, 2.0, side_walls="frictionless", compressibility=2e-4, mesh="coarse", error=False
    )
    assert soft.compressibility == 2e-4 and soft.c_crit > r.meshes[0].c_crit


def test_channel_simulate_and_size_equal_the_cli():
    r = softfuse.channel_simulate(8.0, 2.0, mesh="coarse", fsi_parameter=2.5)
    assert_same(
        r.to_dict(),
        cli(
            "simulate", "--channel-length", "8.0", "--channel-width", "2.0",
            "--mesh", "coarse", "--fsi-parameter", "2.5",
        ),
    )
    assert r.verdict.verdict == "settles" and 0 < r.verdict.min_gap < 1
    kw = dict(channel_length="16mm", channel_width="64mm", depth="2mm", modulus="880Pa",
              viscosity="water")
    s = softfuse.channel_size("gap", "2mL/min", **kw)
    gap = s.sizing.solutions[0].value
    q = softfuse.channel_cutoff(gap=f"{gap}m", **kw)
    assert abs(q.cutoff.cutoff / (2e-6 / 60) - 1) < 1e-9
    narrow = softfuse.channel_fold(8.0, 2.0, mesh="coarse", error=False, limiting_flux=True)
    b = narrow.meshes[0].choke_bracket
    assert not narrow.folds and b.settles < narrow.limiting_flux < b.chokes


def test_channel_cutoff_equals_the_cli_and_refuses_a_throttling_channel():
    kw = dict(depth="2mm", gap="60um", modulus="880Pa", viscosity="water")
    r = softfuse.channel_cutoff(channel_length="16mm", channel_width="64mm", **kw)
    assert_same(
        r.to_dict(),
        cli(
            "qc", "--channel-length", "16mm", "--channel-width", "64mm", "--depth", "2mm",
            "--gap", "60um", "--modulus", "880Pa", "--viscosity", "water",
        ),
    )
    assert r.cutoff.cutoff > 0 and r.cutoff.cutoff_error > 0
    t = softfuse.channel_cutoff(
        channel_length="16mm", channel_width="64mm", tol=["gap=2um", "modulus=10%"],
        samples=1000, **kw,
    )
    assert_same(
        t.to_dict(),
        cli(
            "qc", "--channel-length", "16mm", "--channel-width", "64mm", "--depth", "2mm",
            "--gap", "60um", "--modulus", "880Pa", "--viscosity", "water",
            "--tol", "gap=2um", "--tol", "modulus=10%", "--samples", "1000",
        ),
    )
    assert t.tolerance.cutoff_min.cutoff < r.cutoff.cutoff < t.tolerance.cutoff_max.cutoff
    assert t.sampled.outside_band == 0
    with pytest.raises(softfuse.InputError, match="has no steady fold"):
        softfuse.channel_cutoff(channel_length="16mm", channel_width="4mm", **kw)


def test_a_compressible_slab_above_its_cutoff_trips_the_same_in_every_call():
    # A real silicone (G/K = 2e-4) at 1.25 Q_c: qc says it trips, characteristic gives the
    # throttled state and the time to trip, simulate settles in the same state.
    design = dict(preset="pnas-small", gap="95um", viscosity="glycerol:85%@22C",
                  poisson="0.4999", flux="0.3mL/min")
    q = softfuse.qc(**design)
    assert q.operating_point.throttles is True and q.operating_point.chokes is True
    curve = softfuse.characteristic(ratios=[1.5], **design)
    point = [p for p in curve.curve.points if p.operating][0]
    assert point.throttled.min_gap > 0 and point.choke_time < point.throttled.settle_time
    run = softfuse.simulate(**design)
    assert run.run.outcome.kind == "steady"
    s = run.run.samples
    assert abs(s.min_gap[-1] / point.throttled.min_gap - 1) < 1e-6
    assert abs(s.inlet_pressure[-1] / point.throttled.inlet_pressure - 1) < 1e-6
    # The pressure series starts at zero and ends far above the rigid-gap estimate.
    assert s.inlet_pressure[0] == 0.0
    assert s.inlet_pressure[-1] > 3 * q.operating_point.inlet_pressure_rigid.value


def test_a_syringe_pump_stalls_and_a_source_settles_as_in_the_cli():
    design = dict(preset="pnas-small", gap="95um", viscosity="glycerol:85%@22C",
                  poisson="0.4999", mesh="coarse")
    r = softfuse.simulate(flux="0.3mL/min", supply="syringe", compliance="2uL/kPa",
                          stall_pressure="10kPa", end_time="10min", **design)
    assert_same(r.to_dict(), cli("simulate", "--preset", "pnas-small", "--gap", "95um",
                                 "--viscosity", "glycerol:85%@22C", "--poisson", "0.4999",
                                 "--mesh", "coarse", "--flux", "0.3mL/min", "--supply",
                                 "syringe", "--compliance", "2uL/kPa", "--stall-pressure",
                                 "10kPa", "--end-time", "10min"))
    assert r.run.stalled_at is not None and r.run.stalled_at > 0
    assert np.nanmax(r.run.samples.inlet_pressure) < 1.1e4
    s = softfuse.simulate(pressure_drop="20kPa", supply="source",
                          resistance="5kPa/(mL/min)", **design)
    assert s.run.outcome.kind == "steady"
    last = s.run.samples[len(s.run.samples) - 1]
    # The cell holds the source's pressure less the resistance's share.
    assert abs(last.inlet_pressure - (20e3 - 5e3 / (1e-6 / 60) * last.flux_in)) < 1.0


def test_the_fuse_law_is_the_clis_and_a_full_solve_lies_within_its_bands():
    design = dict(preset="pnas-small", gap="95um", viscosity="glycerol:85%@22C",
                  poisson="0.4999", inlet_radius="1.5mm")
    law = softfuse.law(**design)
    assert_same(law.to_dict(), cli("law", "--preset", "pnas-small", "--gap", "95um",
                                   "--viscosity", "glycerol:85%@22C", "--poisson", "0.4999",
                                   "--inlet-radius", "1.5mm"))
    assert law.source == "surrogate" and law.reset_flux < law.critical_flux
    p = law.points
    parts = list(p.part)
    assert parts[0] == "open" and parts[-1] == "throttled" and "unstable" not in parts
    # The full solve's open branch at the served points' fluxes, within their bands.
    full = softfuse.law(full=True, mesh="default-closure", max_ratio=1.5, **design)
    q = full.points
    open_full = [k for k, part in enumerate(q.part) if part == "open"]
    for k, part in enumerate(parts):
        if part != "open" or p.flux_ratio[k] == 0.0:
            continue
        x = np.interp(p.flux_ratio[k], q.flux_ratio[open_full], q.pressure[open_full])
        assert abs(p.pressure[k] - x) <= p.pressure_error[k], (p.flux_ratio[k], x)
    # The trace ends at its first point past max_ratio.
    top = sorted(q.flux_ratio)
    assert top[-1] >= 1.5 > top[-2]
    with pytest.raises(softfuse.InputError, match="max-ratio"):
        softfuse.law(max_ratio=0.5, **design)
