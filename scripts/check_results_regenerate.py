#!/usr/bin/python3
"""Committed results tables regenerated from committed inputs, by the tools that wrote them, and
diffed against the committed text: a table edited by hand (or a tool changed without
regenerating its table) fails here. One line per check, a diff for each failure, and the last
line "N passed, N failed" (scripts/ci_tally.sh reads it).

The checks (each needs only committed files; pusht-fidelity also needs the built workspace):
  curation-tables   docs/results/2026-12-25_curation_real_human/README.md, its tables from the
                    committed validate.json files (scripts/curation_tables.py, as
                    scripts/curation_results.sh calls it)
  d4rl-side-by-side the ARS/SAC side-by-side tables in docs/results/2026-12-23_d4rl_sac_quick/
                    table.md, from the two committed D4RL tables (scripts/compare_d4rl_tables.py)
  soak-verdict      docs/results/2026-12-22_soak_30min/verdict.md from its verdict.json
                    (scripts/soak/report.py's verdict_markdown)
  soak-120-verdict  the same for docs/results/2026-12-25_soak_120min
  d4rl-holm         docs/results/2026-12-25_d4rl_holm_from_summary/holm.md, from the four
                    committed D4RL tables (its run.sh: holm_from_summary.py, method_gaps.py)
  pusht-fidelity    docs/results/2026-12-25_pusht_fidelity/fidelity.txt, from the committed
                    Push-T human demonstrations (synil_pusht_fidelity, as its run.sh calls it)
  ssrr-test-split   docs/results/2026-12-25_ssrr_test_split/table.md, from its committed
                    synil_train_reward logs (its make_table.py)
  shuffled-gaps     docs/results/2026-12-25_d4rl_shuffled_control/gaps.md, from its committed
                    per-seed evaluations and tables (its gaps.py, on scripts/method_gaps.py)
  shuffled-100k-gaps docs/results/2026-12-25_d4rl_100k_shuffled_control/gaps.md, the same way
  peer-tables       docs/results/2026-12-25_peer_scorers/tables.md and the README's peer-scorer
                    table, from that folder's committed validate.json files
                    (scripts/peer_scorer_tables.py, as its run.sh calls it)

Tables whose inputs are not committed (the pipeline's per-seed eval files) cannot be checked here.

usage: scripts/check_results_regenerate.py [--root DIR] [--bin DIR] [--only NAME[,NAME...]]
"""
import argparse
import difflib
import importlib.util
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


class Missing(Exception):
    """An input or tool a check needs is not there (a failure, named; never a pass)."""


def read_lines(path):
    if not os.path.exists(path):
        raise Missing("%s does not exist" % path)
    with open(path) as f:
        return f.read().splitlines()


def run_text(cmd, cwd):
    result = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        raise Missing("%s exited %d: %s" % (" ".join(cmd), result.returncode,
                                             result.stderr.strip()[-500:]))
    return result.stdout.splitlines()


def between(lines, start, end, path):
    """The lines after the one that starts with `start`, up to the next that starts with `end`
    (or the end of the file); blank lines at either end dropped."""
    try:
        i = next(k for k, line in enumerate(lines) if line.startswith(start))
    except StopIteration:
        raise Missing("%s has no line starting %r" % (path, start))
    j = next((k for k in range(i + 1, len(lines)) if end and lines[k].startswith(end)),
             len(lines))
    return strip_blank(lines[i + 1:j])


def strip_blank(lines):
    lines = list(lines)
    while lines and not lines[0].strip():
        lines.pop(0)
    while lines and not lines[-1].strip():
        lines.pop()
    return lines


# scripts/curation_results.sh's runs (NAME=DIR) with --arm, in its order.
CURATION_DIR = "docs/results/2026-12-25_curation_real_human"
CURATION_RUNS = [("door", "door-default"), ("pusht", "pusht-default"),
                 ("pusht-endpose", "pusht-endpose-default"), ("arm", "arm-tier"),
                 ("arm, operators resampled", "arm-tier-by-operator")]


def curation_tables(root, bin_dir):
    path = os.path.join(root, CURATION_DIR, "README.md")
    committed = read_lines(path)
    # The generated part starts at the first section; what is above it is the script's header.
    first = next((k for k, line in enumerate(committed) if line.startswith("## ")), None)
    if first is None:
        raise Missing("%s has no '## ' section" % path)
    args = ["%s (%s)=%s/%s" % (name, d, CURATION_DIR, d) for name, d in CURATION_RUNS]
    generated = run_text([sys.executable, os.path.join(root, "scripts", "curation_tables.py")]
                         + args, cwd=root)
    return path, strip_blank(committed[first:]), strip_blank(generated)


SAC_TABLE = "docs/results/2026-12-23_d4rl_sac_quick/table.md"
ARS_TABLE = "docs/results/2026-12-22_d4rl_quick_clean_clone/table.md"


def d4rl_side_by_side(root, bin_dir):
    path = os.path.join(root, SAC_TABLE)
    committed = [line for line in between(read_lines(path), "## Side by side with the ARS data",
                                          "## ", path) if line.startswith("|")]
    generated = run_text([sys.executable, os.path.join(root, "scripts", "compare_d4rl_tables.py"),
                          ARS_TABLE, SAC_TABLE, "--labels", "ARS,SAC"], cwd=root)
    return path, committed, [line for line in generated if line.startswith("|")]


def soak_verdict(root, bin_dir, soak_dir="docs/results/2026-12-22_soak_30min"):
    path = os.path.join(root, soak_dir, "verdict.md")
    json_path = os.path.join(root, soak_dir, "verdict.json")
    committed = [line for line in read_lines(path) if not line.startswith("<!--")]
    if not os.path.exists(json_path):
        raise Missing("%s does not exist" % json_path)
    spec = importlib.util.spec_from_file_location(
        "soak_report", os.path.join(root, "scripts", "soak", "report.py"))
    report = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(report)
    with open(json_path) as f:
        result = json.load(f)
    s = result["settings"]
    # The title soak.py gives the report (run()).
    title = "Soak: %g min, bridge %g Hz, an episode every %g s" % (
        s["minutes"], s["rate"], s["episode_seconds"])
    return path, strip_blank(committed), strip_blank(
        report.verdict_markdown(result, title).splitlines())


HOLM_DIR = "docs/results/2026-12-25_d4rl_holm_from_summary"


def d4rl_holm(root, bin_dir):
    path = os.path.join(root, HOLM_DIR, "holm.md")
    committed = read_lines(path)
    fd, out = tempfile.mkstemp(prefix="synil_holm_", suffix=".md")
    os.close(fd)
    try:
        run_text(["bash", os.path.join(root, HOLM_DIR, "run.sh"), out], cwd=root)
        generated = read_lines(out)
    finally:
        for f in (out, out + ".partial"):
            if os.path.exists(f):
                os.remove(f)
    return path, committed, generated


PUSHT_DIR = "docs/results/2026-12-25_pusht_fidelity"
PUSHT_DATA = "data/real_human/pusht_human/pusht-human.hdf5"


def pusht_fidelity(root, bin_dir):
    path = os.path.join(root, PUSHT_DIR, "fidelity.txt")
    committed = read_lines(path)
    tool = os.path.join(bin_dir, "synil_pusht_fidelity")
    if not os.path.exists(tool):
        raise Missing("%s is not built (scripts/build_workspace.sh)" % tool)
    generated = run_text([tool, "--input", PUSHT_DATA], cwd=root)
    # Debian's Chipmunk is a debug build and prints its banner on stdout (run.sh drops it too).
    banner = ("chipmunk", "debug enabled", "ndebug")
    generated = [line for line in generated if not any(b in line.lower() for b in banner)]
    return path, committed, generated


PEER_DIR = "docs/results/2026-12-25_peer_scorers"
README_PEER_HEADING = "**Peer scorers**"  # the README's table is the first after this line


def peer_tables(root, bin_dir):
    """tables.md (its datasets: its own '## ' sections, in order) and the README's table (the
    same datasets but the Push-T end pose, as run.sh writes readme_table.md)."""
    path = os.path.join(root, PEER_DIR, "tables.md")
    committed = read_lines(path)
    names = [line[3:] for line in committed if line.startswith("## ") and
             not line.startswith("## Across")]
    if not names:
        raise Missing("%s has no dataset section" % path)
    script = os.path.join(root, "scripts", "peer_scorer_tables.py")
    generated = run_text([sys.executable, script, os.path.join(root, PEER_DIR)] + names, cwd=root)
    readme = os.path.join(root, "README.md")
    after = between(read_lines(readme), README_PEER_HEADING, None, readme)
    start = next((k for k, line in enumerate(after) if line.startswith("|")), None)
    if start is None:
        raise Missing("%s has no table after %r" % (readme, README_PEER_HEADING))
    end = next((k for k in range(start, len(after)) if not after[k].startswith("|")), len(after))
    readme_generated = run_text([sys.executable, script, os.path.join(root, PEER_DIR)] +
                                [n for n in names if n != "pusht-endpose"] + ["--readme"],
                                cwd=root)
    return path, committed + after[start:end], generated + readme_generated


def printed_by(script, table):
    """A folder's own script that prints its table: the committed table against its output."""
    def check(root, bin_dir):
        path = os.path.join(root, table)
        return path, read_lines(path), run_text(["/usr/bin/python3", os.path.join(root, script)],
                                                cwd=root)
    return check


CHECKS = [("curation-tables", curation_tables), ("d4rl-side-by-side", d4rl_side_by_side),
          ("soak-verdict", soak_verdict),
          ("soak-120-verdict",
           lambda root, bin_dir: soak_verdict(root, bin_dir, "docs/results/2026-12-25_soak_120min")),
          ("d4rl-holm", d4rl_holm),
          ("pusht-fidelity", pusht_fidelity),
          ("ssrr-test-split", printed_by("docs/results/2026-12-25_ssrr_test_split/make_table.py",
                                         "docs/results/2026-12-25_ssrr_test_split/table.md")),
          ("shuffled-gaps", printed_by("docs/results/2026-12-25_d4rl_shuffled_control/gaps.py",
                                       "docs/results/2026-12-25_d4rl_shuffled_control/gaps.md")),
          ("shuffled-100k-gaps",
           printed_by("docs/results/2026-12-25_d4rl_100k_shuffled_control/gaps.py",
                      "docs/results/2026-12-25_d4rl_100k_shuffled_control/gaps.md")),
          ("peer-tables", peer_tables)]


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--root", default=os.path.dirname(HERE),
                   help="the repository (default: this script's)")
    p.add_argument("--bin", default=None,
                   help="the built tools (default: SYNIL_BIN, else ROOT/build/ws/devel/lib/synil)")
    p.add_argument("--only", default="", help="comma-separated check names (default: all)")
    args = p.parse_args(argv)
    root = os.path.abspath(args.root)
    bin_dir = args.bin or os.environ.get("SYNIL_BIN") or os.path.join(
        root, "build", "ws", "devel", "lib", "synil")
    names = [n for n in args.only.split(",") if n]
    known = [n for n, _ in CHECKS]
    unknown = [n for n in names if n not in known]
    if unknown:
        p.error("unknown check %s (known: %s)" % (", ".join(unknown), ", ".join(known)))
    passed = failed = 0
    for name, check in CHECKS:
        if names and name not in names:
            continue
        try:
            path, committed, generated = check(root, bin_dir)
        except Missing as e:
            print("%s FAILED: %s" % (name, e))
            failed += 1
            continue
        if not generated:
            print("%s FAILED: the tool generated nothing" % name)
            failed += 1
        elif committed != generated:
            print("%s FAILED: %s differs from what its tool regenerates:"
                  % (name, os.path.relpath(path, root)))
            for line in difflib.unified_diff(committed, generated, "committed", "regenerated",
                                             lineterm="", n=1):
                print("  " + line)
            failed += 1
        else:
            print("%s ok: %s (%d lines) regenerated identically"
                  % (name, os.path.relpath(path, root), len(committed)))
            passed += 1
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
