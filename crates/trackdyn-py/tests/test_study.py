"""trackdyn.plan, run and read against `trackdyn plan --json` and `trackdyn run`: the same
plan, the same table, resumable after Ctrl-C."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pyarrow.parquet as pq
import pytest

import trackdyn
from conftest import MODEL, REPO, SMOKE, run_cli


def test_plan_equals_the_commands(cli):
    want = json.loads(run_cli(cli, "plan", str(SMOKE), "--json", "--shard", "1/3").stdout)
    assert trackdyn.plan(SMOKE, shard="1/3") == want
    assert want["runs"] == 12


def test_run_equals_the_commands_table_and_resumes(cli, tmp_path):
    a, b = tmp_path / "cli", tmp_path / "py"
    run_cli(cli, "run", str(SMOKE), "--out", str(a), "--jobs", "2", "--quiet")
    got = trackdyn.run(SMOKE, b, jobs=2, progress=False)
    want = pq.read_table(a / "runs.parquet")
    assert got.num_rows == 12
    assert got.column_names == want.column_names
    # Row for row and bit for bit, wall times aside (pyarrow compares floats exactly).
    assert got.drop_columns(["wall_time_s"]).equals(want.drop_columns(["wall_time_s"]))
    assert trackdyn.read(b).equals(got)
    # Resuming a finished directory runs nothing and returns the same table.
    assert trackdyn.run(SMOKE, b, progress=False).drop_columns(["wall_time_s"]).equals(
        got.drop_columns(["wall_time_s"])
    )
    # The command reads the directory Python wrote.
    assert "12 ok" in run_cli(cli, "summary", str(b)).stdout + run_cli(cli, "summary", str(b)).stderr


def test_the_progress_line_counts_runs_and_time_steps(tmp_path, capsys):
    trackdyn.run(SMOKE, tmp_path / "out", jobs=2)
    line = capsys.readouterr().err.split("\r")[-1]
    # The last line, with its newline: every run and every time step of the batch.
    assert line.endswith(": 12/12 runs (0 already done), 0 failed, 100 % of the time steps\n"), repr(line)


def test_a_dict_study_reads_relative_paths_from_the_current_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)
    study = {
        "name": "dict-study",
        "model": os.path.relpath(MODEL, REPO),
        "sweep": {"grid": [{"parameter": "track.length", "values": [28.8]},
                           {"parameter": "train.speed", "values": [40.0, 60.0]}]},
    }
    t = trackdyn.run(study, tmp_path / "out", progress=False)
    assert t.column("train.speed").to_pylist() == [40.0, 60.0]
    assert not list(REPO.glob(".trackdyn-study-*")), "the temporary study file is removed"


def test_invalid_studies_raise_model_error_with_path(tmp_path):
    bad = {"name": "bad", "model": str(os.path.relpath(MODEL)),
           "sweep": {"parameter": "train.sped", "values": [1.0]}}
    with pytest.raises(trackdyn.ModelError) as e:
        trackdyn.plan(bad)
    assert "train.sped" in str(e.value)
    assert e.value.path is not None and e.value.path.startswith("sweep")


def test_ctrl_c_checkpoints_then_raises_keyboard_interrupt_and_the_next_call_resumes(tmp_path):
    out = tmp_path / "out"
    # 40 runs on one thread: several seconds, long enough to interrupt after the first ones.
    study = tmp_path / "s.json"
    study.write_text(json.dumps({
        "name": "interrupt",
        "model": os.path.relpath(MODEL, tmp_path),
        "sweep": {"grid": [{"parameter": "track.length", "values": [28.8]},
                           {"parameter": "train.speed", "range": {"start": 10.0, "stop": 205.0, "step": 5.0}}]},
    }))
    script = textwrap.dedent(f"""
        import sys, trackdyn
        try:
            trackdyn.run({str(study)!r}, {str(out)!r}, jobs=1, progress=False, checkpoint_interval=0)
        except KeyboardInterrupt as e:
            print("KeyboardInterrupt:", e)
            sys.exit(130)
        print("finished")
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    parts = out / "parts"
    deadline = time.time() + 60
    while time.time() < deadline and not (parts.is_dir() and any(parts.iterdir())):
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, (stdout, stderr)
    assert "runs are checkpointed in" in stdout
    assert not (out / "runs.parquet").exists()
    assert any(parts.iterdir())
    table = trackdyn.run(study, out, jobs=2, progress=False)
    assert table.num_rows == 40
    assert set(table.column("status").to_pylist()) == {"ok"}
