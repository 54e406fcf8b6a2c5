#!/usr/bin/env python3
"""The folders are the layers (docs/ARCHITECTURE.md): each includes only the layers below it.

  check_layers.py [REPO]     # exit 0 when no source file includes a layer above its own

Every `#include "<folder>/..."` in the sources of sim, worlds, odometry, recording, sensors, drive
and app is checked against the allowed dependencies below, and every include must name a file that
exists in the repository.
"""
import os
import re
import sys

# layer -> the layers its files may include (itself included)
ALLOWED = {
    "sim": {"sim"},
    "worlds": {"sim", "worlds"},
    "odometry": {"sim", "odometry"},
    "recording": {"sim", "recording"},
    "sensors": {"sim", "worlds", "sensors"},
    "drive": {"sim", "worlds", "drive"},
    "app": {"sim", "worlds", "odometry", "recording", "sensors", "drive", "app"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def check(repo):
    problems = []
    for layer, allowed in ALLOWED.items():
        for folder, _, files in os.walk(os.path.join(repo, layer)):
            for name in sorted(files):
                if not name.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, repo)
                with open(path, encoding="utf-8") as f:
                    for lineno, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target = m.group(1)
                        top = target.split("/", 1)[0]
                        if top in ALLOWED and top not in allowed:
                            problems.append("%s:%d: includes %s (%s may include only %s)"
                                            % (rel, lineno, target, layer, ", ".join(sorted(allowed))))
                        if "/" in target and top in ALLOWED and not os.path.exists(os.path.join(repo, target)):
                            problems.append("%s:%d: includes %s, which does not exist" % (rel, lineno, target))
    return problems


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    problems = check(repo)
    for p in problems:
        print(p)
    if problems:
        sys.exit(1)
    print("layers: no upward include")


if __name__ == "__main__":
    main()
