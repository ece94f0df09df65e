"""The design calculator from Python equals `softfuse qc/size/verify --json`."""

import numpy as np
import pytest

import softfuse
from conftest import assert_same, cli

DESIGNS = [
    (dict(preset="pnas-small"), ["--preset", "pnas-small"]),
    (
        dict(preset="pnas-small", flux="20mL/min", tol="gap=5um,modulus=10%"),
        ["--preset", "pnas-small", "--flux", "20mL/min", "--tol", "gap=5um,modulus=10%"],
    ),
    (
        # SI numbers from Python, units on the command line.
        dict(radius=0.03, depth=0.002, gap=1e-4, modulus=880.0, viscosity=1e-3, flux=3.3e-7),
        [
            "--radius", "30mm", "--depth", "2mm", "--gap", "100um", "--modulus", "880Pa",
            "--viscosity", "1mPa.s", "--flux", "3.3e-7m^3/s",
        ],
    ),
    (
        dict(
            preset="pnas-glycerol-a4",
            modulus="sylgard527",
            viscosity="glycerol:85%@22C",
            tol={"gap": "5um", "viscosity": "10%"},
            bulk_modulus="1.5GPa",
            density="1.2g/cm^3",
            inlet_radius="1mm",
        ),
        [
            "--preset", "pnas-glycerol-a4", "--modulus", "sylgard527",
            "--viscosity", "glycerol:85%@22C", "--tol", "gap=5um", "--tol", "viscosity=10%",
            "--bulk-modulus", "1.5GPa", "--density", "1.2g/cm^3", "--inlet-radius", "1mm",
        ],
    ),
    (
        dict(preset="pnas-small", poisson=0.4999, tol=["gap=2um", "poisson=0.00005"]),
        ["--preset", "pnas-small", "--poisson", "0.4999", "--tol", "gap=2um",
         "--tol", "poisson=0.00005"],
    ),
]


@pytest.mark.parametrize("kwargs,argv", DESIGNS)
def test_qc_equals_the_cli(kwargs, argv):
    r = softfuse.qc(**kwargs)
    assert isinstance(r, softfuse.DesignResult)
    assert_same(r.to_dict(), cli("qc", *argv))
    # Attribute access reads the same document.
    assert r.critical_flux.value == r.to_dict()["critical_flux"]["value"]
    assert r.critical_flux.unit == "m^3/s"


@pytest.mark.parametrize(
    "parameter,target,kwargs,argv",
    [
        ("gap", "25mL/min", dict(preset="pnas-small"), ["--preset", "pnas-small"]),
        ("modulus", 4e-7, dict(preset="pnas-small"), ["--preset", "pnas-small"]),
        ("depth", "30mL/min", dict(preset="pnas-small", depth=None), ["--preset", "pnas-small"]),
        ("radius", "40mL/min", dict(preset="pnas-small"), ["--preset", "pnas-small"]),
    ],
)
def test_size_equals_the_cli(parameter, target, kwargs, argv):
    r = softfuse.size(parameter, target, **kwargs)
    t = target if isinstance(target, str) else f"{target!r}m^3/s"
    assert_same(r.to_dict(), cli("size", parameter, "--target", t, *argv))
    assert r.solved_for.parameter == parameter
    # The sized design has the target cutoff.
    want = r.solved_for.target_flux.value
    assert abs(r.critical_flux.value - want) <= 1e-9 * want


def test_verify_equals_the_cli_and_carries_the_solver_check():
    r = softfuse.verify(preset="pnas-small", mesh="coarse")
    assert_same(r.to_dict(), cli("verify", "--preset", "pnas-small", "--mesh", "coarse"))
    v = r.verification
    assert v.agrees and v.solver_c_error > 0 and v.mesh == "coarse"


def test_verify_with_the_transient_check_equals_the_cli():
    r = softfuse.verify(preset="pnas-small", mesh="coarse", transient=True)
    assert_same(
        r.to_dict(), cli("verify", "--preset", "pnas-small", "--mesh", "coarse", "--transient")
    )
    assert r.transient is not None


@pytest.mark.parametrize("gap", ["100um", "0.1 mm", 1e-4, "1e-4m", np.float64(1e-4)])
def test_unit_strings_and_si_numbers_are_the_same_input(gap):
    r = softfuse.qc(preset="pnas-small", gap=gap)
    ref = softfuse.qc(preset="pnas-small", gap="100um")
    assert abs(r.critical_flux.value - ref.critical_flux.value) <= 1e-12 * ref.critical_flux.value


def test_critical_constant_equals_the_one_qc_reports():
    for kwargs, argv in DESIGNS:
        doc = cli("qc", *argv)
        kappa = doc["compressibility"]["kappa"] if doc["compressibility"] else None
        c = softfuse.critical_constant(doc["aspect_ratio"], compressibility=kappa)
        d = c.to_dict()
        assert d.pop("aspect_ratio") == doc["aspect_ratio"]
        d.pop("compressibility")
        assert_same(d, doc["critical_constant"])


def test_the_2d_limit_is_a_critical_constant():
    c = softfuse.critical_constant(float("inf"))
    assert c.aspect_ratio == "inf"
    assert 1.3 < c.value < 1.5 and c.error > 0


def test_sampled_tolerances_equal_the_cli_and_a_seed_reproduces_them():
    kwargs = dict(preset="pnas-small", flux="24mL/min", tol="gap=normal:2um,modulus=10%")
    r = softfuse.qc(samples=20000, seed=5, **kwargs)
    argv = ["--preset", "pnas-small", "--flux", "24mL/min", "--tol", "gap=normal:2um,modulus=10%"]
    assert_same(r.to_dict(), cli("qc", *argv, "--samples", "20000", "--seed", "5"))
    assert r.sampled.samples == 20000 and r.sampled.outside_band == 0
    assert r.to_dict()["sampled"] == softfuse.qc(samples=20000, seed=5, **kwargs).to_dict()["sampled"]
    with pytest.raises(TypeError):
        softfuse.qc(samples=1.5, **kwargs)


def test_sweep_equals_the_cli_and_each_point_equals_qc():
    s = softfuse.sweep("gap=60um..140um", steps=5, log=True, preset="pnas-small", flux="20mL/min")
    assert_same(
        s.to_dict(),
        cli("sweep", "--preset", "pnas-small", "--flux", "20mL/min", "--vary", "gap=60um..140um",
            "--steps", "5", "--log"),
    )
    d = s.to_dict()
    for point in d["points"]:
        one = softfuse.qc(preset="pnas-small", flux="20mL/min", gap=point["inputs"][0])
        assert point["outputs"]["critical_flux"] == pytest.approx(one.critical_flux.value, rel=1e-12)
    two = softfuse.sweep(["gap=60um..140um", "depth=1mm..3mm"], steps=3, preset="pnas-small")
    assert len(two.to_dict()["points"]) == 9


def test_plot_and_report_write_what_the_cli_writes(tmp_path):
    ours = tmp_path / "ours.svg"
    r = softfuse.plot("time-current", str(ours), preset="pnas-small", flux="40mL/min")
    assert r.figure == str(ours) and r.format == "svg"
    theirs = tmp_path / "theirs.svg"
    cli("plot", "time-current", "--preset", "pnas-small", "--flux", "40mL/min", "--out", str(theirs))
    assert ours.read_bytes() == theirs.read_bytes()
    rep = softfuse.report(str(tmp_path / "rep"), preset="pnas-small", flux="24mL/min",
                          tol="gap=normal:2um", samples=1000)
    assert (tmp_path / "rep" / "report.md").read_text().startswith("# Soft fluidic fuse")
    assert rep.sampled.samples == 1000
    assert_same(rep.to_dict(), cli("report", "--preset", "pnas-small", "--flux", "24mL/min",
                                   "--tol", "gap=normal:2um", "--samples", "1000",
                                   "--out", str(tmp_path / "rep2")))


def test_an_inlet_offset_scales_the_cutoff_by_the_reported_factor():
    centred = softfuse.qc(preset="pnas-small")
    off = softfuse.qc(preset="pnas-small", inlet_offset="6mm")
    factor = off["inlet_offset"]["factor"]
    assert abs(off["inlet_offset"]["offset_ratio"] - 0.2) < 1e-12
    assert abs(off["critical_flux"]["value"] / centred["critical_flux"]["value"] - factor) < 1e-12
    # A bare number is metres.
    assert softfuse.qc(preset="pnas-small", inlet_offset=0.006)["inlet_offset"]["factor"] == factor
