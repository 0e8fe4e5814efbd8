"""The FMI 3.0 modelDescriptions the `model-description` crate writes are what the standard
and fmpy accept: the crate's example `write_fmi3` writes its test sample (every modelled
part but clocks) and an FMI 2.0 description converted by `from_fmi2`; each is validated
against the FMI 3.0 XML schema that fmpy ships (fmpy/schema/fmi3/fmi3ModelDescription.xsd,
with lxml) and read by fmpy with its schema, variable-name and ModelStructure checks. The
hand-written FMI 3.0 descriptions the crate's Rust tests parse
(modelDescription/tests/data/fmi3) are held to the same schema, so the Rust tests parse
valid documents."""

import subprocess
from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from lxml import etree

from conftest import ROOT

SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3ModelDescription.xsd"
HAND_WRITTEN = sorted((ROOT / "modelDescription" / "tests" / "data" / "fmi3").glob("*.xml"))


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """The folder with the descriptions `write_fmi3` wrote."""
    out = tmp_path_factory.mktemp("fmi3")
    # The example as `cargo test --workspace --release --all-targets` built it (the test
    # command does); `cargo run -p` would build it again with the package's own features.
    built = ROOT / "target" / "release" / "examples" / "write_fmi3"
    command = [str(built)] if built.is_file() else [
        "cargo", "run", "--release", "--quiet", "-p", "model-description", "--example", "write_fmi3", "--"]
    subprocess.run(command + [str(out)], cwd=ROOT, check=True)
    return out


def schema_problems(path: Path):
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    schema.validate(etree.parse(str(path)))
    return [f"line {e.line}: {e.message}" for e in schema.error_log]


@pytest.mark.parametrize("name", ["sample.xml", "from_fmi2.xml"])
def test_written_descriptions_follow_the_fmi3_schema(written, name):
    assert schema_problems(written / name) == []


@pytest.mark.parametrize("name", ["sample.xml", "from_fmi2.xml"])
def test_fmpy_reads_and_checks_the_written_descriptions(written, name):
    md = read_model_description(str(written / name), validate=True,
                                validate_variable_names=True, validate_model_structure=True)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is None


def test_fmpy_sees_the_sample_as_written(written):
    md = read_model_description(str(written / "sample.xml"))
    v = {x.name: x for x in md.modelVariables}
    assert md.instantiationToken == "{00000000-0000-0000-0000-000000000003}"
    assert [v[n].type for n in ("time", "n", "u", "count", "limit", "big", "blob", "mode", "ratio")] == [
        "Float64", "UInt64", "Float64", "Int32", "Int8", "UInt64", "Binary", "Enumeration", "Float32"]
    assert v["u"].causality == "input" and [d.variable.name for d in v["u"].dimensions] == ["n"]
    assert v["v"].dimensions[0].start == 2
    assert v["x"].derivative is None and v["der(x)"].derivative is v["x"]
    assert v["mode"].declaredType.name == "Mode"
    assert [i.name for i in v["mode"].declaredType.items] == ["off", "on"]
    assert [u.variable.name for u in md.outputs] == ["x", "y", "count", "v"]
    # fmpy keeps the FMI 2.0 spelling of the two attributes it reads from FMI 3.0 `FMUState`.
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate


def test_the_converted_description_gains_time(written):
    md = read_model_description(str(written / "from_fmi2.xml"))
    independent = [x for x in md.modelVariables if x.causality == "independent"]
    assert [(x.name, x.type, x.valueReference) for x in independent] == [("time", "Float64", 3)]


@pytest.mark.parametrize("path", HAND_WRITTEN, ids=lambda p: p.name)
def test_the_hand_written_fmi3_test_data_follow_the_schema(path):
    assert schema_problems(path) == []
    read_model_description(str(path), validate=True, validate_model_structure=True)
