"""Sensitivity to frequency error: the closed forms behind the curves, the robust flatness design,
and the mass experiment with the shapers."""

import numpy as np
import pytest

import elastolab as el
from elastolab.evaluation import robustness as rb
from elastolab.presentation.robustness_figures import figure_sensitivity
from elastolab.evaluation.analysis import mismatch_factor
from elastolab.evaluation.experiments import run_experiment
from elastolab.designs.robust_flatness import fbc_robust, robust_flat_output, spectrum_of_velocity
from elastolab.designs.shaping import SHAPERS

ERRORS = [-0.3, -0.1, -0.02, 0.0, 0.02, 0.1, 0.3]


@pytest.fixture(scope="module")
def curves():
    return rb.sensitivity(("solid", "fbc", "fbc_damping", "zv", "zvd", "ei", "zvd_equal_time", "fbc_robust"),
                          errors=ERRORS)


def test_plants_have_the_stated_frequency_error():
    for e in ERRORS:
        plant = rb.plant_with_frequency_error(e)
        assert plant.natural_frequency / el.TESTBED.natural_frequency == pytest.approx(1 + e, rel=1e-14)
        assert (plant.mass, plant.damping) == (el.TESTBED.mass, el.TESTBED.damping)
    with pytest.raises(ValueError, match="error"):
        rb.plant_with_frequency_error(-1.0)


def test_fbc_damping_follows_the_mismatch_law_exactly(curves):
    """Stiffness error only: the residual is |1 - w_p^2 / w_d^2| times solid's, exactly (same
    plant, same decay); FBC (damping neglected) only approximately."""
    law = np.array([mismatch_factor(rb.plant_with_frequency_error(e)) for e in ERRORS])
    np.testing.assert_allclose(law, np.abs(1 - (1 + np.array(ERRORS)) ** 2), rtol=1e-12)
    off = np.array(ERRORS) != 0.0
    np.testing.assert_allclose(curves.relative("fbc_damping")[off], law[off], rtol=1e-6)
    np.testing.assert_allclose(curves.theory("fbc")[off], law[off])
    assert np.max(np.abs(curves.relative("fbc")[off] - law[off])) < 0.02


@pytest.mark.parametrize("method", ["zv", "zvd", "ei"])
def test_shaper_amplitude_is_v_times_solid(curves, method):
    v = curves.theory(method)
    np.testing.assert_allclose(curves.amplitude[method], v * curves.amplitude["solid"], rtol=1e-7,
                               atol=np.max(curves.floor[method]))


def test_exact_designs_sit_at_the_floor_only_at_zero_error(curves):
    centre = ERRORS.index(0.0)
    for method in ("fbc_damping", "zv", "zvd", "zvd_equal_time", "fbc_robust"):
        assert curves.at_floor[method][centre]
        assert not np.delete(curves.at_floor[method], centre).any()
    assert not curves.at_floor["ei"].any() and not curves.at_floor["fbc"].any()


def test_zvd_band_is_wider_than_fbc_and_zv(curves):
    fine = rb.sensitivity(("fbc_damping", "zv", "zvd"), errors=np.linspace(-0.3, 0.3, 121))
    widths = {m: np.subtract(*fine.band(m, 0.5)[::-1]) for m in ("fbc_damping", "zv", "zvd")}
    assert widths["zvd"] > 5 * widths["zv"] and widths["zvd"] > 5 * widths["fbc_damping"]
    assert curves.band("ei", 0.5) is None  # EI leaves its 5 % = 0.65 m/s^2 even at e = 0


def test_robust_flatness_has_a_double_zero():
    """FBC damping's residual grows like |e|, the robust design's like e^2."""
    ref = el.rest_to_rest(0.55, 0.4)
    u, fd = fbc_robust(ref, el.TESTBED), el.fbc_damping(ref, el.TESTBED)
    small = [rb.plant_with_frequency_error(e) for e in (0.001, 0.002)]
    robust = [rb.residual_amplitude(u, p) for p in small]
    linear = [rb.residual_amplitude(fd, p) for p in small]
    assert robust[1] / robust[0] == pytest.approx(4.0, rel=0.02)
    assert linear[1] / linear[0] == pytest.approx(2.0, rel=0.02)
    flat = robust_flat_output(ref, el.TESTBED)
    sigma = el.TESTBED.damping / (2 * el.TESTBED.mass)
    wd = el.TESTBED.natural_frequency * np.sqrt(1 - el.TESTBED.damping_ratio**2)
    assert abs(spectrum_of_velocity(flat, complex(-sigma, wd))) < 1e-12 * abs(spectrum_of_velocity(flat, 0j))
    assert u.goal == pytest.approx(0.55, abs=1e-11) and u.duration == 0.4


def test_spectrum_of_velocity_against_quadrature():
    from scipy.integrate import quad

    ref = el.rest_to_rest(0.55, 0.7)
    pole = complex(-0.3, 40.0)
    re = quad(lambda t: float(ref(t, 1)) * np.real(np.exp(-pole * t)), 0, 0.7, limit=200)[0]
    im = quad(lambda t: float(ref(t, 1)) * np.imag(np.exp(-pole * t)), 0, 0.7, limit=200)[0]
    assert spectrum_of_velocity(ref, pole) == pytest.approx(complex(re, im), abs=1e-12)


def test_unavailable_methods_are_named(monkeypatch):
    def broken(reference, load):
        raise ModuleNotFoundError("No module named 'torch'")

    monkeypatch.setitem(el.METHODS, "dqn", broken)
    result = rb.sensitivity(("solid", "dqn"), errors=[0.0])
    assert result.methods == ("solid",) and "torch" in result.unavailable["dqn"]
    assert "elastolab[learning]" in result.unavailable["dqn"]
    with pytest.raises(ValueError, match="method"):
        rb.sensitivity(("solid", "nope"))
    with pytest.raises(ValueError, match="methods"):
        rb.sensitivity("zv")


def test_figure_builds(curves):
    figure = figure_sensitivity(curves)
    assert len(figure.axes) == 2
    assert "round-off floor" in " ".join(t.get_text() for t in figure.axes[0].texts)


def test_mass_experiment_with_the_shapers():
    """Fig. 5's grid on the ideal plant, designs for 281 g: at 200 g (+18.5 % frequency) ZVD
    leaves less than half of FBC damping's residual, and every shaper's swing amplitude is
    its V at the plant times solid's (mass error changes frequency and decay: V takes both)."""
    methods = ("solid", "fbc_damping", "zv", "zvd", "ei")
    results = run_experiment("mass", runs=1, ideal=True, methods=methods)
    at = {m: results.at(m, 0.2)[0] for m in methods}
    assert at["zvd"] < 0.5 * at["fbc_damping"] < at["solid"]
    reference = el.rest_to_rest(0.55, 0.4)
    for mass in (0.098, 0.2, 0.45):
        plant = el.TESTBED.with_mass(mass)
        for m in ("zv", "zvd", "ei"):
            v = SHAPERS[m](el.TESTBED).vibration(plant)
            shaped = rb.residual_amplitude(el.design(m, reference, el.TESTBED), plant)
            assert shaped == pytest.approx(v * rb.residual_amplitude(reference, plant), rel=1e-8)
