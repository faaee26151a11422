#!/usr/bin/env python3
"""A per-episode curation list turned into what a LeRobot user runs (docs/lerobot.md).

Reads synil_curate's list (`--list`: columns episode,value,rank,status with status kept or
dropped), or any CSV with the columns `episode` and `kept` (true/false, yes/no or 1/0, any
case), where `episode` is the episode's name in synil, which for a LeRobot dataset is its
episode_index. Prints the episode indices to drop and LeRobot's own command that deletes them,
`lerobot-edit-dataset --operation.type delete_episodes` (flags as in lerobot's
src/lerobot/scripts/lerobot_edit_dataset.py). The current LeRobot reads v3.0 only, so for a v2.x
dataset the conversion command LeRobot itself names comes first. Exit 2 on bad input, naming the
file and line.
"""
import argparse
import csv
import json
import os
import shlex
import sys

TRUE = {"true", "1", "yes", "kept"}
FALSE = {"false", "0", "no", "dropped"}


class InputError(Exception):
    pass


def read_drop_list(path):
    """The episode indices whose `status` is dropped (or `kept` false), in file order, and the
    number of rows."""
    try:
        handle = open(path, newline="")
    except OSError as e:
        raise InputError(f"{path}: cannot open ({e.strerror})")
    with handle:
        reader = csv.DictReader(handle)
        fields = reader.fieldnames or []
        if "episode" not in fields:
            raise InputError(f"{path}:1: no 'episode' column (the header has: {', '.join(fields)})")
        flag = "status" if "status" in fields else "kept"
        if flag not in fields:
            raise InputError(f"{path}:1: no 'status' (synil_curate's list) or 'kept' column "
                             f"(the header has: {', '.join(fields)})")
        drop, seen = [], set()
        for row in reader:
            line = reader.line_num
            name, kept = row["episode"].strip(), row[flag].strip().lower()
            try:
                index = int(name)
            except ValueError:
                raise InputError(f"{path}:{line}: episode '{name}' is not a LeRobot episode_index")
            if index in seen:
                raise InputError(f"{path}:{line}: episode {index} is listed twice")
            seen.add(index)
            if kept in FALSE:
                drop.append(index)
            elif kept not in TRUE:
                raise InputError(f"{path}:{line}: {flag} is '{row[flag]}' (kept/dropped, true/false, "
                                 "yes/no or 1/0)")
    return drop, len(seen)


def dataset_episodes(root):
    """codebase_version and total_episodes from the dataset's meta/info.json."""
    path = os.path.join(root, "meta", "info.json")
    try:
        with open(path) as f:
            info = json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read ({e})")
    return info.get("codebase_version"), int(info.get("total_episodes", 0))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("curation", help="synil_curate's --list CSV (episode,value,rank,status), "
                        "or a CSV with columns episode, kept")
    parser.add_argument("--dataset", required=True, help="the LeRobot dataset directory (meta/info.json)")
    parser.add_argument("--repo-id", required=True, help="its Hugging Face repo id, e.g. user/name")
    parser.add_argument("--new-repo-id", help="the curated copy's repo id (default: REPO_ID_curated)")
    parser.add_argument("--new-root", help="the curated copy's directory (default: DATASET_curated)")
    args = parser.parse_args(argv)
    try:
        drop, listed = read_drop_list(args.curation)
        version, total = dataset_episodes(args.dataset)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    outside = [i for i in drop if not 0 <= i < total]
    if outside:
        print(f"error: {args.curation}: episodes {outside} are not in {args.dataset} "
              f"(total_episodes {total})", file=sys.stderr)
        return 2
    root = os.path.abspath(args.dataset).rstrip("/")
    new_root = args.new_root or root + "_curated"
    new_repo_id = args.new_repo_id or args.repo_id + "_curated"
    print(f"# {len(drop)} of {listed} listed episodes to drop ({total} in the dataset): "
          f"{' '.join(map(str, drop)) if drop else 'none'}")
    if not drop:
        return 0
    if version and version.startswith("v2"):
        print(f"# {version}: the current LeRobot reads v3.0 only; convert in place first")
        print(f"python -m lerobot.scripts.convert_dataset_v21_to_v30 --repo-id={shlex.quote(args.repo_id)} "
              f"--root={shlex.quote(root)} --push-to-hub=false")
    indices = "[" + ", ".join(map(str, drop)) + "]"
    print(" ".join(["lerobot-edit-dataset", "--repo_id", shlex.quote(args.repo_id),
                    "--root", shlex.quote(root), "--new_repo_id", shlex.quote(new_repo_id),
                    "--new_root", shlex.quote(new_root), "--operation.type", "delete_episodes",
                    "--operation.episode_indices", shlex.quote(indices)]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
