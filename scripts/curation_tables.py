#!/usr/bin/env python3
"""The kept-label curve and length-control tables of synil_validate JSON reports (schema 2), as
Markdown: one section per report.

usage: curation_tables.py NAME=DIR [NAME=DIR ...]   (each DIR holds a validate.json)
"""
import json
import os
import sys


def f(v, digits=2):
    return "n/a" if v is None else f"{v:+.{digits}f}"


def plain(v, digits=2):
    return "n/a" if v is None else f"{v:.{digits}f}"


def iv(i, digits=2):
    return f"[{f(i[0], digits)}, {f(i[1], digits)}]"


def section(name, path):
    with open(f"{path}/validate.json") as fh:
        j = json.load(fh)
    if j.get("schema_version", 0) < 2:
        sys.exit(f"{path}/validate.json: schema version {j.get('schema_version')}, need 2")
    s, b, c = j["synergy"], j["bootstrap"], j["kept_label_curve"]
    o = c["oracle"]
    print(f"\n## {name}\n")
    where = j["input"]
    if os.path.isabs(where) and where.startswith(os.getcwd() + os.sep):
        where = os.path.relpath(where)
    print(f"`{where}`: {j['episodes']} episodes, labels {j['labels']}; H {s['horizon']}, "
          f"S {s['stride']}, η {s['eta']:g}; {b['resamples']} bootstrap resamples of "
          f"{b['units']} {b['unit']}s, seed {b['seed']}, {int(100 * b['level'])} % intervals.\n")
    print(f"Mean label of all episodes: {plain(c['mean_label'], 3)}. The labels ranking "
          f"themselves (oracle): area {f(o['area'], 3)}, keep 2/3 {plain(o['keep_two_thirds'], 3)}, "
          f"keep 1/3 {plain(o['keep_one_third'], 3)}. A random ranking's expected curve is flat "
          f"(area 0).\n")
    print("| ranking | direction | curve area [95 %] | keep 2/3 | keep 1/3 | partial Spearman | "
          "given duration [95 %] | Spearman in duration terciles (short / middle / long) | "
          "length |\n|---|---|---|---|---|---|---|---|---|")
    for r in j["rankings"]:
        k = r["kept_label_curve"]
        lc = r.get("length_control")
        if lc:
            partial, interval = f(lc["partial_spearman"]), iv(lc["partial_interval"])
            terciles = " / ".join(f(v) for v in lc["tercile_spearman"])
            verdict = lc["verdict"]
        else:
            partial = interval = terciles = verdict = "—"
        print(f"| {r['name']} | {r['direction']} | {f(k['area'], 3)} {iv(k['area_interval'], 3)} | "
              f"{plain(k['keep_two_thirds'], 3)} | {plain(k['keep_one_third'], 3)} | {partial} | "
              f"{interval} | {terciles} | {verdict} |")
    bins = j["length_control"]["terciles"]
    print("\nDuration terciles (steps): " + "; ".join(
        f"{t['episodes']} episodes, {t['min_steps']:.0f}–{t['max_steps']:.0f}" for t in bins) + ".")
    beyond = [r["name"] for r in j["rankings"]
              if r.get("length_control") and
              r["length_control"]["verdict"] == "carries information beyond length"]
    print("\nRankings whose partial interval lies above 0: " +
          (", ".join(beyond) if beyond else "none") + ".")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for arg in sys.argv[1:]:
        name, _, path = arg.partition("=")
        section(name, path)


if __name__ == "__main__":
    main()
