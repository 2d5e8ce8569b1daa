from tests.conftest import ROOT


def test_case_reference_in_docs_matches_the_schema():
    from wcsph_spim.case.field_reference import field_reference_markdown

    assert (ROOT / "docs" / "case_reference.md").read_text() == field_reference_markdown(), \
        "regenerate: .venv/bin/wcsph-spim cases --fields > docs/case_reference.md"


def _project_text_files():
    for top in ("README.md", "VALIDATION.md", "BENCHMARKS.md", "Makefile", "pyproject.toml"):
        yield ROOT / top
    for folder in ("docs", "wcsph_spim", "scripts", "tests", ".ci"):
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and path.suffix in (".md", ".py", ".yaml", ".csv", ".txt", "") and "__pycache__" not in path.parts:
                yield path


def test_the_repository_stands_alone_nothing_points_outside_it():
    """Whoever clones the repository has only the repository: no file of the project may point to the
    steering folder beside it."""
    outside = "../" + "shared"          # split so that this file does not name it itself
    offenders = [str(p.relative_to(ROOT)) for p in _project_text_files() if outside in p.read_text(errors="ignore")]
    assert offenders == []


def test_every_relative_link_in_the_docs_resolves():
    import re

    broken = []
    for page in [ROOT / "README.md", ROOT / "VALIDATION.md", ROOT / "BENCHMARKS.md", *(ROOT / "docs").glob("*.md")]:
        for target in re.findall(r"\]\(([^)#\s]+)", page.read_text()):
            if "://" in target:
                continue
            if not (page.parent / target).exists():
                broken.append(f"{page.name}: {target}")
    assert broken == []


def test_validation_opens_with_the_table_of_the_last_validation_report():
    """VALIDATION.md's opening table is what `make validate` wrote from its runs
    (tests/validation/last_report.json), not edited by hand."""
    import json

    from tests.validation.report import LAST, block, page_block

    rows = json.loads(LAST.read_text())
    assert rows and all(r["met"] in ("yes", "no") for r in rows), "a bar test erred in the last report"
    assert page_block((ROOT / "VALIDATION.md").read_text()) == block(rows), \
        "run `make validate` (it writes the table), or `python -m tests.validation.report tests/validation/last_report.json`"


def test_the_readme_reads_on_a_screen_no_line_longer_than_200_characters():
    long = [n for n, line in enumerate((ROOT / "README.md").read_text().splitlines(), 1) if len(line) > 200]
    assert long == [], f"README.md lines {long}: move long reference rows to docs/usage.md"
