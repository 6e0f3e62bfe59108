#!/usr/bin/env python3
"""The house's layering, checked (docs/design.md §1): each folder under intent/ is one CMake library, the
libraries link as LAYERS says and nothing else (no circle), and every #include of a library names a header
of its own folder or of a library below it, by its installed path ("intent/irl/maxent.hpp"); no library
includes the CLI, the Python bindings, the benchmarks or the tests.

    check_layering.py ROOT                       exit 0, or 1 listing every violation
    check_layering.py ROOT --inject FOLDER:PATH  as if intent/FOLDER held `#include "PATH"` (the test that
                                                 the check can fail)
"""

import argparse
import pathlib
import re
import sys

# Each library folder, its CMake target, and the libraries it links directly: the design, bottom up.
LAYERS = {
    "common": ("intent_common", []),
    "common/torch": ("intent_torch_common", ["common"]),
    "worlds": ("intent_worlds", ["common"]),
    "irl": ("intent_irl", ["worlds"]),
    "irl/mandril": ("intent_mandril", ["irl", "common/torch"]),
    "planning": ("intent_planning", ["irl"]),
    "goals": ("intent_goals", ["worlds", "common/torch"]),
    "eval": ("intent_eval", ["irl/mandril", "goals", "planning"]),
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
PROJECT_TOP = ("intent/", "cli/", "python/", "bench/", "tests/", "fuzz/")


def below(folder):
    """The folders `folder` may include: itself and everything it links, transitively."""
    seen, todo = {folder}, [folder]
    while todo:
        for dep in LAYERS[todo.pop()][1]:
            if dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return seen


def folder_of(relative):
    """The library folder a path under intent/ belongs to: the deepest LAYERS key that is its parent."""
    parent = str(pathlib.PurePosixPath(relative).parent)
    while parent not in LAYERS:
        if "/" not in parent:
            return None
        parent = parent.rsplit("/", 1)[0]
    return parent


def check_order():
    """LAYERS lists each library after everything it links: the design has no circle."""
    order = list(LAYERS)
    return [f"LAYERS: {folder} links {dep}, which is not below it" for folder, (_, deps) in LAYERS.items()
            for dep in deps if dep not in order[:order.index(folder)]]


def check_cmake(root):
    problems = []
    for folder, (target, deps) in LAYERS.items():
        cmake = root / "intent" / folder / "CMakeLists.txt"
        if not cmake.exists():
            problems.append(f"intent/{folder}: no CMakeLists.txt (every library folder is one target)")
            continue
        text = cmake.read_text(encoding="utf-8")
        libraries = re.findall(r"add_library\((\w+)", text)
        if libraries != [target]:
            problems.append(f"{cmake.relative_to(root)}: defines {libraries}, expected exactly [{target}]")
        linked = set()
        for args in re.findall(r"target_link_libraries\(\s*" + target + r"\b([^)]*)\)", text):
            linked |= set(re.findall(r"\bintent_\w+", args))
        expected = {LAYERS[d][0] for d in deps}
        if linked != expected:
            problems.append(f"{cmake.relative_to(root)}: {target} links {sorted(linked)}, the design says {sorted(expected)}")
    folders = {str(p.parent.relative_to(root / "intent")) for p in (root / "intent").rglob("*.cpp")}
    for folder in sorted(folders - set(LAYERS)):
        problems.append(f"intent/{folder}: sources outside every library of the design")
    return problems


def check_includes(root, injected):
    problems = []
    files = [(p.relative_to(root / "intent").as_posix(), p.read_text(encoding="utf-8"))
             for p in sorted((root / "intent").rglob("*")) if p.suffix in (".hpp", ".cpp")]
    files += [(f"{folder}/injected.cpp", f'#include "{path}"\n') for folder, path in injected]
    for relative, text in files:
        folder = folder_of(relative)
        allowed = below(folder)
        for header in INCLUDE.findall(text):
            if not header.startswith(PROJECT_TOP) and not (root / "intent" / folder / header).exists():
                continue  # a system or third-party header
            where = f"intent/{relative}: #include \"{header}\""
            if not header.startswith("intent/"):
                problems.append(f"{where}: a library includes only intent/... headers")
                continue
            target = folder_of(header[len("intent/"):])
            if target not in allowed:
                problems.append(f"{where}: intent/{folder} may include {sorted(allowed)} only")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=pathlib.Path)
    parser.add_argument("--inject", action="append", default=[], metavar="FOLDER:PATH")
    args = parser.parse_args()
    injected = [tuple(item.split(":", 1)) for item in args.inject]
    problems = check_order() + check_cmake(args.root) + check_includes(args.root, injected)
    for p in problems:
        print(p)
    print(f"layering: {len(LAYERS)} libraries, {len(problems)} violation(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
