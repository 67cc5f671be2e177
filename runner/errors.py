"""Errors a stage raises when its upstream results cannot be used (not a bad design file)."""


class StageError(RuntimeError):
    """A stage cannot go on with what it was given; the message says what and where to look.

    ``pipeline.py`` prints it and exits with code 1 (a design error exits with 2); the stages
    that finished before it stay cached, nothing of the failing stage is written.
    """

    def __init__(self, stage: str, message: str):
        super().__init__(f"stage {stage!r}: {message}")
        self.stage = stage
