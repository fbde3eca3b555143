from pathlib import Path

import pytest

from bogie.linear.parameters import markdown_table

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_parameter_table_in_the_docs_is_the_generated_one():
    assert markdown_table() in (DOCS / "parameters.md").read_text(encoding="utf-8"), (
        "docs/parameters.md is out of date: paste the output of `bogie params --markdown`"
    )


def test_the_readme_python_example_runs(tmp_path, monkeypatch, capsys):
    import re

    import matplotlib

    matplotlib.use("Agg")
    readme = (DOCS.parent / "README.md").read_text(encoding="utf-8")
    code = re.search(r"## In Python\n\n```python\n(.*?)```", readme, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "333.2 km/h" in out and "517.0 km/h" in out and "completed 0.0129" in out
    assert (tmp_path / "root_locus.png").exists()


# --- the user guide ------------------------------------------------------------------------------

GUIDE = DOCS / "user-guide.md"


def test_parameter_table_in_the_user_guide_is_the_generated_one():
    assert markdown_table() in GUIDE.read_text(encoding="utf-8"), (
        "docs/user-guide.md is out of date: paste the output of `bogie params --markdown`"
    )


def test_the_plausible_ranges_in_the_user_guide_are_the_shipped_ones():
    from bogie.calibration import plausible_ranges_table

    assert plausible_ranges_table() in GUIDE.read_text(encoding="utf-8"), (
        "docs/user-guide.md is out of date: paste bogie.calibration.plausible_ranges_table()")


def test_the_user_guide_lists_every_command():
    import argparse

    from bogie.cli import build_parser

    subparsers = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    guide = GUIDE.read_text(encoding="utf-8")
    missing = [name for name in subparsers.choices if f"`bogie {name}" not in guide]
    assert not missing, f"docs/user-guide.md does not describe: {missing}"


def test_the_user_guide_links_resolve_and_its_prose_lines_are_short():
    import re

    guide = GUIDE.read_text(encoding="utf-8")
    for target in re.findall(r"\]\(([^)#:]+\.md)(?:#[^)]*)?\)", guide):
        assert (DOCS / target).is_file(), f"docs/user-guide.md links to a missing {target}"
    long = [n for n, line in enumerate(guide.splitlines(), 1) if len(line) > 100 and not line.startswith("|")]
    assert not long, f"docs/user-guide.md: lines longer than 100 characters: {long}"


def test_the_user_guide_python_examples_run(tmp_path, monkeypatch, capsys):
    import re

    import matplotlib

    matplotlib.use("Agg")
    section = GUIDE.read_text(encoding="utf-8").split("## In Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) >= 8
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for block in blocks:  # one namespace: the examples build on each other
        exec(compile(block, "docs/user-guide.md", "exec"), namespace)
    out = capsys.readouterr().out
    # the numbers quoted in the guide's comments
    for expected in ["125000.0", "333.2 km/h", "found 517.0", "zeta_max = -0.1577", "6.46 True",
                     "[-0.2057 -0.1577 -0.0113]", "(30, 16)", "-0.1504 1.41e+09", "-0.0607 -2.6",
                     "[-0.158 -0.096 -0.061 -0.027]", "401.5 km/h", "delay 15 ms: 401.5 km/h", "30 0.129", "completed 0.0129",
                     "completed 4.9e-07", "amplitude vanished (Hopf point) 43", "245.97 333.2"]:
        assert expected in out, f"the user guide's example no longer prints {expected!r}"
    assert (tmp_path / "root_locus.png").exists() and (tmp_path / "my_bogie.toml").exists()


# --- the API reference (pdoc) --------------------------------------------------------------------

def _public_modules() -> list[str]:
    """``bogie`` and every module of it without a part with a leading underscore (what the API
    reference shows), found from the files (the package's own walk is what the script uses)."""
    from pathlib import Path

    import bogie

    root = Path(bogie.__file__).parent
    names = {".".join(("bogie", *p.relative_to(root).with_suffix("").parts)).removesuffix(".__init__")
             for p in root.rglob("*.py")}
    return sorted(n for n in names if not any(part.startswith("_") for part in n.split(".")))


def test_the_api_reference_builds_and_shows_the_main_entry_points(tmp_path):
    import os
    import subprocess
    import sys

    pytest.importorskip("pdoc", reason="the docs extra: pip install '.[docs]'")
    out = tmp_path / "api"
    script = DOCS.parent / "scripts" / "build-api-docs.sh"
    subprocess.run(["bash", str(script), str(out)], check=True, capture_output=True, text=True,
                   env={**os.environ, "PYTHON": sys.executable})
    assert (out / "index.html").is_file()
    for module in _public_modules():
        assert (out / (module.replace(".", "/") + ".html")).is_file(), f"no page for {module}"
    entry_points = {
        "bogie": ["BogieParameters", "LinearModel", "critical_speed", "modal_analysis", "zeta_max",
                  "root_locus"],
        "bogie.delay": ["delayed_index", "delayed_root_locus"],
        "bogie.design.optimize": ["optimize_gains"],
        "bogie.nonlinear": ["simulate", "simulate_many", "ContactGeometry"],
        "bogie.nonlinear.continuation": ["continue_branch", "periodic_orbit"],
    }
    for module, names in entry_points.items():
        page = (out / (module.replace(".", "/") + ".html")).read_text(encoding="utf-8")
        for name in names:
            assert f'id="{name}"' in page, f"{module}.{name} is not in the API reference"


def test_every_public_function_and_class_has_a_docstring():
    """What the API reference shows: the names in a module's ``__all__``, or else its public names
    defined in it (pdoc's rule). A class needs a docstring of its own: not inherited, and not the
    signature that ``dataclasses`` writes in place of a missing one."""
    import importlib

    pdoc_doc = pytest.importorskip("pdoc.doc", reason="the docs extra: pip install '.[docs]'")
    missing = []
    checked = 0
    for name in _public_modules():
        importlib.import_module(name)
        module = pdoc_doc.Module.from_name(name)
        for member in module.members.values():
            if member.name.startswith("_") or not isinstance(member, (pdoc_doc.Function, pdoc_doc.Class)):
                continue
            checked += 1
            own = member.obj.__dict__.get("__doc__") if isinstance(member, pdoc_doc.Class) else member.obj.__doc__
            if not member.docstring.strip() or not (own or "").strip():
                missing.append(f"{name}.{member.name}")
    assert checked > 100
    assert not missing, f"public objects without a docstring ({len(missing)}): {', '.join(missing)}"


def test_the_compiled_modules_stub_names_every_public_name():
    # python/bogie/_core/*.pyi (pybind11-stubgen: a package stub, one file per submodule) is what
    # editors and type checkers see: it must name every public name of every submodule, and no
    # name the bindings no longer have.
    import ast
    import types

    from bogie import _core

    stubs = Path(__file__).parents[2] / "python" / "bogie" / "_core"
    hint = "rerun pybind11-stubgen bogie._core and copy its bogie/_core/*.pyi to python/bogie/_core/"

    def declared(stub: Path) -> set[str]:
        body = ast.parse(stub.read_text(encoding="utf-8")).body
        names = {node.name for node in body if isinstance(node, (ast.ClassDef, ast.FunctionDef))}
        names |= {t.id for node in body if isinstance(node, (ast.Assign, ast.AnnAssign))
                  for t in (node.targets if isinstance(node, ast.Assign) else [node.target]) if isinstance(t, ast.Name)}
        names |= {alias.asname or alias.name for node in body if isinstance(node, ast.ImportFrom) and node.level
                  for alias in node.names}
        return {name for name in names if not name.startswith("_")}

    def public(module: types.ModuleType) -> set[str]:
        return {name for name in dir(module) if not name.startswith("_")}

    submodules = {name for name in public(_core) if isinstance(getattr(_core, name), types.ModuleType)}
    assert submodules == {"linear", "delay", "nonlinear", "design"}
    assert declared(stubs / "__init__.pyi") == public(_core), hint
    assert {stub.stem for stub in stubs.glob("*.pyi")} == submodules | {"__init__"}, hint
    for name in sorted(submodules):
        module = getattr(_core, name)
        stub = declared(stubs / f"{name}.pyi")
        assert public(module) <= stub, f"missing from _core/{name}.pyi ({hint}): {sorted(public(module) - stub)}"
        assert stub <= public(module), f"not in bogie._core.{name} any more ({hint}): {sorted(stub - public(module))}"


@pytest.mark.parametrize("module", ["bogie.studies.linear_report", "bogie.studies.critical_speeds",
                                    "bogie.linear.control", "bogie.studies.settings",
                                    "bogie.linear.stability", "bogie.linear.parameters", "bogie.linear.model",
                                    "bogie.delay.cta", "bogie.delay.accuracy",
                                    "bogie.design.eq13", "bogie.design.optimize", "bogie.design.maps",
                                    "bogie.nonlinear.simulation", "bogie.nonlinear.cases",
                                    "bogie.nonlinear.bifurcation", "bogie.nonlinear.continuation",
                                    "bogie.nonlinear.branches", "bogie.sweep", "bogie.linear.sensitivity",
                                    "bogie.delay.sensitivity", "bogie.design.epsilon"])
def test_the_examples_in_the_docstrings_run(module):
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


def test_every_study_function_has_numpydoc_sections():
    # A study is a public function of bogie.studies taking (params, settings, ...): its docstring
    # says what each argument is (with units), what it returns and what it refuses.
    import importlib
    import inspect
    import pkgutil

    import bogie.studies

    studies = []
    for info in pkgutil.iter_modules(bogie.studies.__path__):
        module = importlib.import_module(f"bogie.studies.{info.name}")
        for name, function in inspect.getmembers(module, inspect.isfunction):
            if function.__module__ == module.__name__ and not name.startswith("_") and \
                    list(inspect.signature(function).parameters)[:2] == ["params", "settings"]:
                studies.append(function)
    assert len(studies) >= 14
    for function in studies:
        doc = inspect.getdoc(function)
        for section in ("Parameters\n----------", "Returns\n-------", "Raises\n------"):
            assert section in doc, f"{function.__module__}.{function.__name__}: no {section.split()[0]} section"


def _documented_parameters(doc: str) -> set[str]:
    """The names a numpydoc ``Parameters`` section documents: its unindented lines, ``name : type``
    (or ``a, b : type``, ``*args, **kwargs``), up to the next section heading."""
    import re

    section = doc.split("Parameters\n----------\n", 1)[1]
    section = re.split(r"^\S.*\n-{3,}$", section, maxsplit=1, flags=re.M)[0]
    return {name.strip().lstrip("*") for line in section.splitlines() if line and not line[0].isspace()
            for name in line.split(" : ")[0].split(",")}


def test_every_lower_level_function_has_numpydoc_sections():
    # The public functions of bogie.linear, bogie.delay, bogie.design and bogie.nonlinear (their
    # __all__): a Parameters section naming every argument of the signature, and a Returns section.
    import importlib
    import inspect

    functions = []
    for package in ("bogie.linear", "bogie.delay", "bogie.design", "bogie.nonlinear"):
        module = importlib.import_module(package)
        functions += [(package, name, getattr(module, name)) for name in module.__all__
                      if inspect.isfunction(getattr(module, name))]
    assert len(functions) >= 33
    problems = []
    for package, name, function in functions:
        doc = inspect.getdoc(function) or ""
        parameters = [p for p in inspect.signature(function).parameters.values() if p.name not in ("self", "cls")]
        named = {p.name for p in parameters if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}
        if parameters and "Parameters\n----------" not in doc:
            problems.append(f"{package}.{name}: no Parameters section")
        elif parameters and named - _documented_parameters(doc):
            problems.append(f"{package}.{name}: Parameters does not name {sorted(named - _documented_parameters(doc))}")
        if "Returns\n-------" not in doc:
            problems.append(f"{package}.{name}: no Returns section")
    assert not problems, "\n".join(problems)
