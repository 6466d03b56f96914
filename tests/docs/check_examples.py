"""Runs every documented example through the reader it documents (issue 15, item 5).

usage: check_examples.py FLIGHTID SOURCE_DIR

Examples are found in
  - README.md and docs/*.md: a ```yaml (or ```csv) fence whose preceding non-empty line names
    the file the example stands for, "Example (datasets/models/x.yaml)". Every ```yaml fence
    must have that marker; ```csv fences are checked when they have one.
  - lib/flightid/**/*.h: a comment "// Example (PATH):" inside a "// clang-format off" ...
    "// clang-format on" block; the example is the following comment lines indented by at least
    two spaces after "//" (the indentation removed). An "Example (" outside such a block fails:
    clang-format would rewrap it.
Each example is written beside PATH (a hidden file in PATH's folder, removed afterwards), so its
relative paths resolve as they would for PATH, and `flightid check` must accept it (exit 0 and a
line starting with "ok"). docs/fit-json.md is checked against a real fit.json: every key of the
example there must exist in the fit.json of the bundled NT-33A lateral fit with the same JSON
type, and every key of that fit.json must be in the example (the format cannot drift from its
documentation). Prints one line per example; exits 1 after listing every failure.
"""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

MARKER = re.compile(r"[Ee]xample \(`?([^)`]+)`?\)")


def markdown_examples(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    found, problems = [], []
    i = 0
    while i < len(lines):
        fence = re.match(r"^```(\w+)\s*$", lines[i])
        if not fence:
            i += 1
            continue
        language, start = fence.group(1), i
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        body = "\n".join(lines[start + 1:j]) + "\n"
        previous = next((lines[k] for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        marker = MARKER.search(previous)
        where = f"{path}:{start + 1}"
        if language in ("yaml", "csv", "json") and marker:
            found.append((where, marker.group(1), language, body))
        elif language == "yaml":
            problems.append(f"{where}: a yaml example without 'Example (PATH)' on the line before")
        i = j + 1
    return found, problems


def header_examples(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    found, problems, fenced = [], [], False
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        if line == "// clang-format off":
            fenced = True
        elif line == "// clang-format on":
            fenced = False
        marker = MARKER.search(line) if line.startswith("//") else None
        if not marker:
            i += 1
            continue
        if not fenced:
            problems.append(f"{path}:{i + 1}: an example outside // clang-format off/on")
            i += 1
            continue
        body, j = [], i + 1
        while j < len(lines) and lines[j].strip().startswith("//"):
            text = lines[j].strip()[2:]
            if text.strip() == "" and not body:
                j += 1
                continue
            if text.strip() == "clang-format on" or (text.strip() and not text.startswith("  ")):
                break
            body.append(text[2:] if text.strip() else "")
            j += 1
        language = "csv" if marker.group(1).endswith(".csv") else "yaml"
        found.append((f"{path}:{i + 1}", marker.group(1), language, "\n".join(body).rstrip() + "\n"))
        i = j
    return found, problems


def check_file(flightid, src, where, target, language, body):
    folder = os.path.join(src, os.path.dirname(target))
    if not os.path.isdir(folder):
        return f"{where}: the folder of {target} does not exist"
    suffix = {"yaml": ".yaml", "csv": ".csv"}[language]
    fd, path = tempfile.mkstemp(prefix=".docs-example-", suffix=suffix, dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(body)
        run = subprocess.run([flightid, "check", path], capture_output=True, text=True, cwd=src)
        ok = run.returncode == 0 and any(l.startswith("ok") for l in run.stdout.splitlines())
        if not ok:
            return (f"{where}: flightid check refused the example of {target}:\n"
                    + run.stdout.replace(path, target) + run.stderr.replace(path, target))
        print(f"ok  {where}: {target} ({run.stdout.strip().splitlines()[-2 if len(run.stdout.strip().splitlines()) > 1 else -1]})")
        return None
    finally:
        os.unlink(path)


def key_types(value, prefix=""):
    """Every key path of a JSON value with its type (lists by their elements)."""
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out[prefix + k] = type(v).__name__ if not isinstance(v, (int, float)) or isinstance(v, bool) else "number"
            out.update(key_types(v, prefix + k + "."))
    elif isinstance(value, list):
        for v in value:
            out.update(key_types(v, prefix + "[]."))
    return out


def check_fit_json(flightid, src, where, body):
    documented = json.loads(body)
    with tempfile.TemporaryDirectory() as work:
        run = subprocess.run([flightid, "fit", "datasets/experiments/nt33a-lateral/experiment.yaml",
                              f"--out={work}/fit", "--quiet"], capture_output=True, text=True, cwd=src)
        if run.returncode != 0:
            return f"{where}: the NT-33A lateral fit failed:\n{run.stdout}{run.stderr}"
        real = json.load(open(os.path.join(work, "fit", "fit.json")))
    # Keys under maps keyed by the user's names (initial states, noise variances) are data.
    names = re.compile(r"(initial_state|noise_variance)\.")
    want = {k: t for k, t in key_types(real).items() if not names.search(k)}
    have = {k: t for k, t in key_types(documented).items() if not names.search(k)}
    missing = sorted(set(want) - set(have))
    unknown = sorted(set(have) - set(want))
    wrong = sorted(k for k in set(want) & set(have) if want[k] != have[k])
    if missing or unknown or wrong:
        return (f"{where}: the documented fit.json differs from a real one: "
                f"undocumented {missing}, not written {unknown}, other type {wrong}")
    print(f"ok  {where}: fit.json, {len(want)} keys as a real fit writes them")
    return None


def main():
    flightid, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    examples, problems = [], []
    for md in [os.path.join(src, "README.md")] + sorted(glob.glob(os.path.join(src, "docs", "*.md"))):
        f, p = markdown_examples(md)
        examples += f
        problems += p
    for h in sorted(glob.glob(os.path.join(src, "lib", "flightid", "**", "*.h"), recursive=True)):
        f, p = header_examples(h)
        examples += f
        problems += p
    for where, target, language, body in examples:
        rel = os.path.relpath(where, src)
        if language == "json":
            problem = check_fit_json(flightid, src, rel, body)
        else:
            problem = check_file(flightid, src, rel, target, language, body)
        if problem:
            problems.append(problem)
    for p in problems:
        print("FAIL " + os.path.relpath(p, src) if p.startswith(src) else "FAIL " + p)
    print(f"{len(examples)} examples, {len(problems)} failures")
    return 1 if problems else 0


sys.exit(main())
