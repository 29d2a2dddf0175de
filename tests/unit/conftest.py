"""The set-up check lives in tests/scripts (next to the other test runners)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
