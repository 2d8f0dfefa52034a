"""trackdyn.simulate against `trackdyn simulate`: the same results bit for bit, histories of
the right length and units, errors with their field path."""

import json
import threading
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

import trackdyn
from conftest import FAST, MODEL, cli_simulate, run_cli


def without_wall(r: dict) -> dict:
    r = dict(r)
    assert isinstance(r.pop("wall_time_s"), float)
    return r


def test_results_equal_the_commands_bit_for_bit(cli):
    want = cli_simulate(cli, MODEL, FAST)
    got = trackdyn.simulate(MODEL, set=FAST)
    assert list(got) == list(want), "the same keys in the same order"
    assert without_wall(got) == without_wall(want)
    # As JSON text too: every float formats to the same shortest digits.
    assert json.dumps(without_wall(got)) == json.dumps(without_wall(want))
    assert got["parameters"] == {"track.length": 28.8, "train.speed": 50}


def test_a_dict_model_and_dict_overrides_give_the_same_run(cli):
    want = cli_simulate(cli, MODEL, FAST)
    model = json.loads(MODEL.read_text())
    got = trackdyn.simulate(model, set={"track.length": 28.8, "train.speed": 50})
    assert without_wall(got) == without_wall(want)


def test_history_equals_the_commands_file_with_length_and_units(cli, tmp_path):
    h_file = tmp_path / "h.parquet"
    dt = 2e-4
    sets = FAST + [f"solver.time_step={dt}"]
    cli_simulate(cli, MODEL, sets, "--history", str(h_file))
    table = pq.read_table(h_file)
    r = trackdyn.simulate(MODEL, set=sets, history=True)
    h = r.pop("history")
    assert list(h) == table.column_names
    for name in table.column_names:
        np.testing.assert_array_equal(h[name], table.column(name).to_numpy(), err_msg=name)
        assert h[name].dtype == np.float64
        unit = table.schema.field(name).metadata[b"unit"].decode()
        assert h.units[name] == unit, name
    # Units from the names' suffixes, as the output naming rule says.
    suffix_unit = {"_s": "s", "_m": "m", "_n": "N", "_m_s2": "m/s^2", "_rad_s2": "rad/s^2"}
    for name, unit in h.units.items():
        suffix = max((s for s in suffix_unit if name.endswith(s)), key=len)
        assert unit == suffix_unit[suffix], name
    # The length: one sample per step of the given dt from t = 0, and the front of the train
    # moving at the given speed (50 m/s) in that time. Tolerances: round-off of t = n·dt.
    t = h["time_s"]
    assert t[0] == 0.0
    np.testing.assert_allclose(np.diff(t), dt, rtol=1e-9)
    assert len(t) == round(t[-1] / dt) + 1
    x = h["front_position_m"]
    np.testing.assert_allclose(x - x[0], 50.0 * t, rtol=1e-9, atol=1e-9)
    assert all(len(v) == len(t) for v in h.values())


def test_invalid_values_raise_model_error_with_path_and_the_commands_message(cli):
    with pytest.raises(trackdyn.ModelError) as e:
        trackdyn.simulate(MODEL, set=FAST + ["track.pads.stiffness=-1"])
    err = e.value
    assert isinstance(err, ValueError)
    assert err.path == "track.pads.stiffness"
    assert err.value == "-1"
    assert "> 0" in err.constraint
    assert err.errors[0]["path"] == "track.pads.stiffness"
    assert err.file == str(MODEL)
    p = run_cli(cli, "simulate", str(MODEL), "--set", "track.pads.stiffness=-1", check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {err}"


def test_format_errors_unknown_paths_and_missing_files():
    with pytest.raises(trackdyn.ModelError) as e:
        trackdyn.simulate({"track": {"length": "long"}, "train": {"speed": 40.0}})
    assert e.value.path == "track.length" and e.value.file is None
    with pytest.raises(trackdyn.ModelError) as e:
        trackdyn.simulate(MODEL, set={"train.sped": 40})
    assert e.value.path == "train.sped"
    assert "train.speed" in str(e.value), "the nearest valid path is suggested"
    with pytest.raises(FileNotFoundError) as e:
        trackdyn.simulate("no/such/model.json")
    assert e.value.filename == "no/such/model.json"


def test_the_gil_is_released_while_the_run_steps():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        t0 = time.perf_counter()
        trackdyn.simulate(MODEL, set=["train.speed=50"])
        t1 = time.perf_counter()
    finally:
        stop.set()
        t.join()
    during = [x for x in ticks if t0 < x < t1]
    # With the GIL held for the whole run, the counting thread could not tick at all; released,
    # it ticks about every millisecond. A tenth of that rate leaves room for a loaded machine.
    assert len(during) > 0.1 * (t1 - t0) / 0.001, (len(during), t1 - t0)


def test_schema_and_version():
    s = trackdyn.schema()
    m = trackdyn.schema(model=True)
    assert "sweep" in s["properties"] and "track" in m["properties"]
    assert trackdyn.__version__.startswith("0.")
    if trackdyn.__commit__:
        assert trackdyn.__version__.endswith("+g" + trackdyn.__commit__[:12])
    assert "ModelError" in (trackdyn.__doc__ or "") and trackdyn.simulate.__doc__
