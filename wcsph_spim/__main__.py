"""`python -m wcsph_spim` is the command line."""

from .cli import app

app()
