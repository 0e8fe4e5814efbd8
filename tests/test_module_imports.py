"""The tree checks its own form, inside each crate: no file imports from a file that imports
from it (a type owned by the wrong side), except an error type's `#[from]` conversion of
the other file's error. Imports are the `crate::` paths of code (comments left out), at
the granularity of files (a `mod.rs` or `lib.rs` is its folder's module)."""

import re

from conftest import ROOT


def _modules(src):
    """{module path: set of module paths it names through `crate::`} for one crate."""
    files = {}
    for f in src.rglob("*.rs"):
        parts = list(f.relative_to(src).with_suffix("").parts)
        if parts[-1] in ("mod", "lib", "main"):
            parts = parts[:-1]
        code = "\n".join(l for l in f.read_text().splitlines() if not l.strip().startswith("//"))
        named = set(re.findall(r"crate::((?:[a-z_0-9]+::)*[a-z_0-9]+)", code))
        for group in re.findall(r"use crate::\{([^;]*)\}", code, re.S):
            for item in re.split(r",\s*", group):
                item = item.strip().split("::{")[0].split(" ")[0]
                if item:
                    named.add(item)
        files["::".join(parts)] = (f, code, named)
    mods = set(files)

    def resolve(path):
        parts = path.split("::")
        for k in range(len(parts), 0, -1):
            if "::".join(parts[:k]) in mods:
                return "::".join(parts[:k])
        return None

    return {m: (f, code, {resolve(n) for n in named} - {None, m, ""})
            for m, (f, code, named) in files.items()}


def _is_error_from(code, other):
    """Whether `code` names `other` only in `#[from]` conversions (an error enum's)."""
    named = len(re.findall(r"crate::" + re.escape(other) + r"\b", code))
    converted = len(re.findall(r"#\[from\]\s*crate::" + re.escape(other) + r"\b", code))
    return named > 0 and named == converted


def mutual_imports(root):
    out = []
    for src in sorted(list(root.glob("*/src")) + list(root.glob("*/*/src"))):
        graph = _modules(src)
        for a, (fa, code_a, deps_a) in sorted(graph.items()):
            for b in sorted(deps_a):
                fb, code_b, deps_b = graph[b]
                if a < b and a in deps_b:
                    if _is_error_from(code_a, b) or _is_error_from(code_b, a):
                        continue
                    out.append(f"{fa.relative_to(root)} <-> {fb.relative_to(root)}")
    return out


def test_no_two_files_of_a_crate_import_from_each_other():
    assert mutual_imports(ROOT) == []


def test_the_check_finds_a_mutual_import(tmp_path):
    src = tmp_path / "demo" / "src"
    src.mkdir(parents=True)
    (src / "lib.rs").write_text("pub mod a;\npub mod b;\npub mod error;\n")
    (src / "a.rs").write_text("use crate::b::B;\npub struct A;\n")
    (src / "b.rs").write_text("// crate::a in a comment is no import\nuse crate::a::A;\npub struct B;\n")
    (src / "error.rs").write_text("pub enum E { A(#[from] crate::a::AError) }\n")
    (src / "a.rs").write_text("use crate::b::B;\nuse crate::error::E;\npub struct A;\n")
    assert mutual_imports(tmp_path) == ["demo/src/a.rs <-> demo/src/b.rs"]
