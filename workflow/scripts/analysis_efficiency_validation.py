"""Measured (cathode CO2) vs model efficiency of the validation runs."""

import logging

from dmfcflow.analysis import efficiency
from dmfcflow.data.rawdata import read_table
from dmfcflow.model.crossover import CrossoverModel
from dmfcflow.model.parameters import load_parameter_set
from dmfcflow.model.semi_empirical import cell_voltage
from dmfcflow.report.plotting import savefig
from dmfcflow.workflow_support import run, write_csv, write_json

log = logging.getLogger("dmfcflow.analysis")


def main(snakemake):
    prm = snakemake.params
    inp = snakemake.input
    runs, polarization = read_table(inp.runs, "runs"), read_table(inp.polarization, "polarization")
    active_area_cm2 = read_table(inp.cell, "cell")["active_area_cm2"]
    p = load_parameter_set(str(inp.coefficients))
    crossover = CrossoverModel.from_json(snakemake.input.crossover)

    def voltage(j, T, C, F_M, F_A):
        return cell_voltage(j, T, C, F_M, F_A, p)

    points = efficiency.measured_efficiency(
        runs, polarization, active_area_cm2, purposes=prm.purposes, LHV_kJ_mol=prm.LHV_kJ_mol
    )
    points = efficiency.add_model_efficiency(points, voltage, crossover, prm.LHV_kJ_mol)
    summary = efficiency.validation_summary(points)
    for row in summary:
        log.info(
            "%s: mean eta measured %.4f, model %.4f, rms diff %.4f",
            row["run_id"],
            row["mean_eta_meas"],
            row["mean_eta_model"],
            row["rms_eta_diff"],
        )
    write_csv(points, snakemake.output.table)
    write_json(
        {
            "purposes": list(prm.purposes),
            "LHV_kJ_mol": prm.LHV_kJ_mol,
            "active_area_cm2": active_area_cm2,
            "coefficients": str(snakemake.input.coefficients),
            "crossover_model": str(snakemake.input.crossover),
            "co2_method": "one CO2 per crossed methanol; dry cathode-gas balance "
            "N_cross = y (n_air/A - 1.5 j/(6F)) / (1 + y/2), sccm at 0 degC and 1 atm",
            "runs": summary,
        },
        snakemake.output.summary,
    )
    savefig(efficiency.plot_validation(points), snakemake.output.figure)


run(snakemake, main)
