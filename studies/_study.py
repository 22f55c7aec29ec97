"""What every study imports first: the benchmarks' helpers (benchmarks/_common.py) on the path,
with the JSON of each study written beside it in studies/ (read(name, folder=BENCHMARKS) for a
benchmark's table)."""
import sys
from pathlib import Path

STUDIES = Path(__file__).resolve().parent
sys.path.insert(0, str(STUDIES.parent / "benchmarks"))

import _common  # noqa: E402

_common.HERE = STUDIES
