"""Python-side helpers of the grft package: result objects and signatures
built from the C++ declared schema (so help() shows every keyword with its
default, and no default is typed twice)."""
import inspect

import numpy as _np


class Result:
    """A result: its fields are attributes (NumPy arrays for series), and
    to_dict() gives them as a dict (nested results as dicts)."""

    def __init__(self, fields, kind="Result"):
        object.__setattr__(self, "_fields", dict(fields))
        object.__setattr__(self, "_kind", kind)

    def __getattr__(self, name):
        try:
            return self._fields[name]
        except KeyError:
            raise AttributeError(f"{self._kind} has no field '{name}' (fields: {', '.join(self._fields)})") from None

    def __setattr__(self, name, value):
        raise AttributeError(f"{self._kind} is read-only")

    def __dir__(self):
        return list(self._fields) + ["to_dict"]

    def keys(self):
        return self._fields.keys()

    def __getitem__(self, name):
        return self._fields[name]

    def to_dict(self):
        def plain(v):
            if isinstance(v, Result):
                return v.to_dict()
            if isinstance(v, dict):
                return {k: plain(x) for k, x in v.items()}
            return v
        return {k: plain(v) for k, v in self._fields.items()}

    def __repr__(self):
        shown = []
        for k, v in self._fields.items():
            if isinstance(v, _np.ndarray):
                shown.append(f"{k}=<array {v.shape}>")
            elif isinstance(v, (dict, list, Result)):
                shown.append(f"{k}=...")
            else:
                shown.append(f"{k}={v!r}")
        return f"<grft.{self._kind} " + ", ".join(shown) + ">"


def wrap(cfunc, name, positional, fields, doc, kind=None, extra=()):
    """A Python function calling cfunc(*args, **kwargs) whose signature lists
    `positional` names ("name" or ("name", default)) and then every declared keyword (fields: the
    [(keyword, type, default_text, doc, allowed)] of the C++ schema, plus
    `extra` ones written the same way), so help() shows them with their
    defaults; the C++ side checks them (and refuses unknown ones)."""
    params = []
    for p in positional:  # "name", or ("name", default)
        name, default = (p, inspect.Parameter.empty) if isinstance(p, str) else p
        params.append(inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD, default=default))
    lines = []
    seen = {p if isinstance(p, str) else p[0] for p in positional}
    for key, typ, default, fdoc, allowed in list(fields) + list(extra):
        if key in seen:
            continue
        seen.add(key)
        params.append(inspect.Parameter(key, inspect.Parameter.KEYWORD_ONLY, default=_default(typ, default)))
        more = f" ({allowed})" if allowed else ""
        lines.append(f"    {key}: {fdoc}{more}")

    def f(*args, **kwargs):
        out = cfunc(*args, **kwargs)
        if kind and isinstance(out, dict):
            return Result(out, kind)
        return out

    f.__name__ = name
    f.__qualname__ = name
    f.__signature__ = inspect.Signature(params)
    f.__doc__ = doc.strip() + ("\n\nKeyword arguments:\n" + "\n".join(lines) if lines else "")
    return f


def _default(typ, text):
    if typ in ("number", "optional number"):
        try:
            return float(text)
        except ValueError:
            return None
    if typ == "integer":
        try:
            return int(text)
        except ValueError:
            return None
    if typ == "boolean":
        return text == "true"
    if typ == "numbers":
        return tuple(float(x) for x in text.split(",") if x)
    return text
