import numpy as np
import pytest

from railvib import track


def test_velocity_spectrum_is_the_derivative_of_the_displacement_spectrum(p):
    f = np.array([0.1, 1.0, 10.0])
    np.testing.assert_allclose(track.velocity_psd(f, p),
                               (2 * np.pi * f) ** 2 * track.displacement_psd(f, p))
    # Flat level (3.9): (2 pi)^2 Omega v.
    np.testing.assert_allclose(track.velocity_psd(f, p),
                               4 * np.pi ** 2 * 2.5e-7 * 55.0)


def test_fourth_order_spectrum_rolls_off_below_the_simple_one(p):
    fs = np.array([0.01, 0.1, 1.0])
    full = track.spatial_psd(fs, p.track_roughness, full=True)
    simple = track.spatial_psd(fs, p.track_roughness)
    assert np.all(full < simple)
    assert full[0] / simple[0] > 0.9        # same at long wavelengths
    assert full[-1] / simple[-1] < 0.05     # much lower at short ones


def test_white_noise_intensity_is_half_the_one_sided_level(p):
    assert track.white_noise_intensity(p) == pytest.approx(
        track.velocity_psd(1.0, p) / 2)


def test_random_track_has_the_intensity_and_the_delay(p):
    dt = 1e-3
    t, front, rear, used = track.random_track(p, 200.0, dt, seed=3)
    assert t.shape == front.shape == rear.shape == (200_000,)
    shift = int(round(p.delay / dt))
    assert used == pytest.approx(shift * dt)
    np.testing.assert_array_equal(rear[shift:], front[:-shift])
    # Sample variance q/dt within 1 % (2e5 samples: standard error 0.3 %).
    assert np.var(front) * dt == pytest.approx(track.white_noise_intensity(p), rel=0.01)
    # Seeded: the same seed gives the same track, another seed another.
    np.testing.assert_array_equal(track.random_track(p, 10.0, dt, seed=3)[1],
                                  track.random_track(p, 10.0, dt, seed=3)[1])
    assert not np.array_equal(track.random_track(p, 10.0, dt, seed=4)[1],
                              track.random_track(p, 10.0, dt, seed=3)[1])


def test_pulse_reaches_the_rear_after_the_delay(p):
    t = np.arange(0, 2, 1e-3)
    front, rear = track.pulse_input(p, t)
    assert front.sum() * 1e-3 == pytest.approx(0.3, abs=2e-3)
    assert t[np.argmax(rear > 0)] == pytest.approx(p.delay, abs=1e-3)


def test_bad_arguments_raise(p):
    with pytest.raises(ValueError):
        track.spatial_psd([0.0, 1.0], 1e-7)
    with pytest.raises(ValueError):
        track.random_track(p, -1.0, 1e-3)
