"""neat_sane_gathering: Jang (2015), NEAT vs hierarchical SANE on collective gathering in three
environments.

Data and assumptions: ``experiments/neat_sane_gathering/``."""

from replication.study import Study

SPEC = Study("neat_sane_gathering")
