from pathlib import Path

from bogie.parameters import markdown_table

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_parameter_table_in_the_docs_is_the_generated_one():
    assert markdown_table() in (DOCS / "parameters.md").read_text(encoding="utf-8"), (
        "docs/parameters.md is out of date: paste the output of `bogie params --markdown`"
    )
