"""The Python examples (examples/python/) run, with few beats, and print and draw what they
say: the sweep's EF equals afsim.run's and falls with heart rate (61 -> 39 % in the paper);
Fig 4's maximum % variations are the study's."""

import os
import re
import subprocess
import sys
from pathlib import Path

import afsim
import pytest


def run_example(source_dir, name, *args):
    p = subprocess.run([sys.executable, str(source_dir / "examples" / "python" / name), *args],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return p.stdout


def assert_png(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000


def test_sweep_hr_ef(source_dir, tmp_path):
    png = tmp_path / "ef.png"
    out = run_example(source_dir, "sweep_hr_ef.py", str(png), "--hr", "50,90,130", "--beats",
                      "20", "--seed", "4")
    lines = out.strip().splitlines()
    assert lines[0] == "hr_bpm,EF_mean_pct,EF_sd_pct,beats"
    rows = [l.split(",") for l in lines[1:]]
    assert [r[0] for r in rows] == ["50", "90", "130"]
    assert all(r[3] == "20" for r in rows)
    ef = [float(r[1]) for r in rows]
    assert ef[0] > ef[1] > ef[2]
    assert ef[0] - ef[2] > 10  # percentage points, as the paper's 22
    want = afsim.run(hr=90, beats=20, seed=4).index("EF")
    assert float(rows[1][1]) == float("%.6g" % want["mean"])
    assert_png(png)


def test_fig4_from_study(source_dir, tmp_path):
    png = tmp_path / "fig4.png"
    out = run_example(source_dir, "fig4_from_study.py", "--beats", "15", "--threads", "2",
                      "--seed", "2", "--out", str(png))
    assert out.startswith("5 heart rates x 15 beats in ")
    study = afsim.study(beats=15, threads=2, seed=2).table.set_index("key")
    for key in ("SV", "EF", "SW", "RPP", "TTI_min", "PVA_min", "SW_PVA"):
        line = next(l for l in out.splitlines() if l.split()[:1] == [key])
        # key, unit (one or two words), afsim max % variation, paper max % variation
        afsim_var = float(line.split()[-2])
        assert afsim_var == pytest.approx(study.loc[key, "max_var_pct"], abs=1e-6)
    assert out.strip().endswith(f"wrote {png}")
    assert_png(png)


def header_command(path):
    """The command line of an example's header: `PYTHONPATH=... /usr/bin/python3 examples/...`
    with its continuation line, without the optional [...] arguments."""
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        text = line.lstrip("# ").strip()
        if text.startswith("PYTHONPATH="):
            while text.endswith("\\"):
                i += 1
                text = text[:-1] + " " + lines[i].lstrip("# ").strip()
            return re.sub(r"\s*\[[^\]]*\]", "", text)
    raise AssertionError(f"{path.name}: no PYTHONPATH= command in its header")


def test_the_documented_paths_are_the_builds(source_dir):
    # The build directory of `make` (Makefile: BUILD ?= build) holds the package in python/
    # and the CLI (python/CMakeLists.txt); CTest's PYTHONPATH and AFSIM_BINARY are the same.
    assert re.search(r"^BUILD \?= build$", (source_dir / "Makefile").read_text(), re.M)
    build = Path(os.environ["PYTHONPATH"].split(os.pathsep)[0])
    assert build.name == "python" and Path(os.environ["AFSIM_BINARY"]).parent == build.parent
    files = [source_dir / "README.md", source_dir / "docs" / "python.md",
             source_dir / "tests" / "python" / "conftest.py",
             *sorted((source_dir / "examples" / "python").glob("*.py"))]
    for f in files:
        text = f.read_text()
        # Placeholders (PREFIX/..., <build>/python) aside, the path is build/python.
        paths = {p for p in re.findall(r"PYTHONPATH=(\S+)", text)
                 if not p.startswith(("PREFIX/", "<build>"))}
        assert paths <= {"build/python"}, f.name
        binaries = {b for b in re.findall(r"AFSIM_BINARY=(\S+)", text)
                    if not b.startswith("<build>")}
        assert binaries <= {"build/afsim"}, f.name
        commands = r"PYTHONPATH=build/python (?:AFSIM_BINARY=\S+ )?(\S+)"
        for interpreter in re.findall(commands, text):
            assert interpreter == "/usr/bin/python3", f.name


@pytest.mark.parametrize("name, extra", [
    ("sweep_hr_ef.py", "--hr 60,120 --beats 3 --threads 1"),
    ("fig4_from_study.py", "--beats 3 --threads 1 --out fig4.png"),
])
def test_the_header_command_runs_as_written(source_dir, tmp_path, name, extra):
    # From a directory laid out as the source tree after `make` (build/, examples/), the
    # header's command line as written, with a few beats.
    build = Path(os.environ["PYTHONPATH"].split(os.pathsep)[0]).parent
    (tmp_path / "build").symlink_to(build)
    (tmp_path / "examples").symlink_to(source_dir / "examples")
    command = header_command(source_dir / "examples" / "python" / name)
    assert command.startswith(f"PYTHONPATH=build/python /usr/bin/python3 examples/python/{name}")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    p = subprocess.run(command + " " + extra, shell=True, cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert list(tmp_path.glob("*.png")), p.stdout


def test_patient_worked_case(source_dir, afsim_cli, tmp_path):
    """examples/patient/run.sh, small: the calibration meets the made-up measurements, the
    samples cross every rate, and the rate table holds each rate with its band."""
    import pandas as pd

    out = tmp_path / "patient"
    env = dict(os.environ, AFSIM=str(afsim_cli), PYTHON=sys.executable, SAMPLES="6",
               BEATS="40", RATES="60:120:2", THREADS="2")
    p = subprocess.run(["sh", str(source_dir / "examples" / "patient" / "run.sh"), str(out)],
                       capture_output=True, text=True, timeout=600, env=env)
    assert p.returncode == 0, p.stderr
    fit = pd.read_csv(out / "fit" / "fit.csv")
    assert list(fit["index"]) == ["P_sas_syst", "P_sas_dias", "V_lved", "EF"]
    # Four parameters for four targets: the fit meets each within 0.05 of its SD.
    assert (fit["residual_sd"].abs() < 0.05).all(), fit
    samples = pd.read_csv(out / "samples" / "cases.csv", comment="#")
    assert len(samples) == 12 and set(samples["hr"]) == {60.0, 120.0}
    table = pd.read_csv(out / "rate_table.csv")
    assert list(table["hr_bpm"]) == [60.0, 120.0]
    for key in ["CO", "SV", "P_sas", "P_la", "SW_PVA", "TTI_min"]:
        assert (table[f"{key}_q05"] <= table[f"{key}_q50"]).all()
        assert (table[f"{key}_q50"] <= table[f"{key}_q95"]).all()
    # The fitted heart's stroke volume falls with the rate, as the paper's does.
    assert table["SV[ml]"].iloc[0] > table["SV[ml]"].iloc[1]
    assert_png(out / "rate_table.png")
    assert (out / "fit" / "figures" / "calibration.png").exists()
