#!/usr/bin/env python3
"""Checks the documentation of the repository at ROOT: README.md, CONTRIBUTING.md, docs/**/*.md.

Usage: check_docs.py CHECK ROOT, CHECK one of
  links     every relative link and image resolves to an existing file, and every #anchor to a
            heading of its page (GitHub's rule: lower case, punctuation dropped, spaces to -);
            every page under docs/ can be reached from the README by following links
  examples  a code block right after a line <!-- example: PATH --> is the file PATH, byte for byte
            (outside the trailing newline), so the docs show code that the tests build and run
  commands  the README's quick-start commands (the shell block under "## Quick start") are
            lines of .ci/run, so CI runs what the README tells a user to run; and the version the
            README states is project(VERSION) of CMakeLists.txt
  words     no paths outside the repository, work-item numbers or diary words
Prints one line per problem, naming the file and the line, and exits 1 if there is any.
"""
import os
import re
import sys

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^\s*(```|~~~)")
EXAMPLE = re.compile(r"^<!-- example: (\S+) -->\s*$")
WORDS = [
    (re.compile(r"/work/|\.\./shared|/tmp/"), "a path outside the repository"),
    (re.compile(r"\b(this|previous|last|earlier) session\b", re.I), "session talk"),
    (re.compile(r"\bissues?\b", re.I), "a work-item word ('issue')"),
    (re.compile(r"(?<![\w/&(])#\d+\b"), "a work-item number"),
    (re.compile(r"\bround (one|two|three|\d+)\b", re.I), "a work round"),
]


def pages(root):
    """README.md, CONTRIBUTING.md and every docs/**/*.md, as paths relative to root."""
    found = ["README.md", "CONTRIBUTING.md"]
    for folder, _, files in os.walk(os.path.join(root, "docs")):
        for name in sorted(files):
            if name.endswith(".md"):
                found.append(os.path.relpath(os.path.join(folder, name), root))
    return sorted(set(found))


def prose_lines(text):
    """(line number, line) outside fenced code blocks, inline code removed."""
    inside = False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            inside = not inside
            continue
        if not inside:
            yield number, re.sub(r"`[^`]*`", "", line)


def slug(heading):
    text = re.sub(r"`([^`]*)`", r"\1", heading.strip()).lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(text):
    seen = {}
    found = set()
    for _, line in prose_lines(text):
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            base = slug(m.group(1))
            count = seen.get(base, 0)
            seen[base] = count + 1
            found.add(base if count == 0 else f"{base}-{count}")
    return found


def read(root, page):
    with open(os.path.join(root, page), encoding="utf-8") as f:
        return f.read()


def check_links(root):
    problems = []
    graph = {}
    texts = {page: read(root, page) for page in pages(root)}
    for page, text in texts.items():
        graph[page] = set()
        for number, line in prose_lines(text):
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto: ...
                    continue
                path, _, fragment = target.partition("#")
                resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
                where = f"{page}:{number}"
                if resolved.startswith(".."):
                    problems.append(f"{where}: link '{target}' leaves the repository")
                    continue
                if not os.path.exists(os.path.join(root, resolved)):
                    problems.append(f"{where}: link '{target}': {resolved} does not exist")
                    continue
                if resolved.endswith(".md"):
                    graph[page].add(resolved)
                    if fragment:
                        text_of = texts.get(resolved) or read(root, resolved)
                        if fragment not in anchors(text_of):
                            problems.append(f"{where}: link '{target}': {resolved} has no heading #{fragment}")
    reached, todo = set(), ["README.md"]
    while todo:
        page = todo.pop()
        if page not in reached:
            reached.add(page)
            todo.extend(graph.get(page, ()))
    for page in texts:
        if page not in reached:
            problems.append(f"{page}: no link leads to it from README.md")
    return problems


def check_examples(root):
    problems = []
    for page in pages(root):
        lines = read(root, page).splitlines()
        for index, line in enumerate(lines):
            m = EXAMPLE.match(line)
            if not m:
                continue
            where = f"{page}:{index + 1}"
            if index + 1 >= len(lines) or not FENCE.match(lines[index + 1]):
                problems.append(f"{where}: no code block right after the example marker")
                continue
            end = next((k for k in range(index + 2, len(lines)) if FENCE.match(lines[k])), None)
            if end is None:
                problems.append(f"{where}: the code block does not end")
                continue
            path = os.path.join(root, m.group(1))
            if not os.path.isfile(path):
                problems.append(f"{where}: {m.group(1)} does not exist")
                continue
            with open(path, encoding="utf-8") as f:
                expected = f.read().rstrip("\n").splitlines()
            shown = lines[index + 2:end]
            if shown != expected:
                first = next((k for k in range(max(len(shown), len(expected)))
                              if k >= len(shown) or k >= len(expected) or shown[k] != expected[k]), 0)
                problems.append(f"{where}: the block differs from {m.group(1)} at its line {first + 1}")
    return problems


def check_commands(root):
    problems = []
    readme = read(root, "README.md").splitlines()
    try:
        start = readme.index("## Quick start")
    except ValueError:
        return ["README.md: no '## Quick start' section"]
    opening = next((k for k in range(start, len(readme)) if readme[k].startswith("```")), None)
    closing = next((k for k in range(opening + 1, len(readme)) if readme[k].startswith("```")), None) \
        if opening is not None else None
    if closing is None:
        return ["README.md: no shell block under '## Quick start'"]
    commands = [line for line in readme[opening + 1:closing] if line.strip() and not line.startswith("#")]
    ci = [line.strip() for line in read(root, ".ci/run").splitlines()]
    for command in commands:
        if command.strip() not in ci:
            problems.append(f"README.md:{readme.index(command) + 1}: the quick-start command is not a line of .ci/run: "
                            f"{command}")
    if len(commands) != 2:
        problems.append(f"README.md:{opening + 1}: the quick start has {len(commands)} commands, not 2")
    version = re.search(r"project\(springs VERSION (\d+\.\d+\.\d+)", read(root, "CMakeLists.txt"))
    stated = re.search(r"[Vv]ersion (\d+\.\d+\.\d+)", "\n".join(readme))
    if not version or not stated or version.group(1) != stated.group(1):
        problems.append(f"README.md: states version {stated.group(1) if stated else 'none'}, "
                        f"CMakeLists.txt {version.group(1) if version else 'none'}")
    return problems


def check_words(root):
    problems = []
    for page in pages(root):
        for number, line in prose_lines(read(root, page)):
            for pattern, what in WORDS:
                m = pattern.search(line)
                if m:
                    problems.append(f"{page}:{number}: {what}: '{m.group(0)}'")
    return problems


CHECKS = {"links": check_links, "examples": check_examples, "commands": check_commands, "words": check_words}


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in CHECKS:
        print(__doc__, file=sys.stderr)
        return 2
    problems = CHECKS[sys.argv[1]](sys.argv[2])
    for p in problems:
        print(p)
    print(f"{sys.argv[1]}: {len(problems)} problem(s) in {len(pages(sys.argv[2]))} pages")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
