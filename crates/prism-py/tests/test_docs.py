"""The examples of docs/python.md, executed: each ```python block in order, in
one namespace, in a scratch folder that sees the repository's scenes/."""

import os
import re

import pytest

from conftest import REPO

DOC = REPO / "docs" / "python.md"


def blocks():
    return re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S)


def test_the_doc_has_examples():
    assert len(blocks()) >= 5


def test_the_docs_examples_run(tmp_path, monkeypatch, capsys):
    (tmp_path / "scenes").symlink_to(REPO / "scenes")
    monkeypatch.chdir(tmp_path)
    ns = {}
    for i, code in enumerate(blocks()):
        try:
            exec(compile(code, f"docs/python.md block {i + 1}", "exec"), ns)
        except Exception as e:  # pragma: no cover - the failure message
            pytest.fail(f"docs/python.md block {i + 1} failed: {type(e).__name__}: {e}\n{code}")
