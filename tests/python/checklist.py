"""The pass/fail tally of the interop test scripts: one `ok  ` / `FAIL` line per check,
a summary line and the exit code."""


class Checklist:
    """Records checks; `summary(script)` prints the tally and returns the exit code."""

    def __init__(self):
        self.results = []

    def __call__(self, name, ok, detail=""):
        """Records and prints one check; returns `ok` so callers can branch on it."""
        self.results.append(bool(ok))
        print(f"{'ok  ' if ok else 'FAIL'} {name}{': ' + str(detail) if detail else ''}", flush=True)
        return ok

    def summary(self, script):
        """Prints `SCRIPT: N passed, M failed`; 0 when every check passed (and there was one)."""
        passed = sum(self.results)
        print(f"{script}: {passed} passed, {len(self.results) - passed} failed", flush=True)
        return 0 if self.results and all(self.results) else 1
