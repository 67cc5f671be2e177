"""Result of the 'report' stage: what the report is assembled from (no physics)."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, kw_only=True)
class ReportResult:
    """The report stage's result.

    Parameters
    ----------
    stages : list of str
        The upstream stages reported, in run order.
    summaries : dict of str to dict
        Each stage's ``summary(result)`` (SI, unit-suffixed keys), as the runner handed it on.
    design_hash : str
        Digest of the design values the run used.
    versions : dict of str to str
        Python's and the libraries' versions.
    """

    stages: list
    summaries: dict
    design_hash: str
    versions: dict
