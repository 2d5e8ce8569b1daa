"""Comparisons of run histories with reference data (CASES.md, 'Error measures')."""
