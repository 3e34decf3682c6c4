"""Lists every line over 120 characters in the Python files under the given directories; exit code 1 if any.

usage: /usr/bin/python3 tests/line_length.py DIR [DIR ...]
"""

import pathlib
import sys

LIMIT = 120


def long_lines(directories):
    for directory in directories:
        for path in sorted(pathlib.Path(directory).rglob("*.py")):
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                if len(line) > LIMIT:
                    yield f"{path}:{number}: {len(line)} characters"


if __name__ == "__main__":
    over = list(long_lines(sys.argv[1:]))
    for line in over:
        print(f"line over {LIMIT} characters: {line}", file=sys.stderr)
    sys.exit(1 if over else 0)
