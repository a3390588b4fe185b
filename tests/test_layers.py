"""The layout keeps the data flow: lower stages never import higher ones, no module imports a
private name of another module, there are no import circles, the heavy user-interface libraries
stay at the edges, and modules and functions stay small enough to read at once.

Stages, lowest first (a module may import its own subpackage and any lower stage):

    errors, material  <  gear  <  paper  <  contact  <  tooth  <  mesh  <  dynamics  <  housing  <  drivetrain
    <  config | output (peers: neither imports the other)  <  study  <  cli

The checks read the source (AST), so lazy imports inside functions count too.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "geardyn"

LEVEL = {
    "errors": 0, "material": 0, "gear": 1, "paper": 1.5, "contact": 2, "tooth": 3, "mesh": 4,
    "dynamics": 5, "housing": 5.5, "drivetrain": 6, "config": 7, "output": 7, "study": 8, "cli": 9, "__init__": 10,
    "__main__": 10,
}
PEERS = {frozenset({"config", "output"})}
# third-party packages that only one stage may import
EDGE_LIBRARIES = {"pydantic": {"config"}, "matplotlib": {"output"}, "click": {"cli"},
                  "dask": {"study"}, "distributed": {"study"}, "optuna": {"study"}, "numba": {"mesh"}}
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 80


def _modules() -> dict[str, Path]:
    out = {}
    for p in sorted(SRC.rglob("*.py")):
        parts = list(p.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__" and len(parts) > 1:
            parts = parts[:-1]
            name = ".".join(parts) + ".__init__"
        else:
            name = ".".join(parts)
        out[name] = p
    return out


MODULES = _modules()


def _package_of(mod: str) -> str:
    """Dotted package a module lives in ('' for top-level modules)."""
    parts = mod.split(".")
    return ".".join(parts[:-1])


def _stage(mod: str) -> str:
    return mod.split(".")[0]


def _resolve(mod: str, node: ast.ImportFrom) -> str:
    """Absolute module (under geardyn, dotted) an ImportFrom refers to."""
    if node.level == 0:
        name = node.module or ""
        return name[len("geardyn."):] if name.startswith("geardyn.") else ("" if name == "geardyn" else "!" + name)
    base = _package_of(mod).split(".") if _package_of(mod) else []
    if node.level > 1:
        base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(mod: str) -> list[tuple[str, list[str], int]]:
    """(target module under geardyn, imported names, line) for every geardyn import of ``mod``;
    external imports are returned as ('!pkg', names, line)."""
    tree = ast.parse(MODULES[mod].read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            tgt = _resolve(mod, node)
            names = [a.name for a in node.names]
            if tgt.startswith("!"):
                out.append((tgt, names, node.lineno))
                continue
            # "from . import x" / "from .pkg import mod": names that are modules become targets
            plain = []
            for n in names:
                cand = f"{tgt}.{n}" if tgt else n
                if cand in MODULES or f"{cand}.__init__" in MODULES:
                    out.append((cand, [], node.lineno))
                else:
                    plain.append(n)
            if plain or not names:
                out.append((tgt, plain, node.lineno))
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name == "geardyn" or a.name.startswith("geardyn."):
                    out.append((a.name[len("geardyn."):] if "." in a.name else "", [], node.lineno))
                else:
                    out.append(("!" + a.name, [], node.lineno))
    return out


def _module_file(target: str) -> str | None:
    if target in MODULES:
        return target
    if f"{target}.__init__" in MODULES:
        return f"{target}.__init__"
    return None


def _allowed(src: str, dst: str) -> bool:
    s, d = _stage(src), _stage(dst)
    if s == d:
        return True
    if frozenset({s, d}) in PEERS:
        return False
    return LEVEL[d] < LEVEL[s]


@pytest.mark.parametrize("stage", sorted({_stage(m) for m in MODULES}))
def test_stages_import_only_lower_stages(stage):
    bad = []
    for mod in (m for m in MODULES if _stage(m) == stage):
        for tgt, _, line in _imports(mod):
            if tgt.startswith("!") or not tgt:
                continue
            if not _allowed(mod, tgt):
                bad.append(f"{MODULES[mod].relative_to(SRC)}:{line} imports geardyn.{tgt}")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("stage", sorted({_stage(m) for m in MODULES}))
def test_no_private_names_across_modules(stage):
    bad = []
    for mod in (m for m in MODULES if _stage(m) == stage):
        for tgt, names, line in _imports(mod):
            if tgt.startswith("!"):
                continue
            f = _module_file(tgt)
            if f is None or f == mod:
                continue
            for n in names:
                if n.startswith("_"):
                    bad.append(f"{MODULES[mod].relative_to(SRC)}:{line} imports {n} from geardyn.{tgt}")
    assert not bad, "\n".join(bad)


def test_no_import_circles():
    graph = {m: set() for m in MODULES}
    for mod in MODULES:
        for tgt, _, _ in _imports(mod):
            f = _module_file(tgt) if not tgt.startswith("!") else None
            if f is not None and f != mod and not f.endswith("__init__") and not mod.endswith("__init__"):
                graph[mod].add(f)
    # Tarjan-free check: depth-first search for a back edge
    state: dict[str, int] = {}
    cycles = []

    def visit(n: str, path: list[str]) -> None:
        state[n] = 1
        for m in sorted(graph[n]):
            if state.get(m) == 1:
                cycles.append(" -> ".join(path[path.index(m):] + [m]) if m in path else f"{n} -> {m}")
            elif m not in state:
                visit(m, path + [m])
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n, [n])
    assert not cycles, "\n".join(cycles)


@pytest.mark.parametrize("library", sorted(EDGE_LIBRARIES))
def test_edge_libraries_stay_at_the_edges(library):
    bad = []
    for mod in MODULES:
        for tgt, _, line in _imports(mod):
            if tgt.startswith("!") and tgt[1:].split(".")[0] == library and _stage(mod) not in EDGE_LIBRARIES[library]:
                bad.append(f"{MODULES[mod].relative_to(SRC)}:{line} imports {library}")
    assert not bad, "\n".join(bad)


def test_import_geardyn_is_light():
    code = ("import sys, geardyn; heavy = [m for m in ('pydantic', 'matplotlib', 'click', 'dask', 'distributed', "
            "'optuna', 'numba') if m in sys.modules]; "
            "print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "", f"import geardyn pulls in {out}"


def _reason(lines: list[str], lineno: int, kind: str) -> bool:
    """A ``# long {kind}: reason`` comment on the line before or on the def/first line."""
    window = lines[max(lineno - 3, 0): lineno + 1]
    return any(f"# long {kind}:" in ln for ln in window)


def test_modules_are_small():
    bad = []
    for mod, p in MODULES.items():
        lines = p.read_text(encoding="utf-8").splitlines()
        if len(lines) > MAX_MODULE_LINES and not any("# long module:" in ln for ln in lines[:60]):
            bad.append(f"{p.relative_to(SRC)}: {len(lines)} lines")
    assert not bad, "\n".join(bad)


def test_functions_are_small():
    """Functions (docstring excluded) stay under MAX_FUNCTION_LINES unless a ``# long function:``
    comment states why."""
    bad = []
    for mod, p in MODULES.items():
        text = p.read_text(encoding="utf-8")
        lines = text.splitlines()
        for node in ast.walk(ast.parse(text)):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            start = node.body[0].lineno
            body0 = node.body[0]
            if isinstance(body0, ast.Expr) and isinstance(getattr(body0, "value", None), ast.Constant) \
                    and isinstance(body0.value.value, str):
                start = body0.end_lineno + 1
            n = node.end_lineno - start + 1
            first = node.decorator_list[0].lineno if node.decorator_list else node.lineno
            if n > MAX_FUNCTION_LINES and not _reason(lines, first - 1, "function"):
                bad.append(f"{p.relative_to(SRC)}:{node.lineno} {node.name}: {n} lines")
    assert not bad, "\n".join(bad)


STAGES = ("gear", "contact", "tooth", "mesh", "dynamics", "housing", "drivetrain", "config", "output", "study")


@pytest.mark.parametrize("stage", STAGES)
def test_stage_packages_state_what_they_take_and_give(stage):
    """Each stage package has a docstring that says what it takes and gives, and exports its
    public names in ``__all__`` (each of which resolves)."""
    import importlib

    mod = importlib.import_module(f"geardyn.{stage}")
    doc = (mod.__doc__ or "").lower()
    assert len(doc) > 200 and "take" in doc and "give" in doc, f"geardyn.{stage}: docstring"
    assert mod.__all__ and all(hasattr(mod, n) for n in mod.__all__)


def test_public_api_resolves():
    import geardyn

    missing = [n for n in geardyn.__all__ if getattr(geardyn, n, None) is None]
    assert not missing


# ----------------------------------------------------------------------------- error names
NUMERICAL_STAGES = ("gear", "contact", "tooth", "mesh", "dynamics", "housing", "drivetrain", "output")
ERROR_CALLS = {"GeardynInputError", "check_number", "require_finite", "require_positive"}
# The unit suffixes of the input file's keys (mm, um, deg, N m, GPa, rpm, kg, N/m, N s/m, Hz, 1/s...).
# The SI-suffixed argument names of geardyn.contact.hertz (load_N, E1_Pa, radii1_m, angle_rad) are
# the API's own names, in SI, and pass.
UNIT_SUFFIX = re.compile(r"_(mm|um|deg|Nm|GPa|MPa|kN|rpm|kg|kgm2|N_per|Ns|m_s|Hz|per_s|arcsec)(?![A-Za-z])")
FILE_TABLE = re.compile(r"^(operating|dynamics)\.|(^|\.)shaft\[|^shaft\.(gear|bearing|disk)\b"
                        r"|\[\[?(pair|pinion|wheel|operating|mesh_model|shaft|dynamics)\]")
PHYSICAL_NAMES = {
    # The API's own names, whose unit is part of the API: rotational speeds are given in rpm
    # (OperatingPoint.speed_rpm, DynamicsSettings.speed_rpm, the speed_rpm argument of
    # modal_analysis / run_dynamics / modes).
    "speed_rpm",
    # ... and lists of them (the speeds_rpm argument of dynamics_sweep / campbell).
    "speeds_rpm",
}


def _literal(node: ast.expr) -> str | None:
    """The text of a string literal, an f-string with ``{}`` for its fields, else None."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return "".join(v.value if isinstance(v, ast.Constant) else "{}" for v in node.values)
    return None


def _file_terms(field: str) -> str | None:
    """Why ``field`` names a file key or a command-line option rather than a physical quantity."""
    if field.startswith("--"):
        return "a command-line option"
    if FILE_TABLE.search(field):
        return "a table of the input file"
    for part in re.split(r"[.\s/,]+", field):
        name = part.split("[")[0]
        if name not in PHYSICAL_NAMES and UNIT_SUFFIX.search(name):
            return "a unit suffix"
    return None


def test_file_terms_detector():
    for field in ("pinion.bore_diameter_mm", "{}.modification.tip_relief_um", "pair.helix_angle_deg",
                  "operating.torque_Nm", "dynamics.steps_per_mesh_period", "shaft[{}].gear", "shaft.gear", "--speeds",
                  "shaft.youngs_modulus_GPa", "disk.density_kg_m3", "damping.f1_Hz", "{}.stiffness_N_per_m[{}]"):
        assert _file_terms(field), field
    for field in ("pinion.bore_diameter", "torque", "settings.speed_rpm", "speeds_rpm", "mesh_model.slices",
                  "{}.modification.topography.roll_distance", "roll", "eps_alpha", "bearing[{}].z"):
        assert _file_terms(field) is None, field


@pytest.mark.parametrize("stage", NUMERICAL_STAGES)
def test_numerics_name_physical_quantities(stage):
    """The errors of the numerical stages name a physical quantity (an API attribute path or a
    plain description, in SI), never an input-file key, table or command-line option; only
    :mod:`geardyn.config` and :mod:`geardyn.cli` translate them."""
    bad = []
    for mod, p in MODULES.items():
        if _stage(mod) != stage:
            continue
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Call):
                continue
            fn = node.func.id if isinstance(node.func, ast.Name) else getattr(node.func, "attr", None)
            if fn not in ERROR_CALLS:
                continue
            arg = node.args[0] if node.args else next((k.value for k in node.keywords if k.arg == "field"), None)
            field = None if arg is None else _literal(arg)
            why = None if field is None else _file_terms(field)
            if why:
                bad.append(f"{p.relative_to(SRC)}:{node.lineno} {field!r}: {why}")
    assert not bad, "\n".join(bad)
