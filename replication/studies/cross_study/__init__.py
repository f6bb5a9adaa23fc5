"""cross_study: every method of the package on every task where its network fits, at equal
cost (the same budget of fitness evaluations per task). Beyond the sources: its rows are
findings of this package, not claims of a source.

Data, budgets, anchors and assumptions: ``experiments/cross_study/``."""

from replication.study import Study

SPEC = Study("cross_study", findings=True)
