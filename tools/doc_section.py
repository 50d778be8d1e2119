"""The generated section of a document: the lines between two markers, which a project script
(tools/output_docs.py, tools/answers.py) writes, or checks against what it would write."""

import difflib
import sys


def split(text, begin, end, path, tool):
    """(head, section, tail) of `text` around the markers; exits 2 when they are missing."""
    if begin not in text or end not in text:
        sys.stderr.write("%s: %s has no %s ... %s section\n" % (tool, path, begin, end))
        sys.exit(2)
    head, rest = text.split(begin, 1)
    section, tail = rest.split(end, 1)
    return head, section, tail


def write_or_check(path, old, new, check, tool, build):
    """Writes `new` to `path`, or (check) compares it with `old`: 0 when current, 1 when stale
    (the first lines of the difference on stderr, and the command that regenerates it)."""
    if check:
        if new == old:
            print("%s is current" % path)
            return 0
        sys.stderr.write("%s: %s is stale; run tools/%s %s\n" % (tool, path, tool, build))
        diff = difflib.unified_diff(old.splitlines(), new.splitlines(), "docs (as committed)", "docs (as generated)",
                                    lineterm="", n=0)
        sys.stderr.write("\n".join(list(diff)[:60]) + "\n")
        return 1
    with open(path, "w") as f:
        f.write(new)
    print("wrote %s" % path)
    return 0
