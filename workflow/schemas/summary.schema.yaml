$schema: "https://json-schema.org/draft/2020-12/schema"
title: dmfcflow results/summary.json
description: Headline numbers of one workflow run, read from the stage artifacts.
type: object
required: [dmfcflow_version, model, audit, data, degradation, fit, scenarios, paper_comparison]
definitions:
  nullable_number: {type: [number, "null"]}
  operating_point:
    type: object
    required: [T_K, C_M_mol_L, F_M_ccm, F_A_sccm]
    properties:
      T_K: {type: number}
      C_M_mol_L: {type: number}
      F_M_ccm: {type: number}
      F_A_sccm: {type: number}
  range:
    type: object
    required: [min, max]
    properties:
      min: {$ref: "#/definitions/nullable_number"}
      max: {$ref: "#/definitions/nullable_number"}
  strategy:
    type: object
    description: One strategy solved by one algorithm.
    required: [status, n_adjustments, sections, deviation_pct, plant_deviation_pct, mean_efficiency_pct]
    properties:
      status: {type: string, enum: [ok, infeasible, infeasible_at_confidence]}
      message: {type: string}
      within_band: {type: boolean}
      n_adjustments: {type: [integer, "null"], minimum: 0}
      switch_points_A_cm2: {type: array, items: {type: number}}
      sections:
        type: array
        items:
          type: object
          required: [j_start_A_cm2, j_end_A_cm2, operating_point]
          properties:
            j_start_A_cm2: {type: number}
            j_end_A_cm2: {type: number}
            operating_point:
              oneOf:
                - {$ref: "#/definitions/operating_point"}
                - {type: "null"}
      deviation_pct: {$ref: "#/definitions/range", description: predicted by the model (percent of V_set)}
      plant_deviation_pct: {$ref: "#/definitions/range", description: realised on the virtual bench}
      mean_efficiency_pct: {$ref: "#/definitions/nullable_number"}
      infeasible_at_j_A_cm2: {$ref: "#/definitions/nullable_number"}
  decision:
    type: object
    description: >-
      The decision card of a scenario (results/decision/{scenario}.json, SPEC section 9,
      docs/deployment.md): the schedule to load and why, or recommended null with one
      cause and the nearest feasible requirement.
    required: [scenario, requirement, plant, recommended, reason, verdict, margin_mV, margin_h,
      slowest_switch, worst_transient, runner_up, nearest_feasible, band, reach, skipped, rule,
      candidates]
    properties:
      scenario: {type: string}
      requirement:
        type: object
        required: [V_set_V, band_pct, j_min_A_cm2, j_max_A_cm2, profile]
      plant: {type: string, enum: [bench, model-based]}
      recommended:
        oneOf:
          - {type: "null"}
          - type: object
            required: [strategy, algorithm, label, strategy_file, schedule_file]
            properties:
              strategy: {type: string}
              algorithm: {type: string}
              label: {type: string}
              strategy_file: {type: [string, "null"], description: null for the feedback baseline}
              schedule_file: {type: string}
      reason: {type: string}
      verdict:
        type: object
        required: [feasible, cause, sentence]
        properties:
          feasible: {type: boolean}
          cause: {enum: [null, identification, reach, actuators, margin]}
          sentence: {type: string}
      margin_mV: {$ref: "#/definitions/nullable_number", description: to the nearer band edge on the plant}
      margin_h: {$ref: "#/definitions/nullable_number", description: hours of degradation until the lowest voltage reaches the lower edge}
      slowest_switch:
        oneOf:
          - {type: "null"}
          - type: object
            required: [variable, settling_s, plan]
      worst_transient:
        type: object
        additionalProperties:
          type: object
          required: [worst_deviation_pct, steady_state_max_abs_pct, regular_worst_abs_pct,
            no_worse_than_regular]
      runner_up:
        oneOf:
          - {type: "null"}
          - {type: object, required: [label, gives_up]}
      nearest_feasible:
        oneOf:
          - {type: "null"}
          - type: array
            items: {type: object, required: [requirement, value, unit, sentence]}
      band: {type: object, required: [available]}
      reach: {type: object, required: [available, sentence]}
      margin_cost:
        description: >-
          The margin's price in adjustments: the fewest sections that keep the rule's
          margin inside the band on the identified model (decision/margin_cost.py);
          null where no model was given.
        oneOf:
          - {type: "null"}
          - type: object
            required: [adjustments, sections, points, held_to_A_cm2, "on", sentence]
            properties:
              adjustments: {type: [integer, "null"], minimum: 0}
              sections: {type: array, items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}}
              points: {type: array, items: {type: object}}
              held_to_A_cm2: {$ref: "#/definitions/nullable_number"}
              "on": {type: string}
              sentence: {type: string}
      skipped: {type: array, items: {type: string}}
      rule: {type: object, required: [profile, metric, goal, transient_limit_pct, margin, statement]}
      candidates:
        type: array
        items: {type: object, required: [label, qualifies, why_not]}
properties:
  dmfcflow_version: {type: string}
  model:
    type: object
    required: [coefficients]
    properties:
      coefficients: {type: string, enum: [fitted, published]}
  audit:
    type: object
    required: [printed_set_rms_residual_V, printed_set_reaches_V_set]
    properties:
      printed_set_rms_residual_V: {type: number}
      rounding_consistent_rms_residual_V: {type: number}
      printed_set_reaches_V_set: {type: object, additionalProperties: {type: boolean}}
  data:
    type: object
    required: [runs_per_purpose, n_points, source]
    properties:
      raw_dir: {type: [string, "null"]}
      raw_data_sha256: {type: [string, "null"], description: "SHA-256 over the raw folder's files (name and hash lines)"}
      bench_parameters_sha256: {type: [string, "null"], description: SHA-256 of the bench parameter file}
      validation_warnings: {type: array, items: {type: string}}
      extrapolated_bounds: {type: object}
      runs_per_purpose: {type: object, additionalProperties: {type: integer}}
      n_points: {type: integer}
      source: {type: string, enum: [virtual bench, user data]}
  degradation:
    type: object
    required: [rate_mV_h]
    properties:
      rate_mV_h: {$ref: "#/definitions/nullable_number"}
      rate_std_error_mV_h: {$ref: "#/definitions/nullable_number"}
      true_rate_mV_h: {type: number}
      relative_error: {$ref: "#/definitions/nullable_number"}
  fit:
    type: object
    required: [rmse_training_mV, rmse_cross_validation_mV, rmse_validation_mV]
    properties:
      rmse_training_mV: {$ref: "#/definitions/nullable_number"}
      rmse_cross_validation_mV: {$ref: "#/definitions/nullable_number"}
      rmse_validation_mV: {$ref: "#/definitions/nullable_number"}
      condition_number: {$ref: "#/definitions/nullable_number"}
      warnings: {type: array, items: {type: string}}
  scenarios:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [V_set_V, band_pct, j_min_A_cm2, j_max_A_cm2, strategies, certification, decision]
      properties:
        decision: {$ref: "#/definitions/decision"}
        V_set_V: {type: number}
        band_pct: {type: number}
        j_min_A_cm2: {type: number}
        j_max_A_cm2: {type: number}
        strategies:
          type: object
          required: [regular, adaptive]
          properties:
            regular: {type: object, additionalProperties: {$ref: "#/definitions/strategy"}}
            adaptive: {type: object, additionalProperties: {$ref: "#/definitions/strategy"}}
        certification:
          type: object
          properties:
            all_targets_met: {type: [boolean, "null"]}
            reference_regular_max_abs_pct: {$ref: "#/definitions/nullable_number"}
            reference_n_adjustments: {type: [integer, "null"]}
        unoptimised_mean_efficiency_pct: {type: object}
        interface_methanol_mean_mol_L: {type: object}
  band:
    type: object
    description: >-
      The model's uncertainty band (results/fit/band.json, docs/uncertainty.md): the mode
      used, why it fell back, what it may be called and its measured coverage.
    required: [mode_requested, mode_used, fallback_reason, label, identification_ok, coverage, warnings]
    properties:
      mode_requested: {type: string, enum: [calibrated, margin, none]}
      mode_used: {type: string, enum: [calibrated, margin, none]}
      fallback_reason: {type: [string, "null"]}
      label: {type: string}
      confidence: {$ref: "#/definitions/nullable_number"}
      identification_ok: {type: boolean}
      coverage: {type: [object, "null"]}
      warnings: {type: array, items: {type: string}}
      scenarios: {type: object}
  paper_comparison:
    type: array
    items:
      type: object
      required: [quantity, paper, this_run, unit]
