"""The stub (gapstiff/__init__.pyi, units.pyi, beside the module) names every public name of
the package with the parameters the functions really take, and every function's docstring
names the paper's equation."""

import ast
import inspect
import pathlib

import gapstiff as gs
import gapstiff._calibration as calibration
import gapstiff._gapstiff as extension

PACKAGE = pathlib.Path(gs.__file__).parent


def stub(name):
    return ast.parse((PACKAGE / name).read_text(), filename=name)


def top_level_names(tree):
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[node.target.id] = node
        elif isinstance(node, ast.ImportFrom) and node.module is None:
            for alias in node.names:
                names[alias.asname or alias.name] = node
    return names


def stub_parameters(function):
    """(name, kind, default source) of a stub's function, in order."""
    a = function.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    for arg, default in zip(positional, defaults):
        out.append((arg.arg, "positional", None if default is None else ast.unparse(default)))
    for arg, default in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "keyword", None if default is None else ast.unparse(default)))
    return out


def runtime_parameters(signature, skip_self=False):
    out = []
    for p in list(signature.parameters.values())[1 if skip_self else 0:]:
        kind = "keyword" if p.kind is inspect.Parameter.KEYWORD_ONLY else "positional"
        default = None if p.default is inspect.Parameter.empty else repr(p.default)
        out.append((p.name, kind, default))
    return out


def test_every_public_name_has_a_stub_entry():
    names = top_level_names(stub("__init__.pyi"))
    public = set(gs.__all__)
    assert public == {n for n in names if not n.startswith("_")}
    # and the package exports everything public of the extensions
    exported = {n for module in (extension, calibration) for n in dir(module)
                if not n.startswith("_")}
    assert exported | {"dem"} == public
    assert "__version__" in names


def docstring_parameters(function):
    """The parameters pybind11 writes in the first line of a function's docstring."""
    first = function.__doc__.strip().splitlines()[0]
    header = "def f" + first[first.index("("):first.rindex(")") + 1] + ": pass"
    return stub_parameters(ast.parse(header).body[0])


def test_stub_functions_have_the_runtime_signatures():
    names = top_level_names(stub("__init__.pyi"))
    functions = [n for n in gs.__all__ if inspect.isroutine(getattr(gs, n))]
    assert len(functions) == 22
    for name in functions:
        node = names[name]
        assert isinstance(node, ast.FunctionDef), name
        function = getattr(gs, name)
        try:
            runtime = runtime_parameters(inspect.signature(function))
        except ValueError:  # a pybind11 function: its signature is its docstring's first line
            runtime = docstring_parameters(function)
        assert stub_parameters(node) == runtime, name


def test_stub_classes_have_the_runtime_members():
    names = top_level_names(stub("__init__.pyi"))
    for name in ("Parameters", "Mixture", "Preset", "Evaluation", "ShearModulusGradient",
                 "HypoelasticUpdate",
                 "InvalidState", "InputError", "Calibration", "Comparison", "Fit",
                 "Prediction"):
        node = names[name]
        assert isinstance(node, ast.ClassDef), name
        members = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        members |= {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        runtime = getattr(gs, name)
        if name == "InvalidState":
            assert issubclass(runtime, ValueError)
            error = None
            try:
                gs.shear_modulus(-1.0, 1e5)
            except gs.InvalidState as ex:
                error = ex
            assert {"status", "quantity", "index", "value", "allowed"} == members
            assert all(hasattr(error, m) for m in members)
            continue
        if name == "InputError":
            assert issubclass(runtime, ValueError)
            try:
                gs.calibrate({"e": [0.6], "psi_a": [0], "sigma3_kPa": [100], "G_MPa": ["x"]})
            except gs.InputError as ex:
                error = ex
            assert {"source", "line", "column", "reason"} == members
            assert all(hasattr(error, m) for m in members)
            continue
        public = {m for m in dir(runtime) if not m.startswith("_")}
        assert public == {m for m in members if not m.startswith("_")}, name
        dunder = {m for m in members if m.startswith("__")}
        assert all(hasattr(runtime, m) for m in dunder), name
        if "__init__" in members:
            # pybind11 writes the constructor's signature in its docstring's first line
            first = runtime.__init__.__doc__.strip().splitlines()[0]
            header = "def f" + first[first.index("("):].replace("-> None", "") + ": pass"
            parsed = ast.parse(header).body[0]
            init = next(n for n in node.body if isinstance(n, ast.FunctionDef)
                        and n.name == "__init__")
            assert [(p[0], p[2]) for p in stub_parameters(init)] == \
                [(p[0], p[2]) for p in stub_parameters(parsed)], name


def test_units_stub():
    names = top_level_names(stub("units.pyi"))
    assert set(names) == {n for n in dir(gs.units) if not n.startswith("_")}
    assert gs.units.kPa == 1e3 and gs.units.quartz_density == 2650.0
    import gapstiff.units  # noqa: F401  (importable as a module too)


def test_docstrings_name_the_paper_equations():
    for name in gs.__all__:
        value = getattr(gs, name)
        if inspect.isroutine(value):
            assert "Eq" in value.__doc__, name
    assert "Eq. (16)" in gs.structure_variable.__doc__
    assert "Eq. (12) + Eq. (17)" in gs.shear_modulus.__doc__
    assert (PACKAGE / "py.typed").exists()


def test_dem_stub():
    names = top_level_names(stub("dem.pyi"))
    assert set(gs.dem.__all__) == {n for n in names if not n.startswith("_")}
    assert stub_parameters(names["probe"]) == docstring_parameters(gs.dem.probe)
    members = {n.name for n in names["Probe"].body if isinstance(n, ast.FunctionDef)}
    assert members == {m for m in dir(gs.dem.Probe) if not m.startswith("_")}
    assert "Eq. (7)" in gs.dem.probe.__doc__
