#!/usr/bin/env python3
"""Prints the code block that follows `<!-- quickstart: NAME -->` in a Markdown file, exactly as written.

    scripts/readme_block.py NAME [README.md]

Exits 2 naming the file and the block when there is no such block, so that a test of a quick start
cannot pass on an empty script.
"""
import sys


def block(text, name):
    lines = text.split("\n")
    marker = f"<!-- quickstart: {name} -->"
    for i, line in enumerate(lines):
        if line.strip() != marker:
            continue
        if i + 1 >= len(lines) or not lines[i + 1].startswith("```"):
            raise ValueError(f"block '{name}': expected a ``` fence on the line after its marker")
        body = []
        for line in lines[i + 2:]:
            if line.startswith("```"):
                return "\n".join(body) + "\n"
            body.append(line)
        raise ValueError(f"block '{name}': the fence is never closed")
    raise ValueError(f"block '{name}': no line '{marker}'")


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: readme_block.py NAME [README.md]")
    path = sys.argv[2] if len(sys.argv) == 3 else "README.md"
    try:
        with open(path, encoding="utf-8") as f:
            sys.stdout.write(block(f.read(), sys.argv[1]))
    except (OSError, ValueError) as e:
        print(f"readme_block.py: {path}: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
