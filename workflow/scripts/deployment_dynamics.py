"""One load profile of one scenario played through the bench dynamics with every
compared strategy's schedule -> V(t) series, dynamic metrics and a figure."""

from pathlib import Path

import pandas as pd
import yaml

from dmfcflow.analysis.load_cycles import load_profile, metrics, play, switch_settling
from dmfcflow.bench import load_bench_parameters
from dmfcflow.model.crossover import CrossoverModel
from dmfcflow.report.plotting import savefig
from dmfcflow.strategy.deployment_figures import plot_load_cycle
from dmfcflow.strategy.problems import Scenario
from dmfcflow.strategy.schedule import read_schedule
from dmfcflow.workflow_support import run, write_csv


def main(snakemake):
    p = snakemake.params
    w = snakemake.wildcards
    sc = Scenario.from_mapping(w.scenario, p.scenario)
    profile = load_profile(w.profile, p.profile, (sc.j_min_A_cm2, sc.j_max_A_cm2))
    actuators = {
        name: (a["tau_s"], a.get("rate_limit_per_s"), a.get("delay_s", 0.0))
        for name, a in p.actuators.items()
    }
    bench = load_bench_parameters(snakemake.input.bench)
    crossover = CrossoverModel.from_json(snakemake.input.crossover)
    area = float(yaml.safe_load(Path(snakemake.input.cell).read_text())["active_area_cm2"])
    series, rows, switches = [], [], []
    for path in snakemake.input.schedules:
        name = Path(path).parent.name
        schedule = read_schedule(path)
        if not schedule:
            continue
        sim = play(profile, schedule, actuators, bench, p.degradation_h)
        sim.insert(0, "label", name)
        series.append(sim)
        kind, algorithm = name.rsplit("_", 1)
        m = metrics(sim, sc.V_set_V, sc.band_pct, crossover, area, p.LHV_kJ_mol)
        rows.append({"strategy": kind, "algorithm": algorithm, "profile": w.profile, **m})
        switches += [
            {"strategy": kind, "algorithm": algorithm, "profile": w.profile, **r}
            for r in switch_settling(sim, sc.V_set_V, sc.band_pct, p.settle_fraction)
        ]
    table = pd.concat(series, ignore_index=True)
    write_csv(table, snakemake.output.series)
    write_csv(pd.DataFrame(rows), snakemake.output.metrics)
    columns = ["strategy", "algorithm", "profile", "t_switch_s", "from_section", "to_section"]
    columns += ["settling_s", "back_in_band_s"]
    write_csv(pd.DataFrame(switches, columns=columns), snakemake.output.switches)
    fig = plot_load_cycle(table, sc.V_set_V, sc.band_pct, f"{sc.name}: load profile {w.profile}")
    savefig(fig, snakemake.output.figure)


run(snakemake, main)
