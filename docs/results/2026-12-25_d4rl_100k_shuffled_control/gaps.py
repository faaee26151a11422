#!/usr/bin/python3
"""gaps.md of this folder: the re-measured 100 000-step hopper shuffled control against the
committed one, and SynIL's gaps to it with Holm's correction. The 5 000-step folder's gaps.py
(2026-12-25_d4rl_shuffled_control) does the work; here it gets the committed 100 000-step table
and its one family, SynIL against BC, IQL with the true reward, shuffled and survival (the
README's 8 comparisons). Reads only the repository: eval/ and table.md here (run.sh copies them
from the run) and the committed 2026-12-23_d4rl_quick_100k table.

usage: gaps.py   (prints gaps.md)
"""
import importlib.util
import os

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.dirname(HERE)
OLD = os.path.join(RESULTS, "2026-12-23_d4rl_quick_100k", "table.md")
AGAINST = "bc,iql_true,synil_shuffled,iql_survival"


def main():
    spec = importlib.util.spec_from_file_location(
        "shuffled_gaps", os.path.join(RESULTS, "2026-12-25_d4rl_shuffled_control", "gaps.py"))
    gaps = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gaps)
    gaps.write(HERE, OLD, (("the 100 000-step table (2026-12-23)", OLD),), AGAINST,
               "The hopper's shuffled control at 100 000 steps", "2026-12-23")


if __name__ == "__main__":
    main()
