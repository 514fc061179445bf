"""The package's surface: the names it exports are in its type stub, documented, and importable as documented."""
import ast
import os

import ugvr


def stub_names():
    stub = os.path.join(os.path.dirname(ugvr.__file__), "__init__.pyi")
    tree = ast.parse(open(stub).read())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    return names


def test_every_export_is_in_the_stub():
    assert os.path.exists(os.path.join(os.path.dirname(ugvr.__file__), "py.typed"))
    missing = set(ugvr.__all__) - stub_names()
    assert not missing, f"not in ugvr/__init__.pyi: {sorted(missing)}"


def test_every_export_has_a_docstring():
    undocumented = [n for n in ugvr.__all__ if n != "__version__" and not (getattr(ugvr, n).__doc__ or "").strip()]
    assert not undocumented, undocumented


def test_exceptions_form_one_family():
    for kind in (ugvr.FormatError, ugvr.SceneError, ugvr.UsageError):
        assert issubclass(kind, ugvr.Error) and issubclass(kind, ValueError)
    e = ugvr.FormatError.from_message("mesh.vtu: byte 12: expected '>'")
    assert (e.file, e.position, e.problem, str(e)) == ("mesh.vtu", "byte 12", "expected '>'", "mesh.vtu: byte 12: expected '>'")
    e = ugvr.SceneError.from_message("s.json: key camera.position: expected 3 numbers")
    assert (e.file, e.position) == ("s.json", "key camera.position")


def test_the_example_of_docs_python_md_runs_as_written(tmp_path):
    import re
    import shutil
    from conftest import SOURCE, run_python
    text = open(os.path.join(SOURCE, "docs", "python.md")).read()
    code = re.search(r"## An example.*?```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "data").mkdir()
    shutil.copy(os.path.join(SOURCE, "data", "onera-m6-small.vtu"), tmp_path / "data")
    rc, out, err = run_python(f"import os; os.chdir({str(tmp_path)!r})\n" + code)
    assert rc == 0, err
    assert (tmp_path / "onera.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
