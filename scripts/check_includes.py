#!/usr/bin/env python3
"""The layers' include direction, read from the sources (no build needed).

Usage: scripts/check_includes.py [ROOT]     (ROOT: a synil tree, default this checkout)

The layer order is the ```layers block of ROOT/docs/architecture.md, the one place it is written:
one line per rank, highest first; a file of a layer may include headers of its own layer and of
the layers on the lines below, never of a layer on its own line (beside it) or above. Every file
under ROOT/src/<layer>/ and ROOT/include/synil/<layer>/ is read; each `#include "synil/<x>/..."`
or `#include <synil/<x>/...>` (and any relative include that lands in another layer's directory)
must name such a layer. A directory of src/ or include/synil/ that the block does not list is an
error, so a new layer has to be placed before it can hold code. The generated message headers
(synil/StateAction.h, one level, no layer directory) are not a layer's and are not checked.

One check per layer, each violation a line "FILE:LINE: ..."; last line "N passed, N failed";
exit status 1 on any failure.
"""
import os
import pathlib
import re
import sys

DOC = "docs/architecture.md"
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def read_layers(root):
    """{layer: rank} from the ```layers block, rank 0 the lowest; raises ValueError naming DOC."""
    path = root / DOC
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise ValueError(f"{path}: cannot read the layer order ({e.strerror})")
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == "```layers")
    except StopIteration:
        raise ValueError(f"{path}: no ```layers block (the layer order)")
    ranks = []
    for number, line in enumerate(lines[start + 1:], start + 2):
        if line.strip() == "```":
            break
        names = line.split("#", 1)[0].split()
        for name in names:
            if not re.fullmatch(r"[a-z0-9_]+", name):
                raise ValueError(f"{path}:{number}: '{name}' is not a layer name")
        if names:
            ranks.append((number, names))
    else:
        raise ValueError(f"{path}:{start + 1}: the ```layers block is not closed")
    if not ranks:
        raise ValueError(f"{path}:{start + 1}: the ```layers block lists no layer")
    layers = {}
    for rank, (number, names) in enumerate(reversed(ranks)):
        for name in names:
            if name in layers:
                raise ValueError(f"{path}:{number}: layer '{name}' is listed twice")
            layers[name] = rank
    return layers


def layer_directories(root):
    """(layer, directory) for every directory of src/ and include/synil/, and the stray files
    directly in them."""
    directories, strays = [], []
    for base in (root / "src", root / "include" / "synil"):
        if not base.is_dir():
            continue
        for entry in sorted(base.iterdir()):
            if entry.is_dir():
                directories.append((entry.name, entry))
            else:
                strays.append(entry)
    return directories, strays


def layer_of_path(root, path):
    """The layer whose directory holds `path` (absolute, normalised), or None."""
    for base in (root / "src", root / "include" / "synil"):
        try:
            parts = path.relative_to(base).parts
        except ValueError:
            continue
        if len(parts) > 1:
            return parts[0]
    return None


def included_layer(root, source, target):
    """The layer an include names: synil/<layer>/..., or a relative path into a layer's directory;
    None for anything else (system headers, messages, a file beside the source)."""
    parts = target.split("/")
    if parts[0] == "synil" and len(parts) > 2:
        return parts[1]
    if ".." in parts:
        return layer_of_path(root, pathlib.Path(os.path.normpath(source.parent / target)))
    return None


def check(root):
    """Prints the checks; returns (passed, failed)."""
    passed = failed = 0
    try:
        layers = read_layers(root)
    except ValueError as e:
        print(f"include check FAILED: {e}")
        return 0, 1
    directories, strays = layer_directories(root)
    for stray in strays:
        failed += 1
        print(f"include check FAILED: {stray.relative_to(root)}: not in a layer's directory")
    by_layer = {}
    for name, directory in directories:
        if name not in layers:
            failed += 1
            print(f"include check FAILED: {directory.relative_to(root)}/: layer '{name}' is not "
                  f"in the ```layers block of {DOC}")
            continue
        by_layer.setdefault(name, []).append(directory)
    for name in sorted(by_layer, key=lambda n: (layers[n], n)):
        files, used, violations = 0, set(), []
        for directory in by_layer[name]:
            for path in sorted(p for p in directory.rglob("*") if p.is_file()):
                files += 1
                text = path.read_bytes().decode("utf-8", errors="replace")
                for number, line in enumerate(text.splitlines(), 1):
                    match = INCLUDE.match(line)
                    if not match:
                        continue
                    other = included_layer(root, path.resolve(), match.group(1))
                    if other is None or other == name:
                        continue
                    where = f"{path.relative_to(root)}:{number}"
                    if other not in layers:
                        violations.append(f"{where}: includes {match.group(1)}, of '{other}', "
                                          f"which is no layer of {DOC}")
                    elif layers[other] >= layers[name]:
                        side = "beside" if layers[other] == layers[name] else "above"
                        violations.append(f"{where}: {name} includes {match.group(1)}, of "
                                          f"{other}, a layer {side} it ({DOC})")
                    else:
                        used.add(other)
        if violations:
            failed += 1
            print(f"include check FAILED: {name}: {len(violations)} include(s) of a layer not "
                  f"below it")
            for violation in violations:
                print(f"  {violation}")
        else:
            passed += 1
            below = ", ".join(sorted(used, key=lambda n: (layers[n], n))) or "no other layer"
            print(f"include check ok: {name} ({files} files) includes {below}")
    return passed, failed


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1] in ("-h", "--help")):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 2
    root = pathlib.Path(argv[1] if len(argv) == 2 else pathlib.Path(__file__).parents[1]).resolve()
    if not (root / "src").is_dir() and not (root / "include").is_dir():
        print(f"include check FAILED: {root}: no src/ or include/ (not a synil tree)")
        print("0 passed, 1 failed")
        return 1
    passed, failed = check(root)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
