"""The case-file reference (every field, its meaning and unit, default and allowed range) as markdown,
from the schema itself: `wcsph-spim cases --fields > docs/case_reference.md` (a test checks the page)."""

from __future__ import annotations

import typing

import annotated_types as at
from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from .schema import Case


def models_in(annotation) -> list[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    found = []
    for arg in typing.get_args(annotation):
        found += models_in(arg)
    return found


def bounds(info) -> str:
    out = []
    for meta in info.metadata:
        for name, sym in (("Gt", ">"), ("Ge", ">="), ("Lt", "<"), ("Le", "<=")):
            if isinstance(meta, getattr(at, name)):
                out.append(f"{sym} {getattr(meta, name.lower())}")
    return ", ".join(out)


def walk(model: type[BaseModel], prefix: str, rows: list, seen: set) -> None:
    for name, info in model.model_fields.items():
        path = f"{prefix}{name}"
        subs = models_in(info.annotation)
        if info.default is PydanticUndefined and info.default_factory is None:
            default = "required"
        elif info.default_factory is not None:
            default = "(section defaults)"
        else:
            default = repr(info.default)
        is_list = typing.get_origin(info.annotation) is list
        rows.append((path + ("[]" if is_list else ""), info.description or "", default, bounds(info)))
        for sub in subs:
            key = (path, sub)
            if key in seen:
                continue
            seen.add(key)
            label = f"{path}[] ({sub.__name__})" if is_list and len(subs) > 1 else (path + ("[]" if is_list else ""))
            walk(sub, label + ".", rows, seen)


def field_reference_markdown() -> str:
    rows: list = []
    walk(Case, "", rows, set())
    lines = ["| field | meaning [unit] | default | allowed |", "|---|---|---|---|"]
    lines += [f"| `{path}` | {desc} | {default} | {rng} |" for path, desc, default, rng in rows]
    return "\n".join(lines) + "\n"
