"""Parameter sets stored as data."""

from pathlib import Path

import pandas as pd
import pytest

from dmfcflow.model.parameters import (
    K_NAMES,
    ModelParameters,
    load_parameter_set,
    published_parameters,
    shipped_parameter_sets,
)


def test_printed_set_is_complete_with_units_and_citation():
    p = published_parameters()
    assert "yang_printed" in shipped_parameter_sets()
    assert p["k15"] == 5.34657e7 and p["k9"] == -0.5791 and p.V_th_V == 1.21
    assert set(p.units) == {"V_th_V", *K_NAMES}
    assert all(p.units[n] for n in K_NAMES)
    assert "Energy Conversion and Management" in p.citation
    assert p.printed["k3"] == "6.6200e-5"


def test_replace_and_csv_round_trip(tmp_path):
    p = published_parameters().replace(k5=7.0, name="mine")
    assert p["k5"] == 7.0 and p.name == "mine" and "k5" not in p.printed
    path = tmp_path / "coefficients.csv"
    pd.DataFrame({"name": list(p.as_dict()), "value": list(p.as_dict().values())}).to_csv(path)
    q = load_parameter_set(path)
    assert q == ModelParameters(p.k, p.V_th_V, q.name, q.citation)


def test_bad_parameter_sets(tmp_path):
    with pytest.raises(FileNotFoundError, match="shipped sets"):
        load_parameter_set("no_such_set")
    with pytest.raises(KeyError, match="k24"):
        ModelParameters.from_mapping({f"k{i}": 1.0 for i in range(1, 24)})
    with pytest.raises(ValueError, match="24 coefficients"):
        ModelParameters([1.0, 2.0])
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nparameters:\n  k99: {value: 1}\n")
    with pytest.raises(ValueError, match="unknown parameter 'k99'"):
        load_parameter_set(bad)
    with pytest.raises(KeyError, match="unknown model parameter"):
        published_parameters()["k0"]


def test_one_reader_for_model_and_bench_parameter_files(tmp_path):
    """Both parameter-file shapes go through read_parameter_document (shared messages)."""
    import yaml

    from dmfcflow.bench.parameters import BenchParameterError, load_bench_parameters
    from dmfcflow.model.parameters import read_parameter_document
    from dmfcflow.model.quantities import unit

    doc = {
        "name": "x",
        "citation": " c ",
        "parameters": {"k1": {"value": 2.0, "unit": "V/K", "printed": "2.0"}, "k2": 3.0},
    }
    d = read_parameter_document(doc, "doc.yaml", ("k1", "k2"))
    assert d.values == {"k1": 2.0, "k2": 3.0} and d.units == {"k1": "V/K"}
    assert d.printed == {"k1": "2.0"} and d.citation == "c" and d.name == "x"
    # a unit that contradicts the table of quantities is refused, in either reader
    model = tmp_path / "model.yaml"
    values = {f"k{i}": {"value": 1.0} for i in range(1, 25)}
    values["k15"] = {"value": 1.0, "unit": "A L/(cm2 mol)"}
    model.write_text(yaml.safe_dump({"name": "m", "parameters": values}))
    with pytest.raises(ValueError, match="k15.*A L2/\\(cm2 mol2\\)"):
        load_parameter_set(model)
    values["k15"] = {"value": 1.0}
    model.write_text(yaml.safe_dump({"name": "m", "parameters": values}))
    assert load_parameter_set(model).units["k15"] == unit("k15")  # default from the table
    bench = tmp_path / "bench.yaml"
    shipped = yaml.safe_load(
        (Path(__file__).resolve().parents[1] / "src/dmfcflow/bench/calibrated.yaml").read_text()
    )
    shipped["parameters"]["active_area_cm2"]["unit"] = "mm2"
    bench.write_text(yaml.safe_dump(shipped))
    with pytest.raises(BenchParameterError, match="active_area_cm2.*'cm2'"):
        load_bench_parameters(bench)
    bench.write_text("name: b\n")
    with pytest.raises(BenchParameterError, match="needs a 'parameters' mapping"):
        load_bench_parameters(bench)
