"""Vectorised qc and critical_constant equal the scalar calls element by element."""

import numpy as np
import pytest

import softfuse


def test_vectorised_qc_equals_scalar_qc_on_a_grid():
    gaps = np.linspace(50e-6, 200e-6, 7)
    depths = np.array([1e-3, 2e-3, 4e-3])[:, None]
    many = softfuse.qc(preset="pnas-small", gap=gaps, depth=depths, modulus="sylgard527")
    assert many.critical_flux.shape == (3, 7)
    for i in range(3):
        for j in range(7):
            one = softfuse.qc(
                preset="pnas-small", gap=float(gaps[j]), depth=float(depths[i, 0]),
                modulus="sylgard527",
            )
            assert many.critical_flux[i, j] == one.critical_flux.value
            assert many.critical_flux_error[i, j] == one.critical_flux_error.value
            assert many.aspect_ratio[i, j] == one.aspect_ratio
            assert many.critical_constant[i, j] == one.critical_constant.value


def test_vectorised_qc_with_a_compressible_slab_equals_scalar_qc():
    radius = np.array([10e-3, 30e-3, 60e-3])
    many = softfuse.qc(preset="pnas-small", radius=radius, bulk_modulus="1.5GPa")
    for k, r in enumerate(radius):
        one = softfuse.qc(preset="pnas-small", radius=float(r), bulk_modulus="1.5GPa")
        assert many.critical_flux[k] == one.critical_flux.value
        assert many.critical_constant[k] == one.critical_constant.value


def test_vectorised_critical_constant_equals_scalar_calls():
    a = np.geomspace(0.3, 1000.0, 25)
    many = softfuse.critical_constant(a)
    for k, ak in enumerate(a):
        one = softfuse.critical_constant(float(ak))
        assert many.value[k] == one.value and many.error[k] == one.error
        assert many.fit_error[k] == one.fit_error and many.table_error[k] == one.table_error
    kappa = np.array([0.0, 1e-4, 2e-4])
    shifted = softfuse.critical_constant(15.0, compressibility=kappa)
    for k, kk in enumerate(kappa):
        one = softfuse.critical_constant(15.0, compressibility=float(kk))
        assert shifted.value[k] == one.value


def test_a_bad_element_names_its_index_and_the_field():
    with pytest.raises(softfuse.InputError, match=r"element 2: .*gap"):
        softfuse.qc(preset="pnas-small", gap=np.array([1e-4, 2e-4, -1e-4]))
    with pytest.raises(softfuse.InputError, match="flux: not taken by a vectorised qc"):
        softfuse.qc(preset="pnas-small", gap=np.array([1e-4]), flux="20mL/min")
