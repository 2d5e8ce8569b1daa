import subprocess
import sys

from tests.conftest import ROOT


def test_case_reference_in_docs_matches_the_schema():
    generated = subprocess.run([sys.executable, str(ROOT / "scripts" / "case_reference.py")],
                               capture_output=True, text=True, check=True).stdout
    assert (ROOT / "docs" / "case_reference.md").read_text() == generated, \
        "regenerate: .venv/bin/python scripts/case_reference.py > docs/case_reference.md"
