"""Read a case file, apply `--set dotted.path=value` overrides, validate, and explain errors.

Every failure is a `CaseError` whose message names the file, the field path, the value given and
what is allowed, so the command line can print it and exit 2 without a traceback.
"""

from __future__ import annotations

import hashlib
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import annotated_types as at
import yaml
from pydantic import BaseModel, ValidationError

from .schema import Case, case_warnings
from ..errors import CaseError


@dataclass(frozen=True)
class LoadedCase:
    case: Case
    path: Path
    sha256: str
    overrides: tuple[str, ...] = ()
    warnings: list[str] = field(default_factory=list)

    @property
    def directory(self) -> Path:
        return self.path.parent


def parse_override(text: str) -> tuple[list[str], Any]:
    """'a.b.0.c=value' -> (['a', 'b', '0', 'c'], value parsed as a YAML scalar)."""
    if "=" not in text:
        raise CaseError(f"--set {text!r}: expected dotted.path=value")
    path, raw = text.split("=", 1)
    keys = path.strip().split(".")
    if not path.strip() or any(not k for k in keys):
        raise CaseError(f"--set {text!r}: the path {path!r} has an empty part")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError as exc:
        raise CaseError(f"--set {text!r}: the value is not valid YAML ({exc.__class__.__name__})") from None
    return keys, value


def apply_override(data: dict, text: str) -> None:
    keys, value = parse_override(text)
    node: Any = data
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        where = ".".join(keys[: depth + 1])
        if isinstance(node, list):
            try:
                index = int(key)
            except ValueError:
                raise CaseError(f"--set {text!r}: {where}: '{key}' must be a list index") from None
            if not -len(node) <= index < len(node):
                raise CaseError(f"--set {text!r}: {where}: index {index} is out of range "
                                f"(the list has {len(node)} entries)")
            if last:
                node[index] = value
            else:
                node = node[index]
        elif isinstance(node, dict):
            if last:
                node[key] = value
            else:
                if node.get(key) is None:
                    node[key] = {}
                node = node[key]
        else:
            raise CaseError(f"--set {text!r}: {'.'.join(keys[:depth])} is a value, not a section")


def _field_info(model: type[BaseModel], loc: tuple) -> Any:
    """Walk the schema along an error location to the FieldInfo it names, if any."""
    current: Any = model
    info = None
    for part in loc:
        if isinstance(part, int):
            continue
        if isinstance(current, type) and issubclass(current, BaseModel) and part in current.model_fields:
            info = current.model_fields[part]
            current = _inner_model(info.annotation)
        else:
            return info if part == loc[-1] else None
    return info


def _inner_model(annotation: Any) -> Any:
    """The first model an annotation can hold, or None."""
    models = _models_in(annotation)
    return models[0] if models else None


def _allowed(info: Any) -> str:
    if info is None:
        return ""
    bounds = []
    for meta in info.metadata:
        for attr, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
            if isinstance(meta, getattr(at, attr.capitalize())):
                bounds.append(f"{sym} {getattr(meta, attr)}")
    text = info.description or ""
    if bounds:
        text = f"{text}; allowed {' and '.join(bounds)}" if text else f"allowed {' and '.join(bounds)}"
    return text


def _models_in(annotation: Any) -> list:
    """Every model an annotation can hold (the members of a union, through lists and Optional)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models_in(arg)]


def _fields_at(loc: tuple) -> list[str]:
    """The field names of the section an error location ends in; a union's member is picked by the
    tag pydantic puts in the location (a probe's or a motion's kind)."""
    models: list = [Case]
    for part in loc:
        if isinstance(part, int):
            continue
        tagged = [m for m in models if "kind" in m.model_fields and part in typing.get_args(m.model_fields["kind"].annotation)]
        if tagged:
            models = tagged
            continue
        owner = next((m for m in models if part in m.model_fields), None)
        if owner is None:
            return []
        models = _models_in(owner.model_fields[part].annotation)
    return list(models[0].model_fields) if len(models) == 1 else []


def _unknown_field(loc: tuple) -> str:
    """'no such field' with the nearest names the section has (a misspelt key is never ignored)."""
    import difflib

    names = _fields_at(loc[:-1])
    near = difflib.get_close_matches(str(loc[-1]), names, n=3, cutoff=0.5)
    if near:
        return f"no such field; did you mean {' or '.join(repr(n) for n in near)}?"
    return "no such field" + (f" (the section has {', '.join(names)})" if names else "")


def format_validation_error(exc: ValidationError, source: str, override_paths: set[str]) -> str:
    lines = [f"{source}: the case is not valid ({exc.error_count()} error{'s' * (exc.error_count() > 1)}):"]
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p in ("pressure", "front_position")))
        path = ".".join(str(p) for p in loc) or "(top level)"
        origin = " (from --set)" if path in override_paths else ""
        given = err.get("input")
        given_text = "" if isinstance(given, dict) else f" = {given!r}"
        msg = err["msg"].removeprefix("Value error, ")
        allowed = _allowed(_field_info(Case, loc))
        if err["type"] == "extra_forbidden":
            msg, allowed = _unknown_field(err["loc"]), ""
        lines.append(f"  {path}{given_text}{origin}: {msg}" + (f" [{allowed}]" if allowed else ""))
    return "\n".join(lines)


def load_case(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> LoadedCase:
    path = Path(path)
    if not path.is_file():
        raise CaseError(f"{path}: no such case file")
    raw = path.read_bytes()
    try:
        data = yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise CaseError(f"{path}: not valid YAML{where}: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(data, dict):
        raise CaseError(f"{path}: a case file must be a mapping of sections (fluid, tank, ...)")
    override_paths = set()
    for text in overrides:
        apply_override(data, text)
        override_paths.add(text.split("=", 1)[0].strip())
    try:
        case = Case.model_validate(data)
    except ValidationError as exc:
        raise CaseError(format_validation_error(exc, str(path), override_paths)) from None
    digest = hashlib.sha256(raw + "\n".join(overrides).encode()).hexdigest()
    return LoadedCase(case=case, path=path.resolve(), sha256=digest, overrides=tuple(overrides),
                      warnings=case_warnings(case))


def resolved_yaml(case: Case) -> str:
    return yaml.safe_dump(case.model_dump(mode="json"), sort_keys=False, allow_unicode=True)
