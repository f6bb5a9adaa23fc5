$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  One study of the replication package: its conditions (method and task, the same at every
  scale) and the budgets of the scales smoke / quick / paper (runs, generations, episodes,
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
      required: [ini, task, budget]
      properties:
        ini: {type: string, pattern: "\\.ini$"}
        task: {enum: [cartpole, a1, bipedal]}
        budget: {type: string}
        description: {type: string}
        neat:
          description: "values replacing keys of the INI for this condition, by section"
          type: object
          additionalProperties: false
          properties:
            NEAT: {type: object, additionalProperties: {type: [string, number, boolean]}}
            DefaultGenome: {type: object, additionalProperties: {type: [string, number, boolean]}}
            DefaultSpeciesSet: {type: object, additionalProperties: {type: [string, number, boolean]}}
            DefaultStagnation: {type: object, additionalProperties: {type: [string, number, boolean]}}
            DefaultReproduction: {type: object, additionalProperties: {type: [string, number, boolean]}}
        task_params:
          type: object
          additionalProperties: false
          properties:
            alpha: {type: number, minimum: 0}
            omega: {type: number, minimum: 0}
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
        runs: {type: integer, minimum: 1}
        max_generations: {type: integer, minimum: 1}
        episodes: {type: integer, minimum: 1}
        max_steps: {type: integer, minimum: 1}
        seeds_per_job: {type: integer, minimum: 1}
        test_episodes: {type: integer, minimum: 0}
