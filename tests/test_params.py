from dataclasses import replace

import pytest

import dataclasses

from railvib.params import (Range, VehicleParams, describe, out_of_range, physical_range,
                           thesis_defaults)


def test_defaults_carry_appendix_a(p):
    assert p.body_mass == 38000.0
    assert p.secondary_stiffness == 1.016e6
    assert p.speed == pytest.approx(55.0)            # 198 km/h
    assert p.track_roughness == 2.5e-7
    # Two axles lumped per bogie wheelset.
    assert p.primary_stiffness == pytest.approx(2 * 4.935e6)
    # Geometry: body centre at mid-length of the 27 m body, bogies 19 m apart.
    assert p.body_length == 27.0
    assert (p.front_position, p.rear_position) == (4.0, 23.0)
    assert p.centre_position == p.body_length / 2
    assert p.delay == pytest.approx(19 / 55)


def test_replace_gives_a_checked_variant(p):
    q = replace(p, speed=30.0)
    assert q.speed == 30.0 and p.speed == pytest.approx(55.0)
    assert q.delay == pytest.approx(19 / 30)


@pytest.mark.parametrize("field, value", [
    ("body_mass", -1.0), ("bogie_mass", 0.0), ("secondary_stiffness", -5.0),
    ("speed", 0.0), ("track_roughness", -1e-7), ("reservoir_damping", float("nan")),
    ("secondary_area_stiffness", -1.0), ("bending_damping", 1.5),
    ("axles_per_bogie", 0)])
def test_invalid_values_raise_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        VehicleParams(**{field: value})


def test_bogie_spacing_longer_than_body_raises():
    with pytest.raises(ValueError, match="bogie_spacing"):
        replace(thesis_defaults(), bogie_spacing=30.0)


def test_every_field_documents_unit_and_source(p):
    rows = describe(p)
    assert rows and all(r["unit"] and r["source"] for r in rows)


def test_every_field_has_a_physical_range_holding_the_thesis_value(p):
    for f in dataclasses.fields(p):
        r = physical_range(f.name)
        assert isinstance(r, Range) and r.reason and r.low < r.high, f.name
        assert r.contains(getattr(p, f.name)), f.name
    assert out_of_range(p) == []
    with pytest.raises(KeyError):
        physical_range("mass")


def test_out_of_range_names_the_field_its_range_and_reason(p):
    q = replace(p, speed=1e6, body_mass=5e5)
    bad = dict(out_of_range(q))
    assert list(bad) == ["body_mass", "speed"]            # field order
    assert bad["speed"].startswith("speed = 1000000.0 m/s is outside 2.778-138.9 m/s (")
    assert "10-500 km/h" in bad["speed"]
    assert "is outside 10000-100000 kg" in bad["body_mass"]
    # the constructor keeps accepting it: the range is for what users type
    assert q.speed == 1e6
    roughness = physical_range("track_roughness")
    assert roughness.low_open and not roughness.contains(0.0) and roughness.contains(1e-5)
    assert not physical_range("speed").contains(float("nan"))
