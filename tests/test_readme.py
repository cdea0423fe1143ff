"""The README's module table names every module of the packages, and only files that exist."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("rmp_pin", "controllers", "validation")


def module_section() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("## Modules and the thesis")
    return text[start : text.index("\n## ", start + 1)]


def named_paths() -> set[str]:
    """Every backticked path in the module section (``a/b.py``, ``a/*.py``, ``urdf/x.urdf``)."""
    return set(re.findall(r"`([\w.*]+/[\w/.*]+\.(?:py|cpp|urdf))`", module_section()))


def source_modules() -> set[str]:
    return {
        str(path.relative_to(ROOT))
        for package in PACKAGES
        for path in (ROOT / package).rglob("*.py")
        if path.name not in ("__init__.py", "__main__.py")
    }


def test_every_module_of_the_packages_is_named_in_the_readme_table():
    named = named_paths()
    globs = [p for p in named if "*" in p]
    missing = {
        module
        for module in source_modules()
        if module not in named and not any(Path(module).match(g) for g in globs)
    }
    assert missing == set()


def test_every_path_the_readme_table_names_exists():
    absent = {p for p in named_paths() if not list(ROOT.glob(p))}
    assert absent == set()


def test_a_module_missing_from_the_table_would_be_reported():
    # Negative control: the check above is not vacuous.
    assert "rmp_pin/simulation.py" in named_paths()
    assert "rmp_pin/simulation.py" in source_modules()
    assert not Path("rmp_pin/simulation.py").match("validation/cli/*.py")
