#!/usr/bin/python3
"""gaps.md of this folder: the re-measured hopper shuffled control against the committed one,
and SynIL's gaps to it with Holm's correction (scripts/method_gaps.py, unchanged). Reads only
the repository: eval/ and table.md here (run.sh copies them from the run) and the committed
2026-12-21_d4rl_quick_hopper_controls table.

Two committed families, SynIL against BC, shuffled, time penalty and survival: the hopper
controls table's (12 comparisons) and the 5 000-step clean-clone table's (every dataset, 32;
its hopper rows equal the other's). Each is printed after and before, with its command:
  after: the shuffled control per seed from this run (eval/); every other cell, which was not
     re-run (no other row reads the shuffled reward), as three stand-in seeds with the
     committed mean and std (ddof 0) -- Welch's test needs nothing else (holm_from_summary.py
     says why; its rounding check is repeated here);
  before: the family from the committed table's mean ± std (holm_from_summary.py).

The 100 000-step folder's gaps.py (2026-12-25_d4rl_100k_shuffled_control) calls write() with
its own table and family.

usage: gaps.py   (prints gaps.md)
"""
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
OLD = os.path.join(ROOT, "docs", "results", "2026-12-21_d4rl_quick_hopper_controls", "table.md")
CLEAN = os.path.join(ROOT, "docs", "results", "2026-12-22_d4rl_quick_clean_clone", "table.md")
SUMMARY = os.path.join(ROOT, "docs", "results", "2026-12-25_d4rl_holm_from_summary",
                       "holm_from_summary.py")
GAPS = os.path.join(ROOT, "scripts", "method_gaps.py")
AGAINST = "bc,synil_shuffled,iql_time,iql_survival"
RERUN = "synil_shuffled"
SHUFFLED_LABEL = "SynIL, shuffled reward"


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run(args):
    out = subprocess.run([sys.executable] + args, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("%s failed:\n%s" % (" ".join(args), out.stderr))
    return out.stdout.rstrip("\n")


def rel(path):
    return os.path.relpath(path, ROOT)


def factors(path):
    """{(dataset, method label): reward normalisation text} of the advantage-weights table."""
    with open(path) as f:
        lines = f.read().splitlines()
    out = {}
    for line in lines:
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) >= 3 and cells[2].startswith("return_range"):
            out[(cells[0], cells[1])] = cells[2]
    return out


def after_family(summary, title, table, committed, new_cells, remeasured, seeds, here, against):
    """The lines of one committed family with the re-measured control: its per-seed values
    from eval/ where re-measured, every other cell as stand-in seeds with the committed mean
    ± std."""
    compared = {"synil"} | set(against.split(","))
    work = tempfile.mkdtemp(prefix="synil_shuffled_gaps_")
    try:
        for dataset, methods in committed.items():
            os.makedirs(os.path.join(work, "eval", dataset), exist_ok=True)
            for method, cell in methods.items():
                if method not in compared or (method == RERUN and dataset in remeasured):
                    continue
                for k, v in enumerate(summary.stand_ins(*cell, seeds)):
                    with open(os.path.join(work, "eval", dataset,
                                           "%s_seed%d.json" % (method, k)), "w") as f:
                        json.dump({"normalized_mean": v}, f)
        merged = {d: dict(m) for d, m in committed.items()}
        remeasured = [d for d in remeasured if d in committed]
        for d in remeasured:
            merged[d][RERUN] = new_cells[d][RERUN]
        sensitive = summary.rounding_sensitive(merged, against.split(","), seeds)
        return ["## After: %s, with the re-measured control" % title, "",
                "The shuffled control per seed from this run (`eval/`) on %s; every other cell "
                "of [the table](%s) as stand-in seeds with its committed mean ± std "
                "(STAND_INS), the shuffled control included where it was not re-measured. "
                % (", ".join(remeasured), os.path.relpath(table, here)) +
                "`scripts/method_gaps.py %s STAND_INS --against %s`" % (rel(here), against),
                "", run([GAPS, here, work, "--against", against]), "",
                "Within the tables' rounding (each printed mean and std ± 0.05, the "
                "re-measured control's too), %s." % (
                    "no cell's verdict changes" if not sensitive else
                    "the verdict of %s depends on it" % "; ".join(
                        "%s − %s (Holm p %.3f to %.3f)" % (d, o, lo, hi)
                        for (d, o), lo, hi in sensitive)), ""]
    finally:
        shutil.rmtree(work)


def merged_tables(summary, paths):
    """{dataset: cells} and seeds of several tables; a dataset is taken from the first table
    that has it, and every table must name the same number of seeds."""
    cells, seeds = {}, None
    for path in paths:
        these, n = summary.return_tables(path)
        if seeds is not None and n != seeds:
            sys.exit("%s has %d seeds, %s %d" % (path, n, paths[0], seeds))
        seeds = n
        for d, c in these.items():
            cells.setdefault(d, c)
    return cells, seeds


def merged_factors(paths):
    out = {}
    for path in paths:
        for k, v in factors(path).items():
            out.setdefault(k, v)
    return out


def write(here, old, families, against, heading, old_date, more_old=(), more_new=()):
    """Prints gaps.md for the folder `here` (its eval/ and table.md): the control before (the
    committed table `old`, of `old_date`; datasets it lacks from `more_old`) and after (table.md,
    then the tables `more_new` of `here`), then each (title, table) of `families` after and
    before, SynIL against `against`."""
    summary = load(SUMMARY, "holm_from_summary")
    olds = [old] + list(more_old)
    news = [os.path.join(here, t) for t in ("table.md",) + tuple(more_new)]
    old_cells, seeds = merged_tables(summary, olds)
    new_cells, new_seeds = merged_tables(summary, news)
    if seeds != new_seeds:
        sys.exit("the committed table has %d seeds, this run %d" % (seeds, new_seeds))
    lines = ["# %s, re-measured: before and after, and SynIL's gaps" % heading,
             "", "Generated by `gaps.py` from `eval/`, `table.md` and the committed "
             "[%s table](%s); do not edit. Normalised return, mean ± population std (ddof 0) "
             "over seeds 0, 1, 2; intervals are Welch 95 %% (ddof 1), p-values Welch's, "
             "Holm-adjusted over each table's comparisons." % (old_date,
                                                               os.path.relpath(old, here)), ""]

    old_factor, new_factor = merged_factors(olds), merged_factors(news)
    lines += ["## Every number the re-run changed", "",
              "| dataset | shuffled control, before (%s) | after (today's code) | its " % old_date +
              "reward normalisation, before | after | SynIL's (committed) |",
              "|---|---|---|---|---|---|"]
    # Re-measured: every seed's evaluation is in eval/ (an interrupted run has fewer).
    remeasured = sorted(d for d in old_cells if all(os.path.isfile(os.path.join(
        here, "eval", d, "%s_seed%d.json" % (RERUN, k))) for k in range(seeds)))
    if not remeasured:
        sys.exit("%s: no dataset with every seed of %s" % (os.path.join(here, "eval"), RERUN))
    for d in remeasured:
        if RERUN not in new_cells.get(d, {}):
            sys.exit("table.md: no %s on %s, though eval/ has it" % (RERUN, d))
    without = []
    for dataset in sorted(old_cells):
        b = old_cells[dataset].get(RERUN)
        a = new_cells[dataset][RERUN] if dataset in remeasured else None
        if b is None and dataset in remeasured:
            sys.exit("%s: no %s on %s" % (", ".join(olds), RERUN, dataset))
        if b is None:  # no SynIL row at all (a dataset with no synergy window)
            without.append(dataset)
            continue
        lines.append("| %s | %.1f ± %.1f | %s | %s | %s | %s |" % (
            dataset, b[0], b[1], "%.1f ± %.1f" % a if a else "not re-measured (CPU)",
            old_factor.get((dataset, SHUFFLED_LABEL), "—"),
            new_factor.get((dataset, SHUFFLED_LABEL), "—") if a else "—",
            old_factor.get((dataset, "SynIL"), "—")))
    lines.append("")
    if without:
        lines += ["No shuffled row in the committed table, so none here: %s (no synergy window: "
                  "every episode is shorter than H)." % ", ".join(without), ""]

    for title, table in families:
        committed, _ = summary.return_tables(table)
        lines += after_family(summary, title, table, committed, new_cells, remeasured, seeds,
                              here, against)
        lines += ["### Before: %s as committed" % title, "",
                  "`%s %s --against %s`" % (rel(SUMMARY), rel(table), against), "",
                  run([SUMMARY, table, "--against", against]), ""]
    files = sorted(os.path.relpath(os.path.join(d, f), here)
                   for sub in ("eval", "logs") for d, _, fs in os.walk(os.path.join(here, sub))
                   for f in fs)
    lines += ["## Files", "", "The per-seed evaluations and the reward stages' logs of the run "
              "(copied by `run.sh`): " + ", ".join("[%s](%s)" % (f, f) for f in files) + ".", ""]
    sys.stdout.write("\n".join(lines))


def main():
    # The half_cheetah and walker2d rows (OTHERS=1 run.sh), when they have run: their control
    # before is the clean-clone table's.
    others = [t for t in ("table_half_cheetah_walker2d.md",) if os.path.isfile(os.path.join(HERE, t))]
    write(HERE, OLD, (("the hopper-controls table (2026-12-21)", OLD),
                      ("the 5 000-step table of every dataset (2026-12-22 clean clone)", CLEAN)),
          AGAINST, "The hopper's shuffled control" + (" (and the other robots')" if others else ""),
          "2026-12-21" + ("; the other robots: 2026-12-22" if others else ""),
          more_old=(CLEAN,) if others else (), more_new=others)


if __name__ == "__main__":
    main()
