"""Reproduction of the thesis's chapter-4 numbers (and the passive rows of
Table 6.1), with the values typed in from the thesis."""

import pytest

from railvib import assess

# Table 4.1 (section 4.6), columns Left, Centre, Right (%g), Left, Right (mm).
TABLE_4_1 = {
    False: ([2.66, 1.66, 3.41, 7.78, 11.00], [2, 2, 2, 2, 2]),
    True: ([3.04, 3.04, 3.75, 7.8, 11.35], [2, 2, 2, 1, 2]),
}
# Table 6.1 passive rows, in the order the values really have (left, centre,
# right; errata E3).
TABLE_6_1_PASSIVE = {
    False: ([2.68, 1.66, 3.41, 7.81, 11.34], [2, 2, 2, 2, 2]),
    True: ([3.04, 3.04, 3.75, 7.8, 11.35], [2, 2, 2, 1, 2]),
}
ORDER = ["acc_L", "acc_C", "acc_R", "defl_L", "defl_R"]


def within_specified(reproduced, thesis, decimals):
    return abs(reproduced - thesis) <= max(0.02 * abs(thesis), 10.0 ** -decimals)


@pytest.mark.parametrize("is_flexible", [False, True])
def test_table_4_1(p, is_flexible, request):
    sys = request.getfixturevalue("flexible" if is_flexible else "rigid")
    shown = assess.to_display(assess.rms(sys, p))
    values, decimals = TABLE_4_1[is_flexible]
    for name, thesis, d in zip(ORDER, values, decimals):
        if not is_flexible and name == "defl_R":
            # Erratum E2: Table 4.1 prints 11.00 mm where Table 6.1 prints
            # 11.34 mm for the same passive rigid vehicle; we reproduce 11.34.
            assert not within_specified(shown[name], thesis, d)
            assert within_specified(shown[name], 11.34, 2)
            continue
        assert within_specified(shown[name], thesis, d), (name, shown[name], thesis)


@pytest.mark.parametrize("is_flexible", [False, True])
def test_table_6_1_passive_rows(p, is_flexible, request):
    sys = request.getfixturevalue("flexible" if is_flexible else "rigid")
    shown = assess.to_display(assess.rms(sys, p))
    values, decimals = TABLE_6_1_PASSIVE[is_flexible]
    for name, thesis, d in zip(ORDER, values, decimals):
        assert within_specified(shown[name], thesis, d), (name, shown[name], thesis)


def test_the_thesis_white_noise_intensity_would_not_reproduce_the_tables(p, rigid):
    # Erratum E1: with q = (2 pi)^2 Omega v, as (3.16) prints, every RMS is
    # sqrt(2) too large.
    shown = assess.to_display(assess.rms(rigid, p))
    assert shown["acc_C"] * 2 ** 0.5 > 1.66 * 1.3
