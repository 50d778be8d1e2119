"""check_summary.py SUMMARY EXPR...: each EXPR is a Python expression over s = the parsed
summary.json; prints every expression with its value and exits 1 if any is false.

It also checks that the run describes itself truly (when the summary is a whole run's, with the
schema.json beside it): every file the summary lists exists, has the rows it says and the header
its schema gives (name [unit] for every column, in order), and every key of the results block
is a field of the schema's results, at the same place (a list's items under the list's fields).
"""
import csv
import json
import os
import sys


def schema_problems(folder, s):
    """What in the folder disagrees with its schema.json (empty when all agrees)."""
    problems = []
    path = os.path.join(folder, "schema.json")
    if not os.path.exists(path):
        return ["no schema.json beside the summary"] if s.get("status") in ("completed", "stopped") else []
    with open(path) as f:
        schema = json.load(f)
    columns = {f["file"]: f["columns"] for f in schema["files"]}
    for entry in s.get("files", []):
        name = entry["file"]
        if name not in columns:
            problems.append("%s is not in the schema" % name)
            continue
        with open(os.path.join(folder, name), newline="") as f:
            rows = list(csv.reader(f))
        header = ["%s [%s]" % (c["name"], c.get("unit", "")) for c in columns[name]]
        if rows[0] != header:
            problems.append("%s: header %s, schema %s" % (name, rows[0], header))
        if len(rows) - 1 != entry["rows"]:
            problems.append("%s: %d rows, the summary says %d" % (name, len(rows) - 1, entry["rows"]))

    def walk(value, fields, where):
        names = {f["name"]: f for f in fields}
        for key, item in value.items():
            if key not in names:
                problems.append("results%s.%s is not in the schema" % (where, key))
                continue
            sub = names[key].get("fields")
            if isinstance(item, dict) and sub is not None:
                walk(item, sub, "%s.%s" % (where, key))
            elif isinstance(item, list) and sub is not None:
                for i, element in enumerate(item):
                    walk(element, sub, "%s.%s[%d]" % (where, key, i))

    if isinstance(s.get("results"), dict):
        walk(s["results"], schema["results"], "")
    return problems


with open(sys.argv[1]) as f:
    s = json.load(f)
failed = 0
for problem in schema_problems(os.path.dirname(os.path.abspath(sys.argv[1])), s):
    print("FAIL  schema: " + problem)
    failed += 1
for expr in sys.argv[2:]:
    try:
        ok = bool(eval(expr, {"s": s}))
    except Exception as e:  # a missing key is a failed check, with its reason
        ok = False
        expr = f"{expr}  ({type(e).__name__}: {e})"
    print(("ok    " if ok else "FAIL  ") + expr)
    failed += not ok
sys.exit(1 if failed else 0)
