"""The one YAML/JSON/CSV reader: duplicate keys rejected, errors name file and line."""

from __future__ import annotations

import pickle
from importlib import resources

import pytest
import yaml

from dmfcflow.bench.parameters import load_bench_parameters
from dmfcflow.data.readers import (
    DuplicateKeyError,
    ReadError,
    csv_records,
    load_yaml,
    read_json,
)
from dmfcflow.model.parameters import load_parameter_set


def test_duplicate_key_names_file_lines_and_key(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text("a: 1\nb:\n  c: 2\n  d: 3\n  c: 4\n")
    with pytest.raises(DuplicateKeyError) as info:
        load_yaml(path)
    text = str(info.value)
    assert "duplicate key 'c' (first given on line 3)" in text
    assert f'in "{path}", line 5, column 3' in text
    assert isinstance(info.value, ValueError) and isinstance(info.value, yaml.YAMLError)


def test_merge_keys_and_anchors_are_not_duplicates(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text("base: &b {T: 1, C: 2}\nrun:\n  <<: *b\n  T: 3\nref: *b\n")
    assert load_yaml(path) == {
        "base": {"T": 1, "C": 2},
        "run": {"T": 3, "C": 2},
        "ref": {"T": 1, "C": 2},
    }


def test_model_parameter_set_with_duplicate_key_is_rejected(tmp_path):
    shipped = resources.files("dmfcflow") / "model" / "parameter_sets" / "yang_printed.yaml"
    text = shipped.read_text().replace("name: yang_printed\n", "name: yang_printed\nname: other\n")
    path = tmp_path / "mine.yaml"
    path.write_text(text)
    with pytest.raises(DuplicateKeyError, match="duplicate key 'name'"):
        load_parameter_set(path)
    assert load_parameter_set("yang_printed").name == "yang_printed"  # shipped set loads


def test_bench_parameter_file_with_duplicate_key_is_rejected(tmp_path):
    shipped = resources.files("dmfcflow") / "bench" / "calibrated.yaml"
    text = shipped.read_text().replace("name: bench_calibrated\n", "name: a\nname: b\n", 1)
    path = tmp_path / "bench.yaml"
    path.write_text(text)
    with pytest.raises(DuplicateKeyError, match=r"duplicate key 'name' \(first given on line 2\)"):
        load_bench_parameters(path)
    assert load_bench_parameters().name == "bench_calibrated"


def test_truncated_json_names_file_line_and_column(tmp_path):
    path = tmp_path / "fit_summary.json"
    path.write_text('{\n  "a": 1,\n  "b": [1, 2')  # a job killed while writing
    with pytest.raises(ReadError) as info:
        read_json(path)
    err = info.value
    assert (err.path, err.line, err.column) == (str(path), 3, 13)
    assert str(err).startswith(f"{path} line 3, column 13: ")
    assert "ends early (truncated file?)" in str(err)
    assert str(pickle.loads(pickle.dumps(err))) == str(err)


def test_invalid_json_is_not_called_truncated(tmp_path):
    path = tmp_path / "x.json"
    path.write_text('{"a": 1,, "b": 2}\n')
    with pytest.raises(ReadError, match=r"x.json line 1, column 9: invalid JSON"):
        read_json(path)
    path.write_text('{"a": [1, 2]}\n')
    assert read_json(path) == {"a": [1, 2]}


def test_csv_records_give_the_first_line_of_each_record():
    text = 'a,b\n\n1,"x\ny"\n4,5\n'
    assert list(csv_records(text, "f.csv")) == [
        (1, ["a", "b"]),
        (2, []),
        (3, ["1", "x\ny"]),
        (5, ["4", "5"]),
    ]


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ('a,b\n1,2\n"3,4\n5,6\n', 3, "unterminated quote"),
        ('a,b\n1,2\n"3"x,4\n', 3, "malformed quoting"),
        ("a,b\n1," + "x" * 200_000 + "\n", 2, "field-size limit"),
    ],
)
def test_csv_errors_name_the_line(text, line, fragment):
    with pytest.raises(ReadError) as info:
        list(csv_records(text, "f.csv"))
    assert info.value.line == line and fragment in str(info.value)
    assert str(info.value).startswith(f"f.csv line {line}: ")
