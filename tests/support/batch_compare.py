"""Two batch.jsonl files hold the same members with the same results, in any order.

    python3 batch_compare.py A/batch.jsonl B/batch.jsonl

Lines are matched by member number; every key must agree except what differs from one run to
another by nature: wall and CPU times, peak memory, and the results folder in paths (each
file's own folder is taken out). Numbers agree to 1e-12 relative. Exit 1 on a difference,
a member in one file only, or a member listed twice."""
import json
import math
import os
import sys

VOLATILE = ("wall_s", "peak_memory_bytes", "rank_memory", "time_per_frequency_s")


def volatile(key):
    return key in VOLATILE or key.endswith("_time_s") or key.endswith("_cpu_s")


def norm(v, folder):
    if isinstance(v, dict):
        return {k: norm(x, folder) for k, x in v.items() if not volatile(k)}
    if isinstance(v, list):
        return [norm(x, folder) for x in v]
    if isinstance(v, str):
        return v.replace(folder + "/", "")
    return v


def same(a, b, path, bad):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                bad.append(f"{path}.{k}: in one file only")
            else:
                same(a[k], b[k], f"{path}.{k}", bad)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            bad.append(f"{path}: {len(a)} against {len(b)} items")
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]", bad)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not (a == b or (math.isnan(a) and math.isnan(b)) or abs(a - b) <= 1e-12 * max(abs(a), abs(b))):
            bad.append(f"{path}: {a!r} against {b!r}")
    elif a != b:
        bad.append(f"{path}: {a!r} against {b!r}")


def load(path):
    folder = os.path.dirname(path)
    members = {}
    with open(path) as f:
        for line in f:
            if line.strip():
                v = json.loads(line)
                if v["member"] in members:
                    sys.exit(f"FAIL: member {v['member']} twice in {path}")
                members[v["member"]] = norm(v, folder)
    return members


def main():
    a, b = load(sys.argv[1]), load(sys.argv[2])
    bad = []
    for m in sorted(set(a) | set(b)):
        if m not in a or m not in b:
            bad.append(f"member {m}: in one file only")
        else:
            same(a[m], b[m], f"member {m}", bad)
    for x in bad:
        print("FAIL:", x)
    print(f"{len(a)} and {len(b)} members, {len(bad)} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
