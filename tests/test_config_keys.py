import pytest

from cfddem.config.keys import ConfigError, Key, apply_overrides, resolve, schedule_key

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


NESTED = {
    "out": {"every": schedule_key({"time": 0.01}, "schedule")},
    "inlet": {"profile": Key([], "[s, m/s]", "pairs", type=list, item=Key(
        None, "", "[time, velocity]", type=list, items=(Key(None, "s", "time", lo=0.0),
                                                        Key(None, "m/s", "velocity", lo=0.0))))},
}


@pytest.mark.parametrize("user, fragment", [
    ({"out": {"every": {"time": "0.005"}}}, "out.every.time = '0.005': wrong type"),
    ({"out": {"every": {"time": [0.005]}}}, "out.every.time = [0.005]: wrong type"),
    ({"out": {"every": {"steps": 2.5}}}, "out.every.steps = 2.5: wrong type"),
    ({"out": {"every": {"time": 0.0}}}, "out.every.time = 0.0: out of range"),
    ({"out": {"every": {}}}, "0 fields, expected one; allowed: {time = "),
    ({"out": {"every": {"time": 1.0, "steps": 2}}}, "2 fields, expected one"),
    ({"out": {"every": {"dt": 1.0}}}, "unknown field 'dt'"),
    ({"inlet": {"profile": [[0.0]]}}, "inlet.profile[0] = [0.0]: 1 element(s), expected 2"),
    ({"inlet": {"profile": [[0.0, 1.0, 2.0]]}}, "3 element(s), expected 2"),
    ({"inlet": {"profile": [0.0, 1.0]}}, "inlet.profile[0] = 0.0: wrong type; allowed: a list"),
    ({"inlet": {"profile": [["a", "b"]]}}, "inlet.profile[0][0] = 'a': wrong type"),
    ({"inlet": {"profile": [[0.0, {"a": 1}]]}}, "inlet.profile[0][1] = {'a': 1}: wrong type"),
    ({"inlet": {"profile": [[True, 1.0]]}}, "inlet.profile[0][0] = True: wrong type"),
    ({"inlet": {"profile": [[-1.0, 1.0]]}}, "inlet.profile[0][0] = -1.0: out of range"),
])
def test_values_inside_lists_and_inline_tables_are_typed(user, fragment):
    with pytest.raises(ConfigError) as exc:
        resolve(user, NESTED)
    assert fragment in str(exc.value)
    (section, table), = user.items()
    assert exc.value.key == f"{section}.{next(iter(table))}"  # the key itself, no index


def test_nested_values_are_normalised():
    out = resolve({"out": {"every": {"time": 1}}, "inlet": {"profile": [[0, 1], [2, 3]]}},
                  NESTED)
    assert out["out"]["every"] == {"time": 1.0} and isinstance(out["out"]["every"]["time"],
                                                               float)
    assert out["inlet"]["profile"] == [[0.0, 1.0], [2.0, 3.0]]
