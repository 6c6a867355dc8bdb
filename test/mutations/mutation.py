"""The mutation list (test/mutations/mutations.txt) and its operations, for
tools/mutate.sh and the test_mutation_list CTest.

An entry is a block of 'key: value' lines, blocks separated by blank lines,
'#' lines are comments:

    name:  reasm-stripe-row-shift          unique, [a-z0-9-]
    file:  obu/core/reassembly.c           relative to the tree's root
    find:  exact source text, which must occur exactly once in the file
    find+: a further line of it (joined with a newline)
    repl:  its replacement (repl+ likewise; 'repl:' alone deletes the text)
    tests: test_a test_b                   CTest names; any failing kills it
    build: cp-select                       (optional) build targets the tests
                                           need besides their own executables
                                           (a script test's binaries); 'all'
                                           for the whole tree
    why:   what the mutation breaks, in words

Values keep their inner spacing; one space after the colon is dropped.

usage:
  mutation.py check ROOT LIST [--ctest-dir BUILD]   every entry well formed and
                                                    matching once (and its tests
                                                    registered in BUILD)
  mutation.py names LIST [REGEX]                    entry names, one a line
  mutation.py get LIST NAME FIELD                   one field (tests as a line)
  mutation.py apply ROOT LIST NAME                  mutate the file in place
                                                    (exit 3: pattern broken)
  mutation.py sync SRC DST                          copy the git-visible tree,
                                                    touching only changed files
"""
import os
import re
import shutil
import subprocess
import sys

KEYS = ("name", "file", "find", "repl", "tests", "build", "why")
OPTIONAL = ("build",)
NAME_RE = re.compile(r"^[a-z0-9][a-z0-9-]*$")


class ListError(Exception):
    pass


def parse(path):
    """Returns the entries as dicts (find/repl as text); raises ListError."""
    entries, cur, errors = [], None, []
    with open(path, encoding="utf-8") as fh:
        lines = fh.read().split("\n")
    for no, line in enumerate(lines, 1):
        if line.startswith("#"):
            continue
        if not line.strip():
            if cur:
                entries.append(cur)
            cur = None
            continue
        m = re.match(r"^([a-z]+)(\+?):(.*)$", line)
        if not m or m.group(1) not in KEYS:
            errors.append(f"{path}:{no}: not a 'key: value' line: {line!r}")
            continue
        key, cont, val = m.group(1), m.group(2), m.group(3)
        if val.startswith(" "):
            val = val[1:]
        if cur is None:
            cur = {"line": no}
        if cont:
            if key not in ("find", "repl") or key not in cur:
                errors.append(f"{path}:{no}: '{key}+' without a '{key}:' before it")
                continue
            cur[key] += "\n" + val
        else:
            if key in cur:
                errors.append(f"{path}:{no}: '{key}' given twice in one entry")
            cur[key] = val
    if cur:
        entries.append(cur)
    seen = set()
    for e in entries:
        where = f"{path}:{e['line']}"
        for k in KEYS:
            if k not in e and k not in OPTIONAL:
                errors.append(f"{where}: entry {e.get('name', '?')} lacks '{k}'")
        name = e.get("name", "")
        if name and not NAME_RE.match(name):
            errors.append(f"{where}: bad name {name!r}")
        if name in seen:
            errors.append(f"{where}: name {name} used twice")
        seen.add(name)
        if "find" in e and not e["find"]:
            errors.append(f"{where}: {name}: empty 'find'")
        if "find" in e and e.get("find") == e.get("repl"):
            errors.append(f"{where}: {name}: 'repl' equals 'find'")
        e["tests"] = e.get("tests", "").split()
        e["build"] = e.get("build", "").split()
        if not e["tests"]:
            errors.append(f"{where}: {name}: no tests named")
    if errors:
        raise ListError("\n".join(errors))
    return entries


def matches(root, e):
    """How often the entry's snippet occurs in its file (-1: no such file)."""
    p = os.path.join(root, e["file"])
    if not os.path.isfile(p):
        return -1
    with open(p, encoding="utf-8", errors="surrogateescape") as fh:
        return fh.read().count(e["find"])


def ctest_names(build):
    out = subprocess.run(["ctest", "--test-dir", build, "-N"], capture_output=True, text=True)
    if out.returncode != 0:
        raise ListError(f"ctest -N in {build} failed: {out.stderr.strip()}")
    return set(re.findall(r"Test\s+#\d+:\s+(\S+)", out.stdout))


def cmd_check(root, lst, ctest_dir=None):
    entries = parse(lst)
    known = ctest_names(ctest_dir) if ctest_dir else None
    bad = 0
    for e in entries:
        n = matches(root, e)
        if n != 1:
            bad += 1
            what = "file missing" if n < 0 else f"snippet matches {n} times, not once"
            print(f"BROKEN {e['name']}: {e['file']}: {what}")
        if known is not None:
            for t in e["tests"]:
                if t not in known:
                    bad += 1
                    print(f"BROKEN {e['name']}: test {t} is not a registered CTest")
    print(f"{len(entries)} mutations, {bad} problems")
    return 1 if bad else 0


def find(entries, name):
    for e in entries:
        if e["name"] == name:
            return e
    raise ListError(f"no mutation named {name}")


def cmd_apply(root, lst, name):
    e = find(parse(lst), name)
    n = matches(root, e)
    if n != 1:
        print(f"{e['file']}: snippet matches {max(n, 0)} times, not once", file=sys.stderr)
        return 3
    p = os.path.join(root, e["file"])
    with open(p, encoding="utf-8", errors="surrogateescape") as fh:
        text = fh.read()
    with open(p, "w", encoding="utf-8", errors="surrogateescape") as fh:
        fh.write(text.replace(e["find"], e["repl"], 1))
    return 0


def git_files(src):
    out = subprocess.run(["git", "-C", src, "ls-files", "-z", "-co", "--exclude-standard"],
                         capture_output=True, check=True)
    return [f for f in out.stdout.decode().split("\0") if f and os.path.isfile(os.path.join(src, f))]


def same_file(a, b):
    if not os.path.isfile(b) or os.path.getsize(a) != os.path.getsize(b):
        return False
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def cmd_sync(src, dst):
    """Makes DST a copy of SRC's git-visible files. Unchanged files keep
    their times so an existing build there stays incremental; a changed
    file gets the time of the copy (not the source's, which can be older
    than an object built from another version of it there)."""
    files = set(git_files(src))
    copied = removed = 0
    for f in sorted(files):
        a, b = os.path.join(src, f), os.path.join(dst, f)
        if same_file(a, b):
            continue
        os.makedirs(os.path.dirname(b), exist_ok=True)
        shutil.copyfile(a, b)
        shutil.copymode(a, b)
        copied += 1
    for dirpath, dirnames, filenames in os.walk(dst):
        rel = os.path.relpath(dirpath, dst)
        if rel == "." and "build" in dirnames:
            dirnames.remove("build")
        for fn in filenames:
            f = os.path.normpath(os.path.join(rel, fn))
            if f not in files:
                os.remove(os.path.join(dirpath, fn))
                removed += 1
    print(f"synced {len(files)} files: {copied} copied, {removed} removed")
    return 0


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    cmd, args = argv[1], argv[2:]
    try:
        if cmd == "check" and len(args) in (2, 4):
            ctest_dir = args[3] if len(args) == 4 and args[2] == "--ctest-dir" else None
            if len(args) == 4 and ctest_dir is None:
                raise ListError("usage: check ROOT LIST [--ctest-dir BUILD]")
            return cmd_check(args[0], args[1], ctest_dir)
        if cmd == "names" and len(args) in (1, 2):
            rx = re.compile(args[1]) if len(args) == 2 else None
            for e in parse(args[0]):
                if not rx or rx.search(e["name"]):
                    print(e["name"])
            return 0
        if cmd == "get" and len(args) == 3:
            v = find(parse(args[0]), args[1])[args[2]]
            print(" ".join(v) if isinstance(v, list) else v)
            return 0
        if cmd == "apply" and len(args) == 3:
            return cmd_apply(*args)
        if cmd == "sync" and len(args) == 2:
            return cmd_sync(*args)
    except ListError as ex:
        print(ex, file=sys.stderr)
        return 1
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
