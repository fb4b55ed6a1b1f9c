"""The notebook runs end to end (short runs), so it cannot rot."""

from pathlib import Path

import nbformat
from nbclient import NotebookClient

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "explore.ipynb"


def test_committed_without_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not cell.get("outputs") for cell in nb.cells if cell.cell_type == "code")


def test_notebook_executes(tmp_path, monkeypatch):
    monkeypatch.setenv("BIPED_NOTEBOOK_SHORT", "1")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    assert (tmp_path / "out" / "notebook" / "joint_angles.png").is_file()
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    assert "fell: False" in text and "live view: http://localhost" in text
    assert "knee flexor above the pattern: 40 N·m" in text and "push from" in text
    assert "strides with the controller (m):" in text
