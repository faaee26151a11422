#!/usr/bin/env python3
"""The Markdown tables of docs/real_human.md from synil_validate JSON reports.

usage: real_human_tables.py DIR [DIR ...]   (each DIR holds a validate.json)
"""
import json
import sys
def f(v): return "n/a" if v is None else f"{v:+.2f}"
def iv(i): return f"[{f(i[0])}, {f(i[1])}]"
for name in sys.argv[1:]:
    j = json.load(open(f"{name}/validate.json"))
    s = j["synergy"]
    print(f"\n**{name}** — H {s['horizon']}, S {s['stride']}, η {s['eta']:g}; labels: {j['labels']}; {j['episodes']} episodes\n")
    print("| ranking | direction | Spearman [95 %] | Kendall τ-b [95 %] | beats duration (share) |\n|---|---|---|---|---|")
    for r in j["rankings"]:
        b = "—" if "beats_duration" not in r else ("n/a" if r["spearman"] is None else f"{'yes' if r['beats_duration'] else 'no'} ({100*r['beats_duration_share']:.0f} %)")
        print(f"| {r['name']} | {r['direction']} | {f(r['spearman'])} {iv(r['spearman_interval'])} | {f(r['kendall_tau_b'])} {iv(r['kendall_interval'])} | {b} |")
    w = j["window_level"]
    if w:
        t = f"\nWindow level ({w['windows']} windows): ξ vs true window reward Pearson {w['xi']['pearson']:+.3f}, Spearman {w['xi']['spearman']:+.3f}"
        if "ssrr_reward" in w: t += f"; SSRR reward Pearson {w['ssrr_reward']['pearson']:+.3f}, Spearman {w['ssrr_reward']['spearman']:+.3f}"
        print(t + ".")
