#!/usr/bin/env python3
"""The byte-identical guard for changes of form: every shipped short scenario, through every verb
that writes files, must give the same bytes before and after (except the wall-clock fields).

  same_outputs.py record RAYDAR DIR      # run every case with this binary into DIR
  same_outputs.py compare DIR_A DIR_B    # exit 0 when the two records are identical, else list the files

A record holds, per short scenario (mine, forest, car park): `raydar run` with the dataset export
(files + bag), `raydar world`, `raydar drive`, and `raydar odometry` on the exported bag and on the
exported folder. Wall-clock fields (metrics.json `sim.*_s`, `sim.methods_s`, every method's
`runtime_ms_per_scan`, world.json `generation_s`, drive.json `wall_s`; docs/RUN.md lists them) are
zeroed, the record's own path in `sim.source` is replaced by `<record>`, and summary.md and
report.html are then re-rendered from that normalised metrics.json by the same binary's
`raydar report`, so that everything left is compared byte for byte, plots included.
"""
import filecmp
import json
import os
import shutil
import subprocess
import sys

SCENARIOS = ["mine_short", "forest_short", "carpark_short"]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def rewrite_json(path, edit):
    with open(path) as f:
        m = json.load(f)
    edit(m)
    with open(path, "w") as f:
        json.dump(m, f, indent=2)
        f.write("\n")


def zero_wall_clock(metrics_path, top):
    def edit(m):
        sim = m.get("sim", {})
        for k in list(sim):
            if k.endswith("_s"):
                sim[k] = 0 if not isinstance(sim[k], dict) else {i: 0 for i in sim[k]}
        if isinstance(sim.get("source"), str):  # names the recording's path, which is the record's
            sim["source"] = sim["source"].replace(os.path.abspath(top), "<record>")
        for entry in (m.get("methods") or {}).values():
            if isinstance(entry, dict) and "runtime_ms_per_scan" in entry:
                entry["runtime_ms_per_scan"] = 0
    rewrite_json(metrics_path, edit)


def zero_keys(path, keys):
    rewrite_json(path, lambda m: m.update({k: 0 for k in keys if k in m}))


def run(cmd):
    print("  $ " + " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def normalise(raydar, out, top):
    zero_wall_clock(os.path.join(out, "metrics.json"), top)
    run([raydar, "report", out])


def record(raydar, top):
    raydar = os.path.abspath(raydar)
    os.makedirs(top, exist_ok=True)
    for s in SCENARIOS:
        yaml = os.path.join(ROOT, "scenarios", s + ".yaml")
        d = os.path.join(top, s)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        run([raydar, "run", yaml, "-o", os.path.join(d, "run"), "-q",
             "--set", "export.files=true", "--set", "export.bag=true"])
        normalise(raydar, os.path.join(d, "run"), top)
        run([raydar, "world", yaml, "-o", os.path.join(d, "world")])
        zero_keys(os.path.join(d, "world", "world.json"), ["generation_s"])
        run([raydar, "drive", yaml, "-o", os.path.join(d, "drive")])
        zero_keys(os.path.join(d, "drive", "drive.json"), ["wall_s"])
        for name, src in (("odometry_bag", "run/dataset/dataset.bag"), ("odometry_files", "run/dataset")):
            run([raydar, "odometry", os.path.join(d, src), "-o", os.path.join(d, name)])
            normalise(raydar, os.path.join(d, name), top)


def differing(a, b, rel=""):
    cmp = filecmp.dircmp(a, b)
    out = [os.path.join(rel, n) + " (only in one)" for n in cmp.left_only + cmp.right_only]
    for n in cmp.common_files:
        if not filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False):
            out.append(os.path.join(rel, n))
    for n in cmp.common_dirs:
        out += differing(os.path.join(a, n), os.path.join(b, n), os.path.join(rel, n))
    return out


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("record", "compare"):
        sys.exit(__doc__)
    if sys.argv[1] == "record":
        record(sys.argv[2], sys.argv[3])
        return
    diff = differing(sys.argv[2], sys.argv[3])
    files = sum(len(fs) for _, _, fs in os.walk(sys.argv[2]))
    if diff:
        print("%d of %d files differ:" % (len(diff), files))
        for d in diff:
            print("  " + d)
        sys.exit(1)
    print("identical: %d files" % files)


if __name__ == "__main__":
    main()

