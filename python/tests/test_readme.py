"""The README's examples, run as they are written: what a new user copies
must work."""

import importlib.util
import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parent.parent / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_the_readme_has_its_examples():
    # A function, ask/tell, pymoo, pygmo, the formation problem.
    assert len(BLOCKS) == 5


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_example(index):
    code = BLOCKS[index]
    for optional in ("pymoo", "pygmo"):
        if re.search(rf"^(import|from) {optional}\b", code, flags=re.M) and importlib.util.find_spec(optional) is None:
            pytest.skip(f"{optional} is not installed")
    exec(compile(code, f"README.md example {index + 1}", "exec"), {"__name__": "readme"})
