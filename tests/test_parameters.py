"""Parameter sets stored as data."""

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
