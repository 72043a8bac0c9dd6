import pytest

from cfddem.config.keys import ConfigError, Key, apply_overrides, resolve

SCHEMA = {
    "gas": {
        "mu": Key(1.8e-5, "Pa s", "viscosity", lo=0.0, lo_open=True),
        "model": Key("air", "", "preset", type=str, choices=("air", "water")),
    },
    "run": {"steps": Key(10, "-", "steps", type=int, lo=1)},
}


def test_defaults_filled():
    out = resolve({}, SCHEMA)
    assert out == {"gas": {"mu": 1.8e-5, "model": "air"}, "run": {"steps": 10}}


@pytest.mark.parametrize(
    "user, fragment",
    [
        ({"gas": {"muu": 1.0}}, "gas.muu: unknown key (did you mean 'mu'?)"),
        ({"gas": {"mu": -1.0}}, "gas.mu = -1.0: out of range; allowed: a number > 0"),
        ({"gas": {"mu": "x"}}, "gas.mu = 'x': wrong type"),
        ({"gas": {"model": "oil"}}, "allowed: one of 'air', 'water'"),
        ({"run": {"steps": 1.5}}, "run.steps = 1.5: wrong type; allowed: an integer"),
        ({"solver": {}}, "solver: unknown key"),
    ],
)
def test_bad_input_names_key_and_allowed(user, fragment):
    with pytest.raises(ConfigError) as exc:
        resolve(user, SCHEMA)
    assert fragment in str(exc.value)


def test_overrides_parse_toml_values():
    out = apply_overrides({}, ["gas.mu=2e-5", "gas.model=water", "run.steps=3"])
    assert resolve(out, SCHEMA) == {"gas": {"mu": 2e-5, "model": "water"}, "run": {"steps": 3}}
