"""The ``dmfcflow`` command line and the validation rule's script."""

from __future__ import annotations

import json
import logging
import runpy
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from dmfcflow.cli import SUBCOMMANDS, build_parser, main
from dmfcflow.data.rawdata import RAW_FILES

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "workflow" / "scripts" / "validate_raw.py"


def test_help_lists_subcommands(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: dmfcflow")
    for command in SUBCOMMANDS:
        assert command.name in out
    assert {c.name for c in SUBCOMMANDS} >= {"validate", "parameters"}


def test_missing_subcommand_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as info:
        main([])
    assert info.value.code == 2
    assert "COMMAND" in capsys.readouterr().err


def test_console_script_is_installed():
    exe = shutil.which("dmfcflow")
    if exe is None:
        pytest.skip("dmfcflow console script not on PATH (package not pip-installed)")
    done = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0
    assert "validate" in done.stdout


def test_validate_valid_folder(raw_fixture_dir, capsys):
    assert main(["validate", str(raw_fixture_dir)]) == 0
    out = capsys.readouterr().out
    assert f"raw data in {raw_fixture_dir} is valid" in out
    assert "runs: 9 (4 design, 2 degradation, 1 validation, 2 reference)" in out
    assert "polarization: 54 points, 6-6 per run" in out


def test_validate_writes_json_summary_when_valid(raw_fixture_dir, tmp_path, capsys):
    target = tmp_path / "out" / "summary.json"
    assert main(["validate", "--quiet", "--json", str(target), str(raw_fixture_dir)]) == 0
    assert capsys.readouterr().out == ""
    summary = json.loads(target.read_text())
    assert summary["valid"] is True
    assert summary["runs"]["per_purpose"]["design"] == 4
    assert set(summary["files"]) == set(RAW_FILES)


def test_validate_invalid_folder_exits_non_zero_and_writes_nothing(raw_dir, raw_edit, capsys):
    raw_edit.set("polarization.csv", 6, "j_A_cm2", "40")
    raw_edit.set("runs.csv", 9, "purpose", "trial")
    target = raw_dir.parent / "summary.json"
    before = sorted(p.name for p in raw_dir.parent.rglob("*"))
    assert main(["validate", "--json", str(target), str(raw_dir)]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err
    assert err.startswith(f"dmfcflow validate: invalid raw data in {raw_dir}: 2 problems")
    assert "polarization.csv line 6, column j_A_cm2" in err and "mA/cm2" in err
    assert "runs.csv line 9, column purpose: purpose 'trial'" in err
    assert not target.exists()
    assert sorted(p.name for p in raw_dir.parent.rglob("*")) == before


def test_validate_missing_folder(tmp_path, capsys):
    assert main(["validate", str(tmp_path / "absent")]) == 1
    assert "not a directory" in capsys.readouterr().err


def test_parameters_lists_and_prints_sets(capsys):
    assert main(["parameters"]) == 0
    assert capsys.readouterr().out.startswith("yang_printed\t")
    assert main(["parameters", "yang_printed"]) == 0
    rows = dict(line.split("\t")[:2] for line in capsys.readouterr().out.splitlines()[2:])
    assert float(rows["k15"]) == pytest.approx(5.34657e7, rel=1e-12)
    assert float(rows["V_th_V"]) == pytest.approx(1.21)
    assert len(rows) == 1 + 1 + 24  # header row, V_th_V, k1..k24


def test_parameters_unknown_set(capsys):
    assert main(["parameters", "no_such_set"]) == 1
    assert "no parameter set 'no_such_set'" in capsys.readouterr().err


def test_parser_subcommands_have_handlers():
    parser = build_parser()
    args = parser.parse_args(["validate", "x"])
    assert args.handler is not None and args.raw_dir == "x"


# --- the workflow script (rule validate_raw_data) ------------------------------------


@pytest.fixture
def restore_logging():
    root = logging.getLogger()
    handlers, level = root.handlers[:], root.level
    yield
    root.handlers[:] = handlers
    root.setLevel(level)


def _run_script(raw_dir: Path, tmp_path: Path):
    output = tmp_path / "results" / "validated" / "raw_data.json"
    log = tmp_path / "logs" / "validate" / "validate_raw_data.log"
    log.parent.mkdir(parents=True)
    fake = SimpleNamespace(
        input=[str(raw_dir / name) for name in RAW_FILES],
        output=[str(output)],
        params=SimpleNamespace(raw_dir=str(raw_dir)),
        log=[str(log)],
    )
    runpy.run_path(str(SCRIPT), init_globals={"snakemake": fake})
    return output, log


def test_script_writes_summary(raw_dir, tmp_path, restore_logging):
    output, log = _run_script(raw_dir, tmp_path)
    summary = json.loads(output.read_text())
    assert summary["polarization"]["points_per_run"]["R2"] == 6
    assert summary["raw_dir"] == str(raw_dir)
    assert "is valid" in log.read_text()
    first = output.read_bytes()
    output.unlink()
    _run_script(raw_dir, tmp_path / "again")
    assert (tmp_path / "again" / "results/validated/raw_data.json").read_bytes() == first


def test_script_fails_cleanly_and_writes_nothing(raw_dir, raw_edit, tmp_path, restore_logging):
    raw_edit.remove("steps.csv")
    with pytest.raises(SystemExit) as info:
        _run_script(raw_dir, tmp_path)
    assert info.value.code == 1
    output = tmp_path / "results" / "validated" / "raw_data.json"
    assert not output.parent.exists()
    assert (
        "steps.csv: file not found"
        in (tmp_path / "logs/validate/validate_raw_data.log").read_text()
    )


def test_module_entry_runs_in_a_fresh_interpreter(raw_fixture_dir):
    # `python -m dmfcflow.cli` works as well as the console script
    done = subprocess.run(
        [sys.executable, "-m", "dmfcflow.cli", "validate", "-q", str(raw_fixture_dir)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""
