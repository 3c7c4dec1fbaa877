#!/usr/bin/env python3
"""Checks (or rewrites) the numbers that README.md, docs/*.md and examples/* quote from runs.

    scripts/check-doc-numbers.py [--afsim build/afsim] [--long] [--write] [FILE ...]

Each quoted number carries a marker naming the run that produces it, so the number cannot
drift from the code unnoticed (CTest `doc_numbers`, docs/doc-numbers.md says how to add one).
The markers are HTML comments, invisible in rendered Markdown:

    <!-- doc-run NAME: COMMAND -->       a run, defined once per file, shared by its claims
    <!-- doc-run NAME long: COMMAND -->  a long run, made only with --long (not in CTest)
    85.75<!-- = NAME PATH -->            the number just before the marker is PATH of run NAME
    <!-- doc-block NAME SOURCE [vary=REGEX] -->
                                         every line of the fenced block, table or paragraph
                                         on the next line is a line of SOURCE (a file of the
                                         run, or stdout)

COMMAND is run from the source directory with `afsim` standing for the binary (the environment
variable AFSIM is set to it too, for scripts) and `{out}` for a new directory; an afsim command
without `{out}` gets `--out {out}` appended (except `params` and `presets`). PATH is one of

    KEY, KEY.mean, KEY.sd        summary.json "indexes" (mean by default)
    FILE.csv:ROW:COLUMN          the cell of a CSV file of {out} (ROW: the first column's value)
    FILE.json#/a/b               a JSON pointer into a file of {out}
    stdout~REGEX                 the first group of REGEX in the command's standard output

A number matches when the run's value, rounded to the number of decimals printed, prints as
the quoted text (a leading + is kept). In a block, the numbers of each line are compared so,
the rest of the line must be equal, and the parts matching `vary` (wall times, paths) are free.
--write rewrites the quoted numbers from the runs instead (same precision), for a number that is
meant to move; the diff then shows what moved.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import math
import os
import re
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
DEFAULT_FILES = ["README.md", "docs/*.md", "examples/*.sh", "examples/*.toml"]
NUMBER = r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?"
RUN_RE = re.compile(r"<!-- doc-run ([\w.-]+)( long)?: (.*?) -->", re.S)
CLAIM_RE = re.compile(r"(?<![\w.])(" + NUMBER + r")<!-- = ([\w.-]+) (.*?) -->", re.S)
BLOCK_RE = re.compile(r"<!-- doc-block ([\w.-]+) (\S+)(?: vary=(.*?))? -->\n")
NO_OUT = {"params", "presets"}


class Failure(Exception):
    pass


def decimals(text: str) -> int:
    mantissa = re.split(r"[eE]", text)[0]
    return len(mantissa.split(".")[1]) if "." in mantissa else 0


def printed(value: float, like: str) -> str:
    """`value` printed as `like` is (decimals, exponent, explicit sign)."""
    if "e" in like.lower():  # compared as numbers: 1e-06 and 1.0e-6 print the same value
        s = f"{value:.{decimals(like)}e}"
        return like if float(s) == float(like) else s
    s = f"{value:.{decimals(like)}f}"
    if s.startswith("-") and float(s) == 0:
        s = s[1:]  # -0.0 prints as 0.0
    if like.startswith("+") and not s.startswith("-"):
        s = "+" + s
    return s


class Run:
    def __init__(self, name: str, command: str, long: bool, where: str):
        self.name, self.command, self.long, self.where = name, command, long, where
        self.out: Path | None = None
        self.stdout = ""
        self.error: str | None = None

    def execute(self, afsim: str, tmp: Path) -> None:
        self.out = tmp / self.name
        words = shlex.split(self.command)
        if words[0] == "afsim" and "{out}" not in self.command and words[1] not in NO_OUT:
            words += ["--out", "{out}"]
        words = [w.replace("{out}", str(self.out)) for w in words]
        env = dict(os.environ, AFSIM=afsim)
        # Leading VAR=value words are the command's environment, as in a shell.
        while words and re.fullmatch(r"[A-Z_][A-Z0-9_]*=.*", words[0]):
            k, v = words.pop(0).split("=", 1)
            env[k] = v
        if words[0] == "afsim":
            words[0] = afsim
        p = subprocess.run(words, cwd=SOURCE, env=env, capture_output=True, text=True)
        self.stdout = p.stdout
        if p.returncode != 0:
            self.error = (f"{self.where}: run {self.name} ({self.command}) exited "
                          f"{p.returncode}: {p.stderr.strip()[-2000:]}")

    def source_text(self, source: str) -> str:
        if source == "stdout":
            return self.stdout
        return (self.out / source).read_text()

    def value(self, path: str) -> float:
        if path.startswith("stdout~"):
            m = re.search(path[len("stdout~"):], self.stdout, re.M)
            if not m:
                raise Failure(f"no match of /{path[7:]}/ in the output of run {self.name}")
            return float(m.group(1))
        if "#" in path:
            file, pointer = path.split("#", 1)
            node = json.loads((self.out / file).read_text())
            for part in pointer.strip("/").split("/"):
                node = node[int(part)] if isinstance(node, list) else node[part]
            return float(node)
        if path.count(":") == 2:
            file, row, column = path.split(":")
            lines = [l for l in (self.out / file).read_text().splitlines() if not l.startswith("#")]
            for r in csv.DictReader(lines):
                first = next(iter(r.values()))
                if first == row or (re.fullmatch(NUMBER, row) and re.fullmatch(NUMBER, first)
                                    and float(first) == float(row)):
                    return float(r[column])
            raise Failure(f"no row {row} in {file} of run {self.name}")
        key, _, stat = path.partition(".")
        summary = json.loads((self.out / "summary.json").read_text())
        return float(summary["indexes"][key][stat or "mean"])


def block_lines(text: str, start: int, prefix: str = "") -> tuple[int, int]:
    """The span [begin, end) of the fenced block, table or paragraph starting at `start`; in a
    script's comment (`prefix` "# ", the marker's own) the paragraph of prefixed lines."""
    rest = text[start:]
    if rest.startswith("```"):
        first = rest.index("\n") + 1
        end = rest.index("\n```", first - 1)
        return start + first, start + end + 1
    # A table, or else a paragraph: the lines up to the first blank one.
    table = rest.startswith("|")
    end = 0
    for line in rest.splitlines(keepends=True):
        body = line[len(prefix):] if line.startswith(prefix) else None
        if body is None and line.rstrip() == prefix.rstrip() and prefix:
            break  # "#": a blank comment line
        if body is None or (table and not body.startswith("|")) or not body.strip():
            break
        end += len(line)
    if end == 0:
        raise Failure("doc-block marker not followed by a fenced block, a table or a paragraph")
    return start, start + end


def line_pattern(line: str, vary: str | None) -> tuple[re.Pattern, list[str]]:
    """A regex matching `line` with its numbers as groups (and the `vary` parts free)."""
    pieces, numbers, pos = [], [], 0
    free = [(m.start(), m.end()) for m in re.finditer(vary, line)] if vary else []
    tokens = sorted([(m.start(), m.end(), "n", m.group(0))
                     for m in re.finditer(r"(?<![\w.])" + NUMBER + r"(?![\w]|\.\d)", line)
                     if not any(a <= m.start() < b for a, b in free)]
                    + [(a, b, "v", "") for a, b in free])
    for a, b, kind, text in tokens:
        pieces.append(re.escape(line[pos:a]))
        if kind == "n":
            pieces.append("(" + NUMBER + ")")
            numbers.append(text)
        else:
            pieces.append(".*?")
        pos = b
    pieces.append(re.escape(line[pos:]))
    return re.compile("".join(pieces)), numbers


def check_block(run: Run, source: str, vary: str | None, block: str) -> tuple[list[str], str]:
    """Problems of one block, and the block rewritten from the run."""
    out_lines = run.source_text(source).splitlines()
    problems, rewritten = [], []
    for line in block.splitlines():
        pattern, numbers = line_pattern(line, vary)
        candidates = [m for m in map(pattern.fullmatch, out_lines) if m]
        exact = [m for m in candidates
                 if all(printed(float(g), q) == q for g, q in zip(m.groups(), numbers))]
        if exact:
            rewritten.append(line)
            continue
        if not candidates:
            problems.append(f"no line of {source} of run {run.name} is like: {line}")
            rewritten.append(line)
            continue
        # The run's line nearest the doc's (fewest numbers that differ, then the smallest
        # relative differences): with a varying column every row of a table is a candidate.
        def distance(c):
            diffs = [abs(float(g) - float(q)) / max(abs(float(q)), 1e-300)
                     for g, q in zip(c.groups(), numbers)]
            return (sum(printed(float(g), q) != q for g, q in zip(c.groups(), numbers)), sum(diffs))
        m = min(candidates, key=distance)
        problems.append(f"{source} of run {run.name} prints: {m.group(0)}\n    the doc has: {line}")
        # Rebuild the line with the run's numbers at the doc's precision.
        out, last = [], 0
        for i, q in enumerate(numbers, start=1):
            at = _nth_number_span(line, vary, i - 1)
            out.append(line[last:at[0]] + printed(float(m.group(i)), q))
            last = at[1]
        rewritten.append("".join(out) + line[last:])
    return problems, "\n".join(rewritten) + ("\n" if block.endswith("\n") else "")


def _nth_number_span(line: str, vary: str | None, n: int) -> tuple[int, int]:
    free = [(m.start(), m.end()) for m in re.finditer(vary, line)] if vary else []
    spans = [(m.start(), m.end())
             for m in re.finditer(r"(?<![\w.])" + NUMBER + r"(?![\w]|\.\d)", line)
             if not any(a <= m.start() < b for a, b in free)]
    return spans[n]


def fenced_spans(text: str) -> list[tuple[int, int]]:
    """The [start, end) spans of fenced code blocks (``` or ~~~): markers there are examples."""
    spans, pos, opened = [], 0, None
    for line in text.splitlines(keepends=True):
        fence = line.lstrip()[:3]
        if fence in ("```", "~~~"):
            if opened is None:
                opened = (pos, fence)
            elif fence == opened[1]:
                spans.append((opened[0], pos + len(line)))
                opened = None
        pos += len(line)
    return spans


def collect_files(args_files: list[str]) -> list[Path]:
    files = []
    for pattern in args_files or DEFAULT_FILES:
        files += sorted(SOURCE.glob(pattern)) if any(c in pattern for c in "*?") \
            else [SOURCE / pattern]
    return files


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", help="files relative to the source directory "
                    "(default: README.md docs/*.md examples/*.sh examples/*.toml)")
    ap.add_argument("--afsim", default=str(SOURCE / "build" / "afsim"), help="the afsim binary")
    ap.add_argument("--long", action="store_true", help="also the long runs")
    ap.add_argument("--write", action="store_true", help="rewrite the numbers from the runs")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time")
    args = ap.parse_args()

    texts = {f: f.read_text() for f in collect_files(args.files)}
    runs: dict[tuple[Path, str], Run] = {}
    def live(text: str, matches):
        spans = fenced_spans(text)
        return [m for m in matches if not any(a <= m.start() < b for a, b in spans)]

    for f, text in texts.items():
        for m in live(text, RUN_RE.finditer(text)):
            rel = f.relative_to(SOURCE)
            line = text.count("\n", 0, m.start()) + 1
            runs[(f, m.group(1))] = Run(m.group(1), " ".join(m.group(3).split()),
                                        bool(m.group(2)), f"{rel}:{line}")
    wanted = [r for r in runs.values() if args.long or not r.long]
    problems: list[str] = []
    checked = skipped = 0
    with tempfile.TemporaryDirectory(prefix="afsim-doc-numbers-") as tmp:
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            list(pool.map(lambda r: r.execute(args.afsim, Path(tmp)), wanted))
        problems += [r.error for r in wanted if r.error]
        for f, text in texts.items():
            rel = f.relative_to(SOURCE)
            new_text = text

            def where(pos: int) -> str:
                return f"{rel}:{text.count(chr(10), 0, pos) + 1}"

            def run_of(name: str, pos: int) -> Run | None:
                run = runs.get((f, name))
                if run is None:
                    raise Failure(f"{where(pos)}: no doc-run {name} in {rel}")
                return run if run in wanted and not run.error else None

            edits = []  # (start, end, replacement)
            for m in live(text, CLAIM_RE.finditer(text)):
                try:
                    run = run_of(m.group(2), m.start())
                    if run is None:
                        skipped += 1
                        continue
                    quoted = m.group(1)
                    value = run.value(m.group(3).strip())
                    if not math.isfinite(value):
                        raise Failure(f"PATH {m.group(3)} of run {m.group(2)} is {value}")
                    checked += 1
                    now = printed(value, quoted)
                    if now != quoted:
                        problems.append(f"{where(m.start())}: quotes {quoted}, run {m.group(2)} "
                                        f"gives {now} ({m.group(3).strip()} = {value!r})")
                        edits.append((m.start(1), m.end(1), now))
                except (Failure, KeyError, OSError, ValueError) as e:
                    problems.append(f"{where(m.start())}: {e}")
            for m in live(text, BLOCK_RE.finditer(text)):
                try:
                    run = run_of(m.group(1), m.start())
                    if run is None:
                        skipped += 1
                        continue
                    prefix = text[text.rfind("\n", 0, m.start()) + 1:m.start()]
                    a, b = block_lines(text, m.end(), prefix)
                    body = "".join(l[len(prefix):] for l in text[a:b].splitlines(keepends=True))
                    found, rewritten = check_block(run, m.group(2), m.group(3), body)
                    rewritten = "".join(prefix + l for l in rewritten.splitlines(keepends=True))
                    checked += 1
                    problems += [f"{where(m.start())}: {p}" for p in found]
                    if found:
                        edits.append((a, b, rewritten))
                except (Failure, OSError, ValueError) as e:
                    problems.append(f"{where(m.start())}: {e}")
            for a, b, s in sorted(edits, reverse=True):
                new_text = new_text[:a] + s + new_text[b:]
            if args.write and new_text != text:
                f.write_text(new_text)
                print(f"rewrote {rel}")
    for p in problems:
        print(p, file=sys.stderr)
    print(f"doc numbers: {checked} claims checked against {len(wanted)} runs, {skipped} of long "
          f"runs skipped, {len(problems)} problems", file=sys.stderr)
    return 1 if problems and not args.write else 0


if __name__ == "__main__":
    sys.exit(main())
