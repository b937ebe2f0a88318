"""Writes the type stubs of facies._facies from the built module: pybind11 puts each function's
signature (with the C++ types mapped to Python's) and the docstring written from the headers'
comments into __doc__; this turns them into a .pyi file (no pybind11-stubgen in Debian).

    python3 python/stubgen.py OUT.pyi      (with the built package on PYTHONPATH)
"""

import os
import re
import sys

# This folder holds the source package facies/ (without the built module): import the built one.
_here = os.path.dirname(os.path.abspath(__file__))
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != _here]
import facies._facies as ext  # noqa: E402

MODULE = "facies._facies."
SIMPLE_DEFAULT = re.compile(r"^(None|True|False|-?[0-9.eE+-]+|'[^']*'|\"[^\"]*\"|\[\]|nan)$")
UNKNOWN = []


def clean_type(text):
    text = text.replace(MODULE, "")
    text = re.sub(r"numpy\.ndarray\[numpy\.(\w+)(\[[^\]]*\])?(, flags\.[\w]+)*\]",
                  r"numpy.typing.NDArray[numpy.\1]", text)
    text = text.replace("os.PathLike", "Union[str, os.PathLike]")
    if text in ("object", "handle"):
        return "Any"
    if "::" in text or "<" in text:
        UNKNOWN.append(text)
        return "Any"
    return text


def split_top(text, sep=","):
    parts, depth, current = [], 0, ""
    for ch in text:
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == sep and depth == 0:
            parts.append(current.strip())
            current = ""
        else:
            current += ch
    if current.strip():
        parts.append(current.strip())
    return parts


def clean_param(param):
    name, _, rest = param.partition(":")
    name = name.strip()
    if not rest:
        return name
    annotation, eq, default = rest.partition("=")
    annotation = clean_type(annotation.strip())
    default = default.strip()
    if default == "None" and annotation != "Any":
        annotation = f"Optional[{annotation}]"
    out = f"{name}: {annotation}"
    if eq:
        out += " = " + (default if SIMPLE_DEFAULT.match(default) and default != "nan" else "...")
    return out


def parse_signature(line):
    """'name(a: int, b: str = 1) -> float' -> ('name', ['a: int', ...], 'float')."""
    match = re.match(r"^(\w+)\((.*)\)(?: -> (.*))?$", line.strip())
    if not match:
        return None
    name, params, ret = match.groups()
    return name, [clean_param(p) for p in split_top(params)], clean_type(ret or "None")


def signatures_and_doc(func):
    doc = func.__doc__ or ""
    lines = doc.split("\n")
    if len(lines) > 1 and lines[1].strip() == "Overloaded function.":
        sigs, text = [], []
        for block in "\n".join(lines[2:]).split("\n\n"):
            block = block.strip()
            first = re.match(r"^\d+\. (.*)", block.split("\n")[0]) if block else None
            if first:
                sigs.append(parse_signature(first.group(1)))
                rest = "\n".join(block.split("\n")[1:]).strip()
                if rest:
                    text.append(rest)
            elif block:
                text.append(block)
        return [s for s in sigs if s], "\n\n".join(text)
    sig = parse_signature(lines[0]) if lines else None
    return ([sig] if sig else []), "\n".join(lines[1:]).strip()


def docstring(text, indent):
    if not text:
        return ""
    text = text.replace('"""', "'''").replace("\\", "\\\\")
    body = "\n".join((indent + l) if l.strip() else "" for l in text.split("\n"))
    return f'{indent}"""{body.lstrip()}\n{indent}"""\n' if "\n" in text else f'{indent}"""{text}"""\n'


def emit_function(out, func, indent, decorator=None, name=None):
    sigs, doc = signatures_and_doc(func)
    if not sigs:
        if name == "__init__":
            return  # no constructor from Python
        sigs = [(name or func.__name__, ["*args", "**kwargs"], "Any")]
    for sig in sigs:
        fname, params, ret = sig
        if decorator:
            out.append(f"{indent}@{decorator}\n")
        if len(sigs) > 1:
            out.append(f"{indent}@overload\n")
        out.append(f"{indent}def {name or fname}({', '.join(params)}) -> {ret}:\n")
        out.append(docstring(doc, indent + "    ") or f"{indent}    ...\n")


def emit_property(out, prop_name, prop, indent):
    match = re.match(r"^\((.*)\)(?: -> (.*))?$", (prop.fget.__doc__ or "").split("\n")[0].strip())
    ret = clean_type(match.group(2) or "None") if match else "Any"
    doc = (prop.__doc__ or "").strip()
    out.append(f"{indent}@property\n{indent}def {prop_name}(self) -> {ret}:\n")
    out.append(docstring(doc, indent + "    ") or f"{indent}    ...\n")
    if prop.fset is not None:
        match = re.match(r"^\((.*)\)", (prop.fset.__doc__ or "").split("\n")[0].strip())
        params = split_top(match.group(1)) if match else []
        value = "value: " + clean_type(params[-1].partition(":")[2].strip()) if len(params) > 1 else "value: Any"
        out.append(f"{indent}@{prop_name}.setter\n{indent}def {prop_name}(self, {value}) -> None: ...\n")


def emit_class(out, cls):
    bases = "ValueError" if issubclass(cls, Exception) else ""
    out.append(f"class {cls.__name__}({bases}):\n")
    if cls.__doc__ and not issubclass(cls, Exception):
        out.append(docstring(cls.__doc__, "    "))
    body_start = len(out)
    for key, value in cls.__dict__.items():
        if key.startswith("__") and key not in ("__init__", "__len__", "__eq__", "__copy__",
                                                 "__deepcopy__"):
            continue
        if isinstance(value, property):
            emit_property(out, key, value, "    ")
        elif isinstance(value, staticmethod):
            emit_function(out, value.__func__, "    ", "staticmethod", key)
        elif callable(value):
            emit_function(out, value, "    ", None, key)
    if len(out) == body_start and not (cls.__doc__ and not issubclass(cls, Exception)):
        out.append("    ...\n")
    out.append("\n")


def main(path):
    out = [
        '"""Type stubs of facies._facies, generated by python/stubgen.py from the module."""\n\n',
        "import os\nfrom typing import Any, Callable, Dict, List, Optional, Tuple, Union, overload\n\n",
        "import numpy\nimport numpy.typing\n\n",
    ]
    for name, value in ext.__dict__.items():
        if name.startswith("_") and name != "__version__":
            continue  # private: the benchmark helpers
        if isinstance(value, type):
            emit_class(out, value)
        elif callable(value):
            emit_function(out, value, "", None, name)
            out.append("\n")
        elif isinstance(value, (bool, int, float, str)):
            out.append(f"{name}: {type(value).__name__}\n\n")
    if UNKNOWN:
        sys.stderr.write("stubgen: C++ types without a Python name: %s\n" % sorted(set(UNKNOWN)))
        sys.exit(1)
    with open(path, "w", encoding="utf-8") as f:
        f.write("".join(out).rstrip() + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
