"""docs/notebooks/quickstart.ipynb executes without error (so it never goes stale)."""
import base64
import os

import nbformat
from nbclient import NotebookClient

import conftest


def test_quickstart_notebook_executes(monkeypatch):
    # The kernel's own inline backend draws the figures into the notebook.
    monkeypatch.delenv("MPLBACKEND", raising=False)
    path = conftest.SOURCE / "docs" / "notebooks" / "quickstart.ipynb"
    notebook = nbformat.read(path, as_version=4)
    NotebookClient(notebook, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    errors = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.output_type == "error"]
    assert not errors
    images = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if "image/png" in o.get("data", {})]
    assert len(images) >= 2  # the run's figure and the study's
    # Kept for a look (SOFTSERVO_NOTEBOOK_FIGURES=DIR).
    if os.environ.get("SOFTSERVO_NOTEBOOK_FIGURES"):
        for i, image in enumerate(images):
            with open(os.path.join(os.environ["SOFTSERVO_NOTEBOOK_FIGURES"], f"quickstart_{i}.png"), "wb") as f:
                f.write(base64.b64decode(image["data"]["image/png"]))
