"""The run report: results/<design>/report.md, assembled from every stage's outputs."""
