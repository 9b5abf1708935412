"""Write the layer tables of docs/architecture.md from railstab._layers (the one source).

Usage: ``python tools/architecture_doc.py`` rewrites the section between the page's
``layers`` markers; ``--check`` only says whether it is up to date (exit status 1 if not).
``tests/test_architecture.py`` fails when the page differs.
"""

from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from railstab import _layers  # noqa: E402

DOC = REPO / "docs" / "architecture.md"
BEGIN, END = "<!-- layers: begin (tools/architecture_doc.py) -->", "<!-- layers: end -->"


def main(argv: list[str]) -> int:
    text = DOC.read_text()
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        print(f"{DOC}: needs exactly one {BEGIN!r} and one {END!r}", file=sys.stderr)
        return 2
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    new = f"{head}{BEGIN}\n{_layers.markdown()}{END}{tail}"
    if "--check" in argv:
        if new != text:
            print(f"{DOC} differs from railstab._layers: run tools/architecture_doc.py",
                  file=sys.stderr)
            return 1
        return 0
    DOC.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
