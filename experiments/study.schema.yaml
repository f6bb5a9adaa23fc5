$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  One study of the replication package: its conditions (method and task with their
  parameters, the same at every scale; `method` and `task` are checked against the registries) and the budgets of the scales smoke / quick / paper (runs, generations, episodes,
  steps only: a scale never changes the method).
type: object
additionalProperties: false
required: [study, conditions, budgets]
properties:
  study: {type: string, pattern: "^[a-z0-9_]+$"}
  description: {type: string}
  pipeline_check:
    description: seeds of the batched-vs-serial check per scale (neat_a1)
    type: object
    additionalProperties: false
    properties:
      smoke: {type: integer, minimum: 1}
      quick: {type: integer, minimum: 1}
      paper: {type: integer, minimum: 1}
  conditions:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[a-z0-9_]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [method, task, budget]
      properties:
        method: {type: string, description: "a registered method (replication.algorithms.METHODS)"}
        method_params:
          description: "the method's parameters, validated by the method's own params_schema"
          type: object
        task: {type: string, description: "a registered task (replication.tasks.TASKS)"}
        task_params:
          description: "the task's parameters, validated by the task's own params_schema"
          type: object
        budget: {type: string}
        description: {type: string}
        inputs:
          type: object
          additionalProperties: false
          required: [scheme, n_inputs]
          properties:
            scheme: {enum: [plain, random, esn_combined, esn_only, esn_reduction]}
            n_inputs: {type: integer, minimum: 1}
            reservoir: {type: integer, minimum: 1}
            spectral_radius: {type: number, exclusiveMinimum: 0}
            connectivity: {type: number, exclusiveMinimum: 0, maximum: 1}
  budgets:
    type: object
    additionalProperties: false
    required: [smoke, quick, paper]
    properties:
      smoke: {$ref: "#/$defs/scale"}
      quick: {$ref: "#/$defs/scale"}
      paper: {$ref: "#/$defs/scale"}
$defs:
  scale:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [runs, max_generations]
      properties:
        runs:
          description: "seeds 0 .. runs-1 (a trial's seed is below 2**63; more runs than this are a typo)"
          type: integer
          minimum: 1
          maximum: 100000
        max_generations: {type: integer, minimum: 1}
        max_evaluations:
          description: "stop once this many fitness evaluations (individuals x episodes) are spent"
          type: integer
          minimum: 1
        episodes: {type: integer, minimum: 1}
        max_steps: {type: integer, minimum: 1}
        seeds_per_job: {type: integer, minimum: 1}
        test_episodes: {type: integer, minimum: 0}
