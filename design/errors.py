"""Errors of design files: each message names the file, the table, the key and what is allowed."""


class DesignError(ValueError):
    """A design file that cannot be used. ``problems`` lists one line per fault."""

    def __init__(self, path, problems):
        self.path = str(path)
        self.problems = list(problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(f"{self.path}: invalid design ({len(self.problems)} problem"
                         f"{'s' if len(self.problems) != 1 else ''}):\n{lines}")
