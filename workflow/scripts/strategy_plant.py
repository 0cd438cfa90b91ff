"""Every strategy's operating points applied on the virtual bench -> plant_check.csv."""

from dmfcflow.bench import load_bench_parameters
from dmfcflow.strategy import Strategy, model_voltage_fn
from dmfcflow.strategy.io import check_cases, load_coefficients, scenario_and_bounds
from dmfcflow.strategy.plant import bench_plant, plant_check
from dmfcflow.workflow_support import run, write_csv


def main(snakemake):
    p = snakemake.params
    scenario, _ = scenario_and_bounds(snakemake.wildcards.scenario, p.scenario, p.bounds)
    voltage_fn = model_voltage_fn(load_coefficients(snakemake.input.coefficients))
    strategies = [Strategy.from_json(f) for f in snakemake.input.strategies]
    cases = check_cases(p.reference_cases)
    bench_params = load_bench_parameters(snakemake.input.bench)
    plant = bench_plant(degradation_h=p.degradation_h, params=bench_params)
    check = plant_check(strategies, cases, scenario, voltage_fn, plant, p.j_grid_points)
    write_csv(check, snakemake.output[0])


run(snakemake, main)
