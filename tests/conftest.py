import os
import sys
from pathlib import Path

# The reference engine and other test helpers are imported as plain modules.
sys.path.insert(0, str(Path(__file__).parent))
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
