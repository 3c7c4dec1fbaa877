"""The fuzz corpora fed through the Python config path (issue 22, item 6): every input of
fuzz/corpus/config/ as `set` text (the TOML of --set; a config file's top-level `base = "NAME"`
also as preset=NAME with the rest as `set`) and every input of fuzz/corpus/calibration_file/
as a calibration file (an accepted one is stopped 2 s into its fit). Each either loads or
raises afsim.ConfigError (a ValueError) with a one-line message, or TypeError; none crashes the
interpreter, raises another exception or hangs; a refused calibration file's message is the
one `afsim calibrate FILE` prints.

The inputs run in a child interpreter, which prints each input's name before it runs it, so a
crash (a signal) names the input that caused it.
"""

import os
import subprocess
import sys
import textwrap

import pytest

import afsim
from conftest import SOURCE_DIR, cli_error

CORPUS = SOURCE_DIR / "fuzz" / "corpus"

CHILD = textwrap.dedent(
    r"""
    import re, signal, sys, warnings
    from pathlib import Path
    import afsim

    warnings.simplefilter("ignore")  # a calibration's UserWarnings are not what is tested
    BASE = re.compile(r'^base\s*=\s*"([^"\\]*)"\s*$', re.M)
    counts = {"accepted": 0, "refused": 0, "type": 0}

    def attempt(name, call):
        print("input", name, flush=True)
        try:
            call()
        except afsim.ConfigError as e:
            assert isinstance(e, ValueError)
            message = str(e)
            if not message or "\n" in message or "\r" in message:
                print("BAD MESSAGE", name, repr(message), flush=True)
                sys.exit(3)
            counts["refused"] += 1
            print("refused", name, "\t" + message, flush=True)
            return
        except TypeError:
            counts["type"] += 1
            return
        except BaseException as e:
            print("UNEXPECTED", name, type(e).__name__, repr(str(e))[:300], flush=True)
            sys.exit(4)
        counts["accepted"] += 1

    def config_calls(path):
        text = path.read_bytes().decode("utf-8", errors="replace")
        lines = text.split("\n")
        if "--set" in [l.rstrip("\r") for l in lines]:
            i = [l.rstrip("\r") for l in lines].index("--set")
            config, overrides = "\n".join(lines[:i]), [l for l in lines[i + 1:] if l]
        else:
            config, overrides = text, []
        yield path.name, lambda: afsim.params(set=[config, *overrides])
        m = BASE.search(config)
        if m:
            rest = config[:m.start()] + config[m.end():]
            yield (path.name + " (base as preset)",
                   lambda: afsim.params(preset=m.group(1), set=[rest, *overrides]))

    for path in sorted(Path(sys.argv[1]).iterdir()):
        for name, call in config_calls(path):
            attempt("config/" + name, call)
    config_counts = dict(counts)
    for k in counts:
        counts[k] = 0
    class FitRunning(Exception):  # raised by the timer in a calibration past its file
        pass

    def on_timer(*_):
        raise FitRunning()

    signal.signal(signal.SIGALRM, on_timer)

    def calibrate(path):
        # An accepted file goes on to its fit (the bench's takes minutes): the timer stops it
        # after 2 s as Ctrl-C would, through the pending Python exception.
        signal.setitimer(signal.ITIMER_REAL, 2.0)
        try:
            afsim.calibrate(str(path), starts=1, threads=1)
        except FitRunning:
            pass
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)

    for path in sorted(Path(sys.argv[2]).iterdir()):
        attempt("calibration_file/" + path.name, lambda: calibrate(path))
    print("config", config_counts, flush=True)
    print("calibration_file", counts, flush=True)
    print("done", flush=True)
    """
)


def test_every_corpus_input_loads_or_raises_a_value_error_and_never_crashes(afsim_cli, tmp_path):
    config, calibration = CORPUS / "config", CORPUS / "calibration_file"
    assert len(list(config.iterdir())) >= 20 and len(list(calibration.iterdir())) >= 10
    # The child imports this afsim (PYTHONPATH may be relative to the working directory).
    env = dict(os.environ)
    package_dir = str(os.path.dirname(os.path.dirname(os.path.abspath(afsim.__file__))))
    env["PYTHONPATH"] = os.pathsep.join([package_dir, env.get("PYTHONPATH", "")])
    # The child's working directory is empty: a relative rhythm.rr_file or base file is missing.
    try:
        p = subprocess.run([sys.executable, "-c", CHILD, str(config), str(calibration)],
                           capture_output=True, text=True, timeout=900, cwd=tmp_path,
                           env=env)
    except subprocess.TimeoutExpired as e:
        last = [l for l in (e.stdout or b"").decode().splitlines() if l.startswith("input ")]
        pytest.fail(f"hang: no result within 900 s, last input: {last[-1:] or 'none'}")
    out = p.stdout.splitlines()
    last = [l for l in out if l.startswith("input ")]
    assert p.returncode == 0, (f"exit {p.returncode} (negative: killed by a signal) at "
                               f"{last[-1:]}:\n{p.stdout[-2000:]}\n{p.stderr[-3000:]}")
    assert out[-1] == "done", p.stdout[-2000:]
    summary = {l.split(" ", 1)[0]: eval(l.split(" ", 1)[1]) for l in out[-3:-1]}
    print(summary)
    # The corpora hold both kinds: accepted inputs and refused ones (their seeds bad-*).
    for corpus in ("config", "calibration_file"):
        assert summary[corpus]["accepted"] > 0 and summary[corpus]["refused"] > 0, summary
    # A refused calibration file: the message `afsim calibrate FILE` prints, word for word.
    refused = [l.split(" ", 1)[1].split(" \t", 1) for l in out if l.startswith("refused ")]
    files = [(n.split("/", 1)[1], m) for n, m in refused if n.startswith("calibration_file/")]
    assert len(files) == summary["calibration_file"]["refused"]
    for name, message in files:
        expected = cli_error(afsim_cli, "calibrate", str(calibration / name), "--out",
                             str(tmp_path / "out"))
        assert message == expected, name
