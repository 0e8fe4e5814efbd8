"""The tree checks its own form: every workspace crate depends only on the crates its row of
the crate table of docs/architecture.md allows ("may depend on"; dev-dependencies also on
"its tests may also use"), so an import that runs back up the floors fails here."""

import json
import re
import subprocess

from conftest import ROOT


def _crate_table():
    """{crate folder: (allowed, allowed in tests)} from the crate table of docs/architecture.md."""
    rows = {}
    text = (ROOT / "docs" / "architecture.md").read_text()
    table = text[text.index("| crate | holds | may depend on |"):]
    for line in table.splitlines()[2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) != 4 or cells[0] == "`tests`":
            continue
        folders = re.findall(r"`([^`]+)`(?:\s*\([^)]*\))?", cells[0])
        names = lambda cell: {n.strip() for n in cell.split(",") if n.strip() not in ("", "-")}
        for folder in folders:
            rows[folder] = (names(cells[2]), names(cells[3]))
    return rows


def _workspace():
    """{crate folder: (package, {dep folder: kinds})} for the workspace's path dependencies."""
    meta = json.loads(subprocess.run(
        ["cargo", "metadata", "--no-deps", "--format-version", "1", "--offline"],
        cwd=ROOT, check=True, capture_output=True, text=True).stdout)
    root = ROOT.resolve()
    folder_of = {}
    for p in meta["packages"]:
        folder_of[p["name"]] = str(
            (ROOT / p["manifest_path"]).resolve().parent.relative_to(root))
    out = {}
    for p in meta["packages"]:
        deps = {}
        for d in p["dependencies"]:
            if d.get("path") and d["name"] in folder_of:
                deps.setdefault(folder_of[d["name"]], set()).add(d["kind"] or "normal")
        out[folder_of[p["name"]]] = (p["name"], deps)
    return out


def _allowed_folders(names, table):
    """Crate folders named in a cell: a folder (`modelDescription`, `fmi2-testkit`),
    a package or a short name as the table writes it ("physics", "fmi2-testkit",
    "the other FMU")."""
    out = set()
    for n in names:
        if n == "the other FMU":
            out |= {"fmu-plant", "fmu-controller"}
            continue
        for folder in table:
            if n in (folder, folder.split("/")[-1]):
                out.add(folder)
        out.add(n)
    return out


def test_every_crate_is_in_the_table():
    table = _crate_table()
    crates = _workspace()
    missing = sorted(set(crates) - set(table))
    assert not missing, f"crates missing from the crate table of docs/architecture.md: {missing}"


def _violations(table, crates):
    """Every path dependency that the table does not allow, as `crate (kind) -> dep`."""
    package_to_folder = {pkg: folder for folder, (pkg, _) in crates.items()}
    out = []
    for folder, (pkg, deps) in crates.items():
        allowed, in_tests = table[folder]
        # Cells name crates by folder, short name or package name.
        ok = _allowed_folders({package_to_folder.get(n, n) for n in allowed}, table)
        ok_tests = ok | _allowed_folders({package_to_folder.get(n, n) for n in in_tests}, table)
        for dep, kinds in deps.items():
            for kind in kinds:
                if dep != folder and dep not in (ok_tests if kind == "dev" else ok):
                    out.append(f"{folder} ({kind}) -> {dep}")
    return sorted(out)


def test_dependencies_follow_the_table():
    violations = _violations(_crate_table(), _workspace())
    assert not violations, "dependencies the crate table of docs/architecture.md does not allow:\n" + "\n".join(
        violations)


def test_the_check_catches_an_import_up_the_floors():
    """An invented physics -> study dependency and a testkit -> fmu-plant dev-dependency
    are both reported; the real tree's allowed edges are not."""
    table = _crate_table()
    crates = _workspace()
    pkg, deps = crates["physics"]
    crates["physics"] = (pkg, {**deps, "study": {"normal"}})
    pkg, deps = crates["fmi2-testkit"]
    crates["fmi2-testkit"] = (pkg, {**deps, "fmu-plant": {"dev"}})
    assert _violations(table, crates) == [
        "fmi2-testkit (dev) -> fmu-plant",
        "physics (normal) -> study",
    ]
