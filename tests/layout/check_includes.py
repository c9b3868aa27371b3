#!/usr/bin/env python3
"""The layout rules that the compiler cannot enforce (every module sees the repository root):

1. A header that says "Internal to <module>/" in its opening comment is included only by that
   module's files, tests/ and bench/ (which measure the stages).
2. Modules include only modules upstream of them (../shared/DESIGN.md, and each module's
   CMake DEPS): capture/ nothing of ours, sim/ capture/, register/ capture/, fuse/ register/ and
   capture/, ...; cli/ everything.
3. No header includes PCL (its headers are slow to compile): only .cpp files do, and the bridge
   (capture/pcl_bridge.hpp) is included only from .cpp files.

Prints every violation with its file and line; exit 1 if there is any.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])
UPSTREAM = {
    "capture": set(),
    "sim": {"capture"},
    "register": {"capture"},
    "fuse": {"register", "capture"},
    "traits": {"capture"},
    "eval": {"capture", "traits", "sim"},  # sim/: the true traits it compares with
    "report": {"capture", "sim"},
    "cli": None,  # wires them together
}
PCL_BRIDGE = "capture/pcl_bridge.hpp"
INCLUDE = re.compile(r'^\s*#\s*include\s+[<"]([^>"]+)[>"]')
INTERNAL = re.compile(r"Internal to (\w+)/")


def opening_comment(path):
    lines = []
    for line in path.read_text(errors="replace").splitlines():
        if not line.startswith("//"):
            break
        lines.append(line)
    return " ".join(lines)


def main():
    internal = {}  # header path -> owning module
    for header in ROOT.glob("*/*.hpp"):
        m = INTERNAL.search(opening_comment(header))
        if m:
            internal[str(header.relative_to(ROOT))] = m.group(1)
    problems = []
    for path in sorted(ROOT.glob("*/*.[ch]pp")):
        module = path.parent.name
        if module not in UPSTREAM and module not in ("tests", "bench"):
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            where = f"{path.relative_to(ROOT)}:{number}"
            owner = internal.get(target)
            if owner and module not in (owner, "tests", "bench"):
                problems.append(f"{where}: includes {target}, internal to {owner}/")
            dep = target.split("/")[0]
            allowed = UPSTREAM.get(module)
            if dep in UPSTREAM and dep != module and allowed is not None and dep not in allowed:
                problems.append(f"{where}: {module}/ includes {target}, but {dep}/ is not upstream of {module}/")
            bridge = str(path.relative_to(ROOT)) == PCL_BRIDGE
            if path.suffix == ".hpp" and not bridge and (target.startswith("pcl/") or target == PCL_BRIDGE):
                problems.append(f"{where}: a header includes PCL ({target}); include it from the .cpp")
    for p in problems:
        print(p)
    print(f"{len(internal)} internal headers; {len(problems)} layout problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
