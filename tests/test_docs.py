import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_model_reference_matches_the_shipped_defaults(tmp_path):
    out = tmp_path / "MODEL.md"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "model_reference.py"), "--out", str(out)], check=True,
                   capture_output=True)
    assert out.read_text() == (ROOT / "docs" / "MODEL.md").read_text(), "run scripts/model_reference.py"


def test_model_reference_names_every_constant_group():
    text = (ROOT / "docs" / "MODEL.md").read_text()
    for heading in ("## Segments", "## Passive joint moments", "## Actuators", "### Activation blocks",
                    "## HAT controller", "## Contact"):
        assert heading in text
    for dof in ("lumbar_extension", "hip_flexion", "knee", "ankle"):
        assert dof in text
    assert "estimated" in text and "Winter" in text and "Anderson & Pandy" in text
