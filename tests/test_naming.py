"""One unit-suffix convention: ``_mps``, ``_mps2``, ``_radps``, never ``_m_s`` or ``_rad_s``."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OTHER_SPELLING = re.compile(r"\b\w+_(?:m_s2?|rad_s2?)\b")


def names_with_the_other_spelling(text: str) -> set[str]:
    return set(OTHER_SPELLING.findall(text))


def test_no_source_file_spells_a_unit_suffix_the_other_way():
    found = {
        str(path.relative_to(ROOT)): sorted(names_with_the_other_spelling(path.read_text("utf-8")))
        for package in ("rmp_pin", "controllers", "validation", "benchmarks", "examples")
        for path in sorted((ROOT / package).rglob("*.py"))
    }
    assert {path: names for path, names in found.items() if names} == {}


def test_the_check_finds_the_other_spelling():
    assert names_with_the_other_spelling("speed_m_s = omega_rad_s + g_m_s2") == {
        "speed_m_s",
        "omega_rad_s",
        "g_m_s2",
    }
    assert names_with_the_other_spelling("speed_mps, omega_radps, gravity_mps2") == set()
