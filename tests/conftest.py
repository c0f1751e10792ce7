"""Test-session setup: recordings that commands make by default go to a temporary folder,
not the repository's logs/ (subprocesses inherit the variable)."""

import os
import tempfile

os.environ.setdefault("COOP_SA_LOG_DIR", tempfile.mkdtemp(prefix="coop-sa-test-logs-"))
