"""check_summary.py SUMMARY EXPR...: each EXPR is a Python expression over s = the parsed
summary.json; prints every expression with its value and exits 1 if any is false."""
import json
import sys

with open(sys.argv[1]) as f:
    s = json.load(f)
failed = 0
for expr in sys.argv[2:]:
    try:
        ok = bool(eval(expr, {"s": s}))
    except Exception as e:  # a missing key is a failed check, with its reason
        ok = False
        expr = f"{expr}  ({type(e).__name__}: {e})"
    print(("ok    " if ok else "FAIL  ") + expr)
    failed += not ok
sys.exit(1 if failed else 0)
