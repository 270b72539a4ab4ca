"""The model file: exact round trip, version and format checks."""
from __future__ import annotations

import gzip
import json

import pytest

from dedp_sumo.cli import main
from dedp_sumo.errors import ModelFormatError
from dedp_sumo.model.io import load_model, save_model
from models import signal_model


@pytest.mark.parametrize("name", ["m.json", "m.json.gz"])
def test_round_trip_is_exact(tmp_path, name):
    m = signal_model(steps=7)
    save_model(m, tmp_path / name)
    assert load_model(tmp_path / name) == m


def test_other_version_and_foreign_files_are_refused(tmp_path, capsys):
    m = signal_model(steps=7)
    p = tmp_path / "m.json"
    save_model(m, p)
    doc = json.loads(p.read_text())
    doc["version"] = 99
    p.write_text(json.dumps(doc))
    with pytest.raises(ModelFormatError, match="version 99 is not supported"):
        load_model(p)
    (tmp_path / "x.json").write_text('{"format": "something-else"}')
    with pytest.raises(ModelFormatError, match="not a dedp-sumo-model file"):
        load_model(tmp_path / "x.json")
    (tmp_path / "bad.json.gz").write_bytes(gzip.compress(b"{")[:-4])
    with pytest.raises(ModelFormatError):
        load_model(tmp_path / "bad.json.gz")
    # through the CLI: one line, exit 2
    assert main(["optimize", str(p), "-o", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ModelFormatError:") and "m.json" in err[0]
    assert not (tmp_path / "run").exists()
