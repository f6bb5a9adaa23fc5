$schema: "https://json-schema.org/draft/2020-12/schema"
description: Knobs of the root workflow, set with `snakemake --config key=value`.
type: object
additionalProperties: false
properties:
  scale:
    enum: [smoke, quick, paper]
    default: quick
    description: budgets of every study (experiments/<study>/config.yaml)
  paper_dir:
    type: string
    description: where figures, tables and the report go (default results/<scale>/paper; the committed paper/ is updated by `snakemake publish`)
