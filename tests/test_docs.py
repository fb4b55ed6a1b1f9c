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


def test_readme_controller_example_runs_and_acts():
    """The "Writing a controller" example, names only, run for 2 s: it co-contracts the
    right knee by its 40 N·m exactly while the right foot is loaded."""
    import dataclasses
    import re

    import numpy as np

    text = (ROOT / "README.md").read_text()
    code = re.search(r"## Writing a controller.*?```python\n(.*?)```", text, re.S).group(1)
    assert not re.search(r"\[\d+\]", code)  # no index literals
    namespace = {"dataclasses": dataclasses, "__name__": "readme"}
    exec(code.replace("load_scenario()", "dataclasses.replace(load_scenario(), duration=2.0)"), namespace)
    from biped_drake import simulate

    log, plain = namespace["result"].log, simulate(namespace["scenario"]).log
    joints = list(log["actuated_joints"])
    knee = joints.index("right_knee")
    extra = log["activation"][:, knee] - plain["activation"][:, knee]
    assert set(np.round(np.unique(extra), 9)) <= {0.0, 40.0} and (extra == 40.0).any() and (extra == 0.0).any()
