import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rmp_pin.exceptions import ParameterError
from rmp_pin.seakeeping.wave_spectrum import (
    Cos2sSpreading,
    JonswapSpectrum,
    PiersonMoskowitzSpectrum,
    dnv_peak_enhancement,
)

OMEGA = np.linspace(1e-3, 20.0, 400_001)  # fine grid for independent quadrature [rad/s]


def m0_by_trapezoid(spectrum):
    return float(np.trapezoid(spectrum.density(OMEGA), OMEGA))


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 7.0])
@pytest.mark.parametrize(("hs", "tp"), [(3.0, 9.0), (1.0, 5.0), (6.0, 14.0)])
def test_jonswap_m0_gives_back_hs(hs, tp, gamma):
    spectrum = JonswapSpectrum(hs, tp, gamma)
    assert 4.0 * math.sqrt(m0_by_trapezoid(spectrum)) == pytest.approx(hs, rel=1e-4)


def test_pierson_moskowitz_m0_gives_back_hs():
    spectrum = PiersonMoskowitzSpectrum(3.0, 9.0)
    assert 4.0 * math.sqrt(m0_by_trapezoid(spectrum)) == pytest.approx(3.0, rel=1e-5)


@pytest.mark.parametrize(
    "spectrum",
    [
        PiersonMoskowitzSpectrum(3.0, 9.0),
        JonswapSpectrum(3.0, 9.0, 3.3),
        JonswapSpectrum(2.0, 6.0, 1.5),
    ],
)
def test_spectrum_peaks_at_tp(spectrum):
    omega = np.linspace(0.2, 3.0, 280_001)
    peak = omega[np.argmax(spectrum.density(omega))]
    assert 2.0 * math.pi / peak == pytest.approx(spectrum.peak_period_s, rel=1e-4)


def test_jonswap_with_gamma_one_is_pierson_moskowitz():
    omega = np.linspace(0.1, 4.0, 500)
    np.testing.assert_allclose(
        JonswapSpectrum(2.5, 8.0, 1.0).density(omega),
        PiersonMoskowitzSpectrum(2.5, 8.0).density(omega),
        rtol=1e-9,
    )


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_normalisation_agrees_with_dnv_approximation(gamma):
    # DNV-RP-C205's closed form A_γ = 1 − 0.287 ln γ is a fit of the exact integral.
    spectrum = JonswapSpectrum(1.0, 10.0, gamma)
    assert spectrum._normalisation == pytest.approx(1.0 - 0.287 * math.log(gamma), rel=0.02)


def test_spectrum_is_zero_at_and_below_zero_frequency():
    assert np.all(JonswapSpectrum(3.0, 9.0).density([-1.0, 0.0]) == 0.0)


def test_density_keeps_the_shape_of_its_input():
    spectrum = JonswapSpectrum(3.0, 9.0)
    assert spectrum.density(np.ones((3, 4))).shape == (3, 4)
    assert np.ndim(spectrum.density(0.7)) == 0


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"significant_wave_height_m": 0.0, "peak_period_s": 9.0}, "significant_wave_height_m"),
        ({"significant_wave_height_m": 3.0, "peak_period_s": -1.0}, "peak_period_s"),
        (
            {"significant_wave_height_m": 3.0, "peak_period_s": 9.0, "peak_enhancement": 0.9},
            "peak_enhancement",
        ),
        (
            {"significant_wave_height_m": math.nan, "peak_period_s": 9.0},
            "significant_wave_height_m",
        ),
    ],
)
def test_jonswap_rejects_out_of_range_parameters(kwargs, field):
    with pytest.raises(ParameterError) as error:
        JonswapSpectrum(**kwargs)
    assert error.value.field == field
    assert error.value.owner == "JonswapSpectrum"


@pytest.mark.parametrize("s", [1.0, 4.0, 10.0, 40.0])
def test_cos2s_spreading_integrates_to_one(s):
    theta = np.linspace(-np.pi, np.pi, 200_001)
    assert np.trapezoid(Cos2sSpreading(s).density(theta), theta) == pytest.approx(1.0, rel=1e-6)


@pytest.mark.parametrize("s", [2.0, 10.0, 30.0])
def test_cos2s_samples_have_the_analytic_mean_cosine(s):
    spreading = Cos2sSpreading(s)
    theta = spreading.sample(np.random.default_rng(0), 100_000)
    # E[cos θ] = s/(s+1) for D ∝ cos^(2s)(θ/2); the sample mean has std ≲ 0.003 here.
    assert np.mean(np.cos(theta)) == pytest.approx(s / (s + 1.0), abs=0.01)
    assert abs(np.mean(np.sin(theta))) < 0.01


def test_cos2s_rejects_non_positive_exponent():
    with pytest.raises(ParameterError):
        Cos2sSpreading(0.0)


@given(
    hs=st.floats(0.5, 10.0),
    tp=st.floats(3.0, 20.0),
)
@settings(max_examples=30, deadline=None)
def test_dnv_peak_enhancement_is_between_one_and_five(hs, tp):
    gamma = dnv_peak_enhancement(hs, tp)
    assert 1.0 <= gamma <= 5.0
    if tp / math.sqrt(hs) >= 5.0:
        assert gamma == 1.0
