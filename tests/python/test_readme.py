"""The README's Python blocks run as written and print what their comments say.

Each block is executed statement by statement (the second continues the first's namespace,
as a reader would type them in one session) in a fresh directory holding a link to
``scenarios/``. A statement whose line ends in a comment starting with a Python literal —
``# (570.18, 1029.22) m``, ``# ['mariner', 'clarke83', ...]``, ``# array([...])``, or after a
``print(...)`` its output — is evaluated and compared with that literal at the digits the
comment prints (a trailing ``...`` in a list or dict compares the items shown).
"""

from __future__ import annotations

import ast
import contextlib
import io
import os
import pathlib
import re
import subprocess
import sys
import tokenize
from typing import Any, Optional

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
BLOCKS = re.findall(r"```python\n(.*?)```", README, re.S)


def _literal(comment: str) -> Optional[tuple[ast.expr, str]]:
    """The longest prefix of a comment that is a Python literal, as (AST, source)."""
    text = comment.lstrip("#").strip()
    if text.startswith("array("):
        depth, end = 0, None
        for i, c in enumerate(text):
            depth += c == "("
            depth -= c == ")"
            if depth == 0 and c == ")":
                end = i
                break
        text = text[len("array("):end] if end else text
    for end in range(len(text), 0, -1):
        src = text[:end].rstrip(":;, ")
        if not src or src[0] not in "([{'\"-0123456789":
            return None
        try:
            node = ast.parse(src.replace(", ...", ""), mode="eval").body
            ast.literal_eval(node)
            return node, src
        except (SyntaxError, ValueError):
            continue
    return None


def _decimals(node: ast.expr, src: str) -> int:
    seg = ast.get_source_segment(src.replace(", ...", ""), node) or ""
    seg = seg.lstrip("-")
    return len(seg.split(".")[1]) if "." in seg and "e" not in seg.lower() else 0


def _check(actual: Any, node: ast.expr, src: str, partial: bool, where: str) -> None:
    if isinstance(node, (ast.Tuple, ast.List)):
        act = list(np.asarray(actual).tolist()) if isinstance(actual, np.ndarray) else list(actual)
        if partial:
            act = act[: len(node.elts)]
        assert len(act) == len(node.elts), f"{where}: {actual!r} has {len(act)} items, the README shows {src}"
        for a, e in zip(act, node.elts):
            _check(a, e, src, False, where)
    elif isinstance(node, ast.Dict):
        for k, v in zip(node.keys, node.values):
            key = ast.literal_eval(k)
            assert key in actual, f"{where}: no {key!r} in {actual!r}"
            _check(actual[key], v, src, False, where)
    else:
        expected = ast.literal_eval(node)
        if isinstance(expected, float) or (isinstance(expected, int) and isinstance(actual, float)):
            d = _decimals(node, src)
            assert abs(float(actual) - expected) <= 0.5 * 10.0**-d * (1 + 1e-9), \
                f"{where}: {actual!r}, the README says {src}"
        else:
            assert actual == expected, f"{where}: {actual!r}, the README says {src}"


def _run(block: str, ns: dict[str, Any], label: str) -> int:
    """Execute `block` in `ns`; returns how many printed values were checked."""
    tree = ast.parse(block)
    comments = {tok.start[0]: tok.string for tok in tokenize.generate_tokens(io.StringIO(block).readline)
                if tok.type == tokenize.COMMENT}
    checked = 0
    for stmt in tree.body:
        where = f"{label} line {stmt.lineno}: {ast.get_source_segment(block, stmt)}"
        comment = comments.get(stmt.end_lineno or stmt.lineno)
        lit = _literal(comment) if comment else None
        if isinstance(stmt, ast.Expr) and lit is not None:
            node, src = lit
            partial = "..." in src
            call = stmt.value
            if isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == "print":
                out = io.StringIO()
                with contextlib.redirect_stdout(out):
                    exec(compile(ast.Module([stmt], []), label, "exec"), ns)
                actual = ast.literal_eval(out.getvalue().strip())
            else:
                actual = eval(compile(ast.Expression(call), label, "eval"), ns)
            _check(actual, node, src, partial, where)
            checked += 1
        else:
            exec(compile(ast.Module([stmt], []), label, "exec"), ns)
    return checked


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    monkeypatch.chdir(tmp_path)
    import matplotlib

    matplotlib.use("Agg")
    return tmp_path


def test_the_readme_has_its_python_blocks():
    assert len(BLOCKS) == 4


def test_python_and_environment_blocks(workdir):
    ns: dict[str, Any] = {"__name__": "readme"}
    checked = _run(BLOCKS[0], ns, "README python block 1")
    checked += _run(BLOCKS[1], ns, "README python block 2")
    assert checked >= 10, "the blocks state their values"


def test_campaign_block(workdir):
    assert _run(BLOCKS[2], {"__name__": "readme"}, "README python block 3") == 2


def test_dask_block(workdir):
    # Dask's worker processes re-import the main module: run it as a script, as the README says
    script = workdir / "campaign.py"
    script.write_text(BLOCKS[3])
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600,
                       env={**os.environ, "PYTHONWARNINGS": "ignore"})
    assert r.returncode == 0, r.stderr[-2000:]
    expected = re.search(r"print\(.*\)\s+#\s*(\S+)", BLOCKS[3])
    assert expected is not None and r.stdout.strip().splitlines()[-1] == expected.group(1)
