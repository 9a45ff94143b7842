"""Makes `import mps` work from a checkout: an installed package first, else the build tree's
<build>/python (MPS_BUILD_DIR, default build/, as scripts/setup.sh test builds it)."""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def import_mps():
    try:
        import mps
        return mps
    except ImportError:
        pass
    build = Path(os.environ.get("MPS_BUILD_DIR", ROOT / "build"))
    package = build / "python"
    if not (package / "mps").is_dir():
        sys.exit(f"mps is not installed and {package}/mps does not exist: build it with "
                 f"`bash scripts/setup.sh test` (or cmake -DMPS_BUILD_PYTHON=ON), or set "
                 f"MPS_BUILD_DIR")
    sys.path.insert(0, str(package))
    import mps
    return mps


def martin_moyce():
    """Martin & Moyce (1952), n^2 = 2: the surge front Z = x/L against T = t sqrt(2 g / L)."""
    import numpy
    rows = [line.split(",") for line in (ROOT / "tests" / "data" / "martin_moyce_1952_n2_2.csv")
            .read_text().splitlines() if line and not line.startswith("#")][1:]
    front = numpy.array([(float(t), float(z)) for kind, t, z in rows if kind == "front"])
    return front[:, 0], front[:, 1]


GATE_SHIFT = 0.175  # the published gate-release shift in T
T_MAX = 3.0  # the experiment's points compared (docs/validation.md): T <= 3.0


def front_errors(t, front, L=0.146, g=9.81):
    """RMS error of Z = front / L at Martin & Moyce's points with T <= 3, raw and with the
    simulation shifted by +0.175 in T: the figures of docs/validation.md."""
    import math
    import numpy
    T = numpy.asarray(t) * math.sqrt(2 * g / L)
    Z = numpy.asarray(front) / L
    T_ref, Z_ref = martin_moyce()
    keep = T_ref <= T_MAX + 1e-9
    T_ref, Z_ref = T_ref[keep], Z_ref[keep]
    raw = numpy.interp(T_ref, T, Z) - Z_ref
    shifted = numpy.interp(T_ref - GATE_SHIFT, T, Z) - Z_ref
    return math.sqrt(numpy.mean(raw ** 2)), math.sqrt(numpy.mean(shifted ** 2))
