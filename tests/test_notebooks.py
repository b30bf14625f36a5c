"""Every notebook in notebooks/ runs headless, top to bottom, without errors; paired ones match their .py.

A notebook with a sibling ``.py`` (jupytext "percent" format: ``# %%`` and ``# %% [markdown]`` cells) must
hold exactly that file's cells. Edit the ``.py`` and regenerate the notebook with
``python tests/test_notebooks.py notebooks/NAME.py`` (jupytext, if installed, does the same).
"""

import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_executes(path: Path, tmp_path: Path) -> None:
    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.get("outputs", [])
              if output.get("output_type") == "error"]
    assert not errors


def test_there_are_notebooks() -> None:
    assert NOTEBOOKS


def percent_cells(path: Path) -> list[tuple[str, str]]:
    """``(cell_type, source)`` of a percent-format script, skipping its jupytext header."""
    lines = path.read_text(encoding="utf-8").split("\n")
    start = lines.index("# ---", 1) + 1 if lines and lines[0] == "# ---" else 0
    cells: list[tuple[str, list[str]]] = []
    for line in lines[start:]:
        if line.startswith("# %%"):
            cells.append(("markdown" if "[markdown]" in line else "code", []))
        elif cells:
            cells[-1][1].append(line)
    out = []
    for kind, body in cells:
        while body and body[-1] == "":
            body.pop()
        while body and body[0] == "":
            body.pop(0)
        if kind == "markdown":
            body = [line[2:] if line.startswith("# ") else line[1:] if line.startswith("#") else line for line in body]
        out.append((kind, "\n".join(body)))
    return out


PAIRED = [path for path in NOTEBOOKS if path.with_suffix(".py").exists()]


@pytest.mark.parametrize("path", PAIRED, ids=lambda p: p.name)
def test_paired_script_matches_notebook(path: Path) -> None:
    notebook = nbformat.read(path, as_version=4)
    assert [(cell.cell_type, cell.source) for cell in notebook.cells] == percent_cells(path.with_suffix(".py"))


def write_notebook(script: Path) -> Path:
    """Regenerate ``script``'s notebook (no outputs) from its cells."""
    from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

    make = {"markdown": new_markdown_cell, "code": new_code_cell}
    cells = [make[kind](source) for kind, source in percent_cells(script)]
    for number, cell in enumerate(cells):
        cell["id"] = f"{script.stem[:8]}-{number:02d}"
    notebook = new_notebook(cells=cells, metadata={
        "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}})
    nbformat.validate(notebook)
    target = script.with_suffix(".ipynb")
    nbformat.write(notebook, target)
    return target


if __name__ == "__main__":
    for argument in sys.argv[1:]:
        print(write_notebook(Path(argument)))
