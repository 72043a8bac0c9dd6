"""One error hierarchy (cfddem.errors): each family carries its key / location, and the run
loop turns only solver failures into 'unstable at t = ...'."""

import dataclasses

import pytest

from cfddem.bed.schema import SCHEMA
from cfddem.config import ConfigError, resolve
from cfddem.coupling.coupler import NonFiniteDrag
from cfddem.dem.flags import DEMFailure
from cfddem.errors import (
    CfddemError,
    DivergenceError,
    Interrupted,
    NumericalFailure,
    OutputError,
    SimulationStopped,
)
from cfddem.io.records import MonitorLog
from cfddem.simulation import Simulation


@dataclasses.dataclass
class _Failing(Simulation):
    """A simulation whose CFD step raises ``exc`` (no gas, DEM or coupler needed)."""

    exc: BaseException | None = None

    def advance(self):
        raise self.exc


def _run(exc):
    sim = _Failing(gas=None, dem=None, coupler=None, dt=1e-3, n_sub=1, end_time=1e-2, exc=exc)
    return sim.run(progress=False)


def test_families():
    for cls in (ConfigError, NumericalFailure, SimulationStopped, OutputError):
        assert issubclass(cls, CfddemError)
    for cls in (DEMFailure, DivergenceError, NonFiniteDrag):
        assert issubclass(cls, NumericalFailure)
    assert issubclass(ConfigError, ValueError) and issubclass(OutputError, OSError)
    assert not issubclass(Interrupted, Exception)


def test_config_error_names_its_key():
    with pytest.raises(ConfigError) as info:
        resolve({"contact": {"max_overlap": 3.0}}, SCHEMA)
    assert info.value.key == "contact.max_overlap"
    with pytest.raises(ConfigError) as info:
        resolve({"contact": {"normall": "hertz"}}, SCHEMA)
    assert info.value.key == "contact.normall"


def test_output_error_is_an_os_error_naming_the_file(tmp_path):
    p = tmp_path / "m.csv"
    MonitorLog(p, ["time"]).write({"time": 0.0})
    with pytest.raises(OSError) as info:
        MonitorLog(p, ["time"], resume_rows=5)
    assert isinstance(info.value, OutputError)
    assert info.value.filename == str(p) and str(info.value).startswith(f"{p}: has 1 rows")


def test_run_loop_stops_on_solver_failures_only():
    with pytest.raises(SimulationStopped) as info:
        _run(DEMFailure("overlap on particle 3", key="contact.max_overlap",
                        where="particle 3 at step 1"))
    assert str(info.value).startswith("unstable at t = 0 s (CFD step 0): overlap on particle 3")
    assert info.value.key == "contact.max_overlap"
    assert info.value.where == "t = 0 s, CFD step 0"
    for exc in (NotImplementedError("a missing branch"), TypeError("a bug"),
                FloatingPointError("numpy"), ValueError("a bad value")):
        with pytest.raises(type(exc), match=str(exc)):
            _run(exc)
