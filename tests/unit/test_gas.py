"""Tests of mcng.learning.gas: equivalence with the numpy reference and with main's frozen kernels
(``gas_baseline.py``), validation, stability, entropy."""

from __future__ import annotations

import math

import gas_baseline
import numpy as np
import pytest
from ng_reference import robot_like_data, train_literal_reference, train_reference

from mcng.learning import gas as gas_module
from mcng.learning.gas import NeuralGas, draw_indices

SCHEDULE = {"lambda_initial": 10.0, "lambda_final": 0.01, "eps_initial": 0.5, "eps_final": 0.005}


@pytest.fixture(scope="module")
def robot() -> np.ndarray:
    return robot_like_data()


@pytest.mark.parametrize(
    ("m", "d_eff", "dataset"),
    [(0.0, None, "uniform"), (1.0, 3.0, "uniform"), (2.0, 1.0, "ramp"), (2 / 3, 3.0, "robot")],
)
def test_kernel_matches_numpy_reference(m, d_eff, dataset, robot):
    rng = np.random.default_rng(5)
    X = {
        "uniform": rng.random((500, 3)),
        "ramp": rng.random((500, 1)) ** 0.5,
        "robot": robot[:2000],
    }[dataset]
    steps, n_units, seed = 4000, 12, 11
    control = "smoothed" if m else "none"
    gas = NeuralGas(n_units=n_units, steps=steps, control=control, m=m, d_eff=d_eff,
                    random_state=seed, **SCHEDULE).fit(X)
    init_idx, sample_idx = draw_indices(len(X), n_units, steps, seed)
    ref = train_reference(X, init_idx, sample_idx, m=m, d_eff=d_eff or 1.0, **SCHEDULE)
    np.testing.assert_allclose(gas.prototypes_, ref, rtol=0, atol=1e-9)
    # The reference is a real check only if training moved the prototypes.
    assert np.abs(ref - np.asarray(X, dtype=float)[init_idx]).max() > 1e-3


@pytest.mark.parametrize(("m", "d_eff", "eps_max", "steps"),
                         [(1.0, 2.0, 0.3, 6000), (2 / 3, 3.0, 0.9, 6000), (0.5, 2.0, 0.6, 300)])
def test_literal_rule_matches_its_reference_from_the_equations(m, d_eff, eps_max, steps):
    """Guards the literal rule against a reference written from eqs. 4.4 and 4.9 with its
    own set-up: where a unit's first interval counts from (step −N), the calibration of ε₀
    (median bracket over the first 5 000 inputs, with Δt = N), the cap ε_max and the winner's
    rate applied to the whole neighbourhood update.  The prototypes, the capped share and the
    geometric-mean rate must agree; the rate sequence must actually hit the cap and vary."""
    rng = np.random.default_rng(8)
    X = np.vstack([rng.random((2000, 2)), 0.2 + 0.1 * rng.random((2000, 2))])
    n_units, seed = 8, 3
    gas = NeuralGas(n_units=n_units, steps=steps, control="literal", m=m, d_eff=d_eff,
                    eps_max=eps_max, random_state=seed, **SCHEDULE).fit(X)
    init_idx, sample_idx = draw_indices(len(X), n_units, steps, seed)
    W, rates, eps0_scale = train_literal_reference(X, init_idx, sample_idx, m=m, d_eff=d_eff,
                                                   eps_max=eps_max, **SCHEDULE)
    np.testing.assert_allclose(gas.prototypes_, W, rtol=0, atol=1e-9)
    assert gas.eps0_scale_ == pytest.approx(eps0_scale, rel=1e-9)
    capped = rates >= eps_max
    assert gas.capped_fraction_ == pytest.approx(capped.mean())
    t = np.arange(steps) / max(steps - 1, 1)
    eps = SCHEDULE["eps_initial"] * (SCHEDULE["eps_final"] / SCHEDULE["eps_initial"]) ** t
    assert gas.rate_ratio_ == pytest.approx(np.exp(np.mean(np.log(rates / eps))), rel=1e-9)
    # A real check only if the cap binds at some steps and not at others.
    assert 0.0 < capped.mean() < 1.0
    assert np.abs(W - X[init_idx]).max() > 1e-3


def test_same_seed_same_result_and_seeds_differ(robot):
    params = {"n_units": 10, "steps": 3000, "control": "smoothed", "m": 0.5, "d_eff": 3.0}
    a = NeuralGas(random_state=3, **params).fit(robot).prototypes_
    b = NeuralGas(random_state=3, **params).fit(robot).prototypes_
    c = NeuralGas(random_state=4, **params).fit(robot).prototypes_
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_checkpoints_do_not_change_training(robot):
    params = {"n_units": 10, "steps": 5000, "control": "literal", "m": 1.0, "d_eff": 2.0,
              "random_state": 1}
    plain = NeuralGas(**params).fit(robot)
    traced = NeuralGas(entropy_checkpoints=7, **params).fit(robot)
    np.testing.assert_array_equal(plain.prototypes_, traced.prototypes_)
    assert plain.entropy_trace_.shape == (0, 2)
    trace = traced.entropy_trace_
    assert trace.shape == (7, 2)
    assert np.all(np.diff(trace[:, 0]) > 0) and trace[-1, 0] == 5000
    assert trace[-1, 1] == pytest.approx(traced.winner_entropy(robot))


# The extremes are those the config schema allows: m in (-1, 10].
@pytest.mark.parametrize("control", ["smoothed", "literal"])
@pytest.mark.parametrize("m", [-0.99, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0, 10.0])
def test_no_divergence_on_robot_like_data(m, control, robot):
    gas = NeuralGas(n_units=30, steps=30_000, control=control, m=m, d_eff=3.0,
                    random_state=0).fit(robot)
    W = gas.prototypes_
    assert np.all(np.isfinite(W))
    # Every update is a convex step towards an input, so prototypes stay in the data's box.
    lo, hi = robot.min(axis=0), robot.max(axis=0)
    assert np.all(W >= lo - 1e-9) and np.all(W <= hi + 1e-9)
    assert np.isfinite(gas.winner_entropy(robot))
    assert 0.0 <= gas.capped_fraction_ <= 1.0
    assert np.isfinite(gas.rate_ratio_) and gas.rate_ratio_ >= 0.0


def test_control_raises_entropy_on_inhomogeneous_data(robot):
    common = {"n_units": 30, "steps": 60_000, "random_state": 0}
    plain = NeuralGas(m=0.0, **common).fit(robot).winner_entropy(robot)
    for control in ("smoothed", "literal"):
        controlled = NeuralGas(control=control, m=2 / 3, d_eff=3.0, **common).fit(robot)
        assert controlled.winner_entropy(robot) > plain + 0.02, control


def test_literal_rule_at_m0_is_plain_ng(robot):
    """With m = 0 and eps0 = 1 the bracket drops out: ε_s(t) = ε(t), the plain gas (to the
    rounding of exp(log ε))."""
    common = {"n_units": 12, "steps": 4000, "random_state": 2, **SCHEDULE}
    plain = NeuralGas(**common).fit(robot)
    literal = NeuralGas(control="literal", m=0.0, d_eff=3.0, **common).fit(robot)
    np.testing.assert_allclose(plain.prototypes_, literal.prototypes_, rtol=0, atol=1e-12)
    assert literal.rate_ratio_ == pytest.approx(1.0) and literal.capped_fraction_ == 0.0


def test_literal_rule_calibration_sets_the_median_rate(robot):
    """eps0 scales ε₀(t) by exactly its factor; at the start the median rate is eps0 · ε(t)."""
    from mcng.learning.gas import literal_reference_bracket

    rng = np.random.default_rng(0)
    W = robot[rng.choice(len(robot), 30, replace=False)]
    inputs = robot[rng.integers(0, len(robot), 5000)]
    log_b0 = literal_reference_bracket(inputs, W, 3.0)
    dist2 = ((inputs[:, None, :] - W[None]) ** 2).sum(axis=2).min(axis=1)
    bracket = -math.log(30) - 1.5 * np.log(dist2[dist2 > 0])
    assert np.mean(bracket < log_b0) == pytest.approx(0.5, abs=0.01)
    common = {"n_units": 30, "steps": 2000, "control": "literal", "m": 0.5, "d_eff": 3.0,
              "random_state": 0}
    one = NeuralGas(**common).fit(robot)
    half = NeuralGas(eps0=0.5, **common).fit(robot)
    assert half.eps0_scale_ == pytest.approx(0.5 * one.eps0_scale_)


def test_fit_outputs_and_predict(robot):
    X_eval = robot[:5000]
    gas = NeuralGas(n_units=8, steps=2000, random_state=0).fit(robot, X_eval=X_eval)
    assert gas.prototypes_.shape == (8, 8)
    assert gas.winner_counts_.shape == (8,) and gas.winner_counts_.sum() == len(X_eval)
    labels = gas.predict(X_eval)
    assert labels.dtype.kind == "i" and labels.shape == (5000,)
    np.testing.assert_array_equal(np.bincount(labels, minlength=8), gas.winner_counts_)
    d2 = ((X_eval[:, None, :].astype(float) - gas.prototypes_[None]) ** 2).sum(axis=2)
    np.testing.assert_array_equal(labels, d2.argmin(axis=1))
    assert np.all(np.isnan(gas.log_density_))


def test_progress_is_reported(robot):
    seen: list[int] = []

    class Recorder:
        def update(self, done: int) -> None:
            seen.append(done)

    NeuralGas(n_units=5, steps=1234, random_state=0).fit(robot, progress=Recorder())
    assert seen[-1] == 1234 and seen == sorted(seen) and len(seen) > 1


def test_predict_before_fit_raises():
    with pytest.raises(RuntimeError, match="not fitted"):
        NeuralGas().predict(np.zeros((3, 2)))


@pytest.mark.parametrize(
    ("params", "message"),
    [
        # The constraints table: the parameter, what it must be, and the value it got.
        ({"control": "smoothed", "m": 1.0, "d_eff": 0.0}, r"^d_eff must be .*> 0.*, got 0\.0$"),
        ({"control": "literal", "m": 1.0, "d_eff": -2.0}, r"^d_eff must be .*, got -2\.0$"),
        ({"control": "literal", "m": -1.0, "d_eff": 1.0}, r"^m must be .*> -1.*, got -1\.0$"),
        ({"control": "smoothed", "m": -3.0, "d_eff": 1.0}, r"^m must be .*, got -3\.0$"),
        ({"m": float("nan")}, r"^m must be a finite number .*, got nan$"),
        ({"control": "maybe"},
         r"^control must be one of none, literal, smoothed, utility, got 'maybe'$"),
        ({"control": "literal", "m": 0.5, "d_eff": 1.0, "eps0": 0.0},
         r"^eps0 must be .*, got 0\.0$"),
        ({"control": "literal", "m": 0.5, "d_eff": 1.0, "eps0": -1.0},
         r"^eps0 must be .*, got -1\.0$"),
        ({"eps_initial": 0.0}, r"^eps_initial must be .*\(0, 1\].*, got 0\.0$"),
        ({"eps_final": 1.5}, r"^eps_final must be .*\(0, 1\].*, got 1\.5$"),
        ({"eps_max": -0.1}, r"^eps_max must be .*\(0, 1\].*, got -0\.1$"),
        ({"smoothing": 2.0}, r"^smoothing must be .*\(0, 1\].*, got 2\.0$"),
        ({"lambda_initial": 0.0}, r"^lambda_initial must be .*> 0.*, got 0\.0$"),
        ({"lambda_final": -1.0}, r"^lambda_final must be .*> 0.*, got -1\.0$"),
        ({"steps": 0}, r"^steps must be an integer >= 1, got 0$"),
        ({"steps": 2.5}, r"^steps must be an integer >= 1, got 2\.5$"),
        ({"n_units": 0}, r"^n_units must be an integer >= 1, got 0$"),
        ({"n_units": True}, r"^n_units must be an integer >= 1, got True$"),
        ({"entropy_checkpoints": -1}, r"^entropy_checkpoints must be an integer >= 0, got -1$"),
        ({"random_state": -1}, r"^random_state must be .*, got -1$"),
        # What one parameter may be depends on another.
        ({"control": "smoothed", "m": 1.0, "d_eff": None},
         r"^d_eff must be .* with control='smoothed' .*, got None$"),
        ({"m": 0.5, "d_eff": 1.0}, r"^m = 0\.5 needs a control rule .*control='none' m must be 0$"),
    ],
)
def test_invalid_parameters_raise(params, message):
    X = np.random.default_rng(0).random((50, 2))
    with pytest.raises(ValueError, match=message):
        NeuralGas(**{"n_units": 5, "steps": 10, **params}).fit(X)


def test_every_parameter_has_a_constraint_and_is_keyword_only_after_n_units():
    names = list(NeuralGas().get_params())
    assert names == list(NeuralGas._PARAMETER_CONSTRAINTS)
    with pytest.raises(TypeError):
        NeuralGas(30, 1000)


def test_get_and_set_params_as_scikit_learn():
    gas = NeuralGas(n_units=7, steps=500, control="smoothed", m=0.5, d_eff=2.0)
    params = gas.get_params()
    assert params["n_units"] == 7 and params["control"] == "smoothed" and params["d_eff"] == 2.0
    assert NeuralGas(**params).get_params() == params  # what sklearn.base.clone relies on
    assert gas.set_params(steps=900, m=1.0) is gas
    assert gas.steps == 900 and gas.m == 1.0
    with pytest.raises(ValueError, match="invalid parameter 'stepz'"):
        gas.set_params(stepz=3)


def test_fit_predict_is_fit_then_predict_and_y_is_ignored(robot):
    params = {"n_units": 6, "steps": 1500, "random_state": 4}
    labels = NeuralGas(**params).fit_predict(robot[:800], X_eval=robot[:100])
    gas = NeuralGas(**params).fit(robot[:800], np.zeros(800), X_eval=robot[:100])
    np.testing.assert_array_equal(labels, gas.predict(robot[:800]))
    assert gas.winner_counts_.sum() == 100  # X_eval is a keyword, not the y slot


def test_d_eff_is_not_needed_without_control():
    X = np.random.default_rng(0).random((50, 2))
    NeuralGas(n_units=5, steps=10, m=0.0, d_eff=None).fit(X)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_data_raises(bad):
    X = np.random.default_rng(0).random((50, 2))
    X[7, 1] = bad
    with pytest.raises(ValueError, match="NaN or inf"):
        NeuralGas(n_units=5, steps=10).fit(X)
    with pytest.raises(ValueError, match="X_eval"):
        NeuralGas(n_units=5, steps=10).fit(np.nan_to_num(X, posinf=0, neginf=0), X_eval=X)


def test_fewer_points_than_units_raises():
    with pytest.raises(ValueError, match="fewer than n_units"):
        NeuralGas(n_units=10, steps=10).fit(np.zeros((9, 2)))


def test_figures_draw(robot):
    import pandas as pd
    from matplotlib.figure import Figure

    from mcng.report.figures.gas import (
        figure_entropy_traces,
        figure_magnification,
        figure_prototypes,
    )

    gas = NeuralGas(n_units=30, steps=3000, entropy_checkpoints=3, random_state=0).fit(robot)
    azimuths = [22.5, 7.5, -7.5, -22.5, -67.5, -142.5, 142.5, 67.5]
    widths = [15.0] * 4 + [75.0] * 4
    fig = figure_prototypes({"ng": gas.prototypes_, "mcng1": gas.prototypes_}, azimuths,
                            widths, scenario_axes_fn=lambda ax: ax.plot([0, 1], [0, 1]))
    assert isinstance(fig, Figure) and len(fig.axes) == 4
    assert len(fig.axes[1].texts) == 30  # one number per unit
    fig = figure_entropy_traces({"ng": gas.entropy_trace_}, 30)
    assert len(fig.axes[0].lines) == 2  # the trace and H_max
    table = pd.DataFrame({"dim": [1, 1, 2], "m": [0.0, 2.0, 1.0],
                          "alpha_measured": [0.34, 1.0, 1.0], "alpha_std": [0.01] * 3})
    assert len(figure_magnification(table).axes) == 2


def test_the_literal_rules_scale_needs_one_input_off_the_prototypes():
    """The bracket's median is over the inputs that do not coincide with a prototype: one such
    input is enough (its own bracket, -log N - d/2 log |v - w|^2), none is refused by name
    rather than left to a median of nothing (nan)."""
    from mcng.learning.gas import literal_reference_bracket

    prototypes = np.array([[0.0, 0.0], [1.0, 0.0]])
    one_off = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.5]])
    expected = -math.log(2) - 0.5 * 2.0 * math.log(0.25)
    assert literal_reference_bracket(one_off, prototypes, 2.0) == pytest.approx(expected)
    with pytest.raises(ValueError, match="coincides with a prototype"):
        literal_reference_bracket(prototypes.copy(), prototypes, 2.0)


def test_information_optimal_exponent_gives_alpha_one():
    from mcng.experiment.magnification import alpha_theory
    from mcng.learning.gas import information_optimal_exponent

    for d in (1.0, 2.0, 3.3, 8.0):
        assert alpha_theory(d, information_optimal_exponent(d)) == pytest.approx(1.0)
    for bad in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(ValueError, match="d_eff"):
            information_optimal_exponent(bad)


def test_from_prototypes_classifies_like_the_fitted_gas():
    rng = np.random.default_rng(0)
    X = rng.random((500, 3))
    gas = NeuralGas(n_units=6, steps=2000, random_state=1).fit(X)
    restored = NeuralGas.from_prototypes(gas.prototypes_)
    np.testing.assert_array_equal(restored.predict(X), gas.predict(X))
    with pytest.raises(ValueError, match="prototypes"):
        NeuralGas.from_prototypes(np.full((3, 2), np.nan))


# -- the optimised kernels against main's, frozen in gas_baseline.py: bit for bit ----------

# The nearest-prototype kernel's name (it may become public).
_WINNERS = "winners" if hasattr(gas_module, "winners") else "_winners"


def _baseline_train(X, sample_idx, W, t_start, t_stop, schedule, control, state, _weight):
    """The frozen baseline's kernel behind the current kernel's arguments (it has no utility
    rule, so no weights)."""
    return gas_baseline._train_kernel(X, sample_idx, W, t_start, t_stop, *schedule, *control,
                                      *state)


def _fit(X, *, baseline, monkeypatch, **params):
    """A fit with the current kernels, or with the frozen baseline's in their place."""
    with monkeypatch.context() as patch:
        if baseline:
            patch.setattr(gas_module, "_train_kernel", _baseline_train)
            patch.setattr(gas_module, _WINNERS, gas_baseline._winners)
        return NeuralGas(**params).fit(X)


def _assert_same_fit(new, old):
    assert new.prototypes_.tobytes() == old.prototypes_.tobytes()  # bits, not just values
    np.testing.assert_array_equal(new.winner_counts_, old.winner_counts_)
    np.testing.assert_array_equal(new.entropy_trace_, old.entropy_trace_)
    np.testing.assert_array_equal(new.log_density_, old.log_density_)
    assert new.capped_fraction_ == old.capped_fraction_
    assert new.rate_ratio_ == old.rate_ratio_


def _dataset(name: str) -> np.ndarray:
    from mcng.experiment.magnification import sample_ramp

    rng = np.random.default_rng(7)
    if name == "ramp-1d":
        return sample_ramp(rng, 2000, 1)
    if name == "ramp-2d":
        return sample_ramp(rng, 2000, 2)
    if name == "robot-8d":
        return robot_like_data(3000, seed=3)
    if name == "ties-2d":
        # Points on a coarse grid, each many times: inputs on prototypes (distance 0),
        # duplicated initial prototypes and many exactly equal distances.
        return rng.integers(0, 5, (600, 2)) / 4.0
    raise ValueError(name)


@pytest.mark.parametrize("control", ["none", "literal", "smoothed"])
@pytest.mark.parametrize(("lambda_initial", "lambda_final"),
                         [(15.0, 0.01), (10.0, 1.0), (3.0, 0.1)])
@pytest.mark.parametrize("dataset", ["ramp-1d", "ramp-2d", "robot-8d", "ties-2d"])
def test_fit_is_bit_identical_to_the_baseline_kernel(control, lambda_initial, lambda_final,
                                                      dataset, monkeypatch):
    X = _dataset(dataset)
    d = 3.0 if dataset == "robot-8d" else float(X.shape[1])
    params = {"n_units": 30, "steps": 4000, "control": control, "entropy_checkpoints": 6,
              "lambda_initial": lambda_initial, "lambda_final": lambda_final, "random_state": 5}
    if control != "none":
        params |= {"m": 2.0 / d, "d_eff": d}
    new = _fit(X, baseline=False, monkeypatch=monkeypatch, **params)
    old = _fit(X, baseline=True, monkeypatch=monkeypatch, **params)
    _assert_same_fit(new, old)
    if control == "smoothed":  # the control really ran
        assert np.isfinite(new.log_density_).any()
    if control != "none":
        assert new.rate_ratio_ != 1.0


@pytest.mark.parametrize("control", ["none", "literal", "smoothed"])
@pytest.mark.parametrize(("n_units", "dataset"),
                         [(1, "ramp-2d"), (7, "robot-8d"), (8, "ramp-1d"), (41, "robot-8d"),
                          (60, "ramp-2d"), (60, "ties-2d")])
def test_fit_is_bit_identical_for_any_number_of_units(control, n_units, dataset, monkeypatch):
    """N = 1, N below and at the lane width, and N larger than the ranking cutoff
    ⌈46 λ⌉ + 1 for most of the schedule (λ_f = 0.01), so both ranking paths run."""
    X = _dataset(dataset)
    params = {"n_units": n_units, "steps": 3000, "control": control, "entropy_checkpoints": 3,
              "random_state": 2}
    if control != "none":
        params |= {"m": 1.0, "d_eff": 2.0}
    _assert_same_fit(_fit(X, baseline=False, monkeypatch=monkeypatch, **params),
                     _fit(X, baseline=True, monkeypatch=monkeypatch, **params))


@pytest.mark.parametrize("control", ["none", "smoothed"])
def test_fit_without_features_is_identical_too(control, monkeypatch):
    """A gas on 0 features: every distance is 0, so unit 0 wins every step."""
    X = np.zeros((50, 0))
    params = {"n_units": 9, "steps": 200, "control": control, "entropy_checkpoints": 2}
    if control != "none":
        params |= {"m": 1.0, "d_eff": 1.0}
    new = _fit(X, baseline=False, monkeypatch=monkeypatch, **params)
    _assert_same_fit(new, _fit(X, baseline=True, monkeypatch=monkeypatch, **params))
    assert new.winner_counts_[0] == 50


@pytest.mark.parametrize("mode", [0, 1, 2])
def test_kernel_state_is_bit_identical_in_segments(mode, robot):
    """The kernels themselves, trained in two segments: prototypes, the control's state,
    capped steps and log-rate sums all equal the baseline's."""
    X = np.ascontiguousarray(robot[:2000], dtype=np.float64)
    n_units, steps = 30, 5000
    init_idx, sample_idx = draw_indices(len(X), n_units, steps, 9)
    results = []
    schedule = gas_module.Schedule(steps - 1.0, 15.0, 0.01, 0.5, 0.005)
    rule = gas_module.ControlRule(mode, 2 / 3 if mode else 0.0, 3.0, 0.9, 0.05, -0.3)
    for kernel in (gas_module._train_kernel, _baseline_train):
        W = X[init_idx].copy()
        state = gas_module.ControlState.start(n_units)
        state.last_win[:] = -n_units if mode == 2 else -1
        sums = [kernel(X, sample_idx, W, t0, t1, schedule, rule, state, gas_module._NO_WEIGHTS)
                for t0, t1 in ((0, 2300), (2300, steps))]
        results.append((W, state, sums))
    (W_new, state_new, sums_new), (W_old, state_old, sums_old) = results
    assert W_new.tobytes() == W_old.tobytes()
    for a, b in zip(state_new, state_old, strict=True):
        assert a.tobytes() == b.tobytes()
    assert sums_new == sums_old


@pytest.mark.parametrize(("n_units", "dim"), [(1, 1), (5, 2), (8, 8), (30, 8), (33, 3), (60, 2)])
def test_winners_are_identical_to_the_baseline_including_ties(n_units, dim):
    rng = np.random.default_rng(100 * n_units + dim)
    W = rng.random((n_units, dim))
    if n_units > 2:
        W[n_units - 1] = W[1]  # a duplicated prototype: the lower index wins
    X = rng.random((3000, dim))
    X[:n_units] = W  # inputs on prototypes
    winners = getattr(gas_module, _WINNERS)
    for X_, W_ in ((X, W), (np.round(X * 4) / 4, np.round(W * 4) / 4)):  # grid: many ties
        new = winners(X_, W_)
        np.testing.assert_array_equal(new, gas_baseline._winners(X_, W_))
        d2 = ((X_[:, None, :] - W_[None]) ** 2).sum(axis=2)
        np.testing.assert_array_equal(new, d2.argmin(axis=1))  # argmin: the first minimum
