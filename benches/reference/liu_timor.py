"""Times Timor-python's Science2019 on the settings of liu_timor.sh: len() (counting)
and iterating every assembly (listing, skipped for a case with "count_only"), best
of REPEATS runs each; prints JSON."""
import json, sys, time
from pathlib import Path
from timor.Module import ModulesDB
from timor.configuration_search.LiuIterator import Science2019

root, repeats = Path(sys.argv[1]), int(sys.argv[2])
cases = json.loads(sys.argv[3])
out = []
for c in cases:
    db = ModulesDB.from_json_file(root / "fixtures" / "modules" / c["db"] / "modules.json")
    best_count = best_list = float("inf")
    for _ in range(repeats):
        t = time.perf_counter(); n = len(Science2019(db, **c["args"])); best_count = min(best_count, time.perf_counter() - t)
    if c.get("count_only"):
        best_list = None
    else:
        for _ in range(max(1, repeats // 3)):
            t = time.perf_counter(); m = sum(1 for _ in Science2019(db, **c["args"])); best_list = min(best_list, time.perf_counter() - t)
        assert n == m, (n, m)
    out.append({"key": c["key"], "db": c["db"], "args": c["args"], "count": n, "count_s": best_count, "list_s": best_list,
                "count_only": bool(c.get("count_only"))})
print(json.dumps(out))
