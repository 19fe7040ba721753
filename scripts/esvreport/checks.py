"""The shape of a hand-editable JSON file, checked before a page reads it: a wrong one is one
ReportError naming the file and the field."""

from . import ReportError

_KINDS = {"object": dict, "array": list, "string": str, "number": (int, float), "bool": bool}


def require(obj, path, fields, where=""):
    """Checks a hand-editable JSON file against what the report reads from it: `fields` maps a
    key to a kind ("object", "array", "string", "number", "bool"; "number?" may also be null, a
    trailing "[]" names an array of that kind). Raises ReportError naming the file and field."""
    if not isinstance(obj, dict):
        raise ReportError(f"{path}: {where or 'top level'}: must be a JSON object")
    for key, kind in fields.items():
        field = f"{where}.{key}" if where else key
        if key not in obj:
            raise ReportError(f"{path}: {field}: missing")
        v = obj[key]
        optional = kind.endswith("?")
        base = kind.rstrip("?")
        items = base.endswith("[]")
        base = base[:-2] if items else base
        values = v if items else [v]
        if items and not isinstance(v, list):
            raise ReportError(f"{path}: {field}: must be an array, got {type(v).__name__}")
        for k, x in enumerate(values):
            if x is None and optional:
                continue
            ok = isinstance(x, _KINDS[base]) and not (base == "number" and isinstance(x, bool))
            if not ok and base == "number" and x in ("inf", "-inf"):
                ok = True
            if not ok:
                at = f"{field}[{k}]" if items else field
                raise ReportError(f"{path}: {at}: must be {'a' if base != 'object' else 'an'} "
                                  f"{base}, got {type(x).__name__}")
    return obj


def optional(obj, path, fields, where=""):
    """require() for the keys of `fields` that obj has (the others the report does without)."""
    if not isinstance(obj, dict):
        raise ReportError(f"{path}: {where or 'top level'}: must be a JSON object")
    return require(obj, path, {k: v for k, v in fields.items() if k in obj}, where)
