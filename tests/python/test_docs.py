from pathlib import Path

from bogie.parameters import markdown_table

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
