"""The README's Python example is a program that runs: its code block, executed as it stands."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def test_the_readme_python_example_runs():
    text = README.read_text(encoding="utf-8")
    section = text[text.index("## Python"):]
    block = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    output = io.StringIO()
    with contextlib.redirect_stdout(output):
        exec(compile(block, "README.md", "exec"), {})
    front, peak = (float(value) for value in output.getvalue().split())
    assert 0.146 < front < 0.584  # past the column's width, inside the tank
    assert peak > 0
