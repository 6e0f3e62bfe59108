"""The JSON Schemas in docs/schemas describe the files intent reads and writes:
every shipped example and every file the CLI writes validates against its
format's schema, and a file the readers refuse for a missing field is refused
by the schema too."""

import json
import os
import subprocess

import jsonschema
import pytest

import intent
from conftest import SOURCE

SCHEMAS = SOURCE / "docs" / "schemas"


def schema(kind):
    return json.loads((SCHEMAS / f"{kind}.schema.json").read_text())


def validate(path):
    document = json.loads(open(path).read())
    kind = document["format"]
    jsonschema.Draft202012Validator(schema(kind)).validate(document)
    return kind


def test_every_schema_is_a_valid_json_schema():
    kinds = sorted(p.name.removesuffix(".schema.json") for p in SCHEMAS.glob("*.schema.json"))
    assert kinds == ["intent.concept", "intent.demos", "intent.goal-scores", "intent.image-set", "intent.mdp",
                     "intent.path", "intent.reward", "intent.scene", "intent.tasks", "intent.world"]
    for kind in kinds:
        jsonschema.Draft202012Validator.check_schema(schema(kind))


def test_the_shipped_examples_validate():
    known = {p.name.removesuffix(".schema.json") for p in SCHEMAS.glob("*.schema.json")}
    files = [p for folder in ("data", "examples") for p in (SOURCE / folder).rglob("*.json")
             if json.loads(p.read_text()).get("format") in known]
    kinds = {validate(p) for p in files}
    assert {"intent.mdp", "intent.demos", "intent.world", "intent.scene", "intent.concept", "intent.tasks",
            "intent.image-set"} <= kinds, kinds


def cli(*args):
    return subprocess.run([os.environ["INTENT_BINARY"], "-q", *args], check=True, capture_output=True, text=True).stdout


def test_what_the_cli_writes_validates(tmp_path):
    w, m, d = tmp_path / "w.json", tmp_path / "m.json", tmp_path / "d.json"
    cli("world", "--size", "6", "--seed", "2", "--out", str(w), "--mdp-out", str(m))
    cli("world", "--family", "nav2d", "--from", str(w), "--walls", "2", "--out", str(tmp_path / "nav.json"))
    cli("demos", "--world", str(w), "--count", "3", "--out", str(d))
    for model in ("tabular", "linear"):
        cli("infer", "--world", str(w), "--demos", str(d), "--model", model, "--uncertainty", "--out",
            str(tmp_path / f"r-{model}.json"))
    cli("infer", "--mdp", str(m), "--demos", str(d), "--model", "mlp", "--hidden", "8", "--validation-demos", str(d),
        "--out", str(tmp_path / "r-mlp.json"))
    cli("plan", "--world", str(tmp_path / "nav.json"), "--reward", str(tmp_path / "r-linear.json"), "--out",
        str(tmp_path / "p.json"))
    cli("scenes", "--concept-family", "offset", "--positives", "2", "--negatives", "2", "--out", str(tmp_path / "s"))
    cli("tasks", "--family", "grid", "--count", "2", "--meta-batch", "1", "--validation", "1", "--out-dir",
        str(tmp_path / "t"))
    scores = cli("goal", "score", "--model", str(SOURCE / "data" / "goals" / "flo.pt"),
                 "--images-dir", str(tmp_path / "s" / "positives"))
    (tmp_path / "scores.json").write_text(scores)
    kinds = {validate(p) for p in tmp_path.rglob("*.json")}
    assert kinds == {"intent.world", "intent.mdp", "intent.demos", "intent.reward", "intent.path", "intent.scene",
                     "intent.concept", "intent.tasks", "intent.goal-scores"}, kinds


def test_a_missing_required_field_fails_both_the_schema_and_the_reader(tmp_path, corridor):
    mdp, _ = corridor
    document = json.loads((SOURCE / "data" / "examples" / "corridor.mdp.json").read_text())
    del document["horizon"]
    (tmp_path / "m.json").write_text(json.dumps(document))
    with pytest.raises(jsonschema.ValidationError, match="horizon"):
        jsonschema.Draft202012Validator(schema("intent.mdp")).validate(document)
    with pytest.raises(ValueError, match="horizon"):
        intent.MDP.load(str(tmp_path / "m.json"))
